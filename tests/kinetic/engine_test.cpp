// Kinetic engine: exact physics checks and invariants after every event.
#include "kinetri/kinetic/engine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "kinetic/engine_scenes.hpp"

namespace kinetri::kinetic {
namespace {

TEST(Engine, SingleDiscBouncesWithPeriodOfFreeFall) {
  // Dropped from rest with its lowest point at height h: impacts at t1 + 2 k t1, t1 = sqrt(2h/g).
  const double g = 9.81, r = 0.01, h = 0.5;
  EngineConfig c;
  c.gy = -g;
  c.discs.push_back({0.5, r + h, r, 1.0});
  Engine<double> engine(c);
  const double t1 = std::sqrt(2 * h / g);
  int impact = 0;
  engine.run(20 * t1, 1000, [&](const Engine<double>& e, const Event<double>& ev) {
    ASSERT_EQ(ev.kind, EventKind::disc_wall);
    ASSERT_EQ(ev.data, 2u);  // the floor
    const double expected = t1 * (1 + 2 * impact);
    EXPECT_NEAR(e.now(), expected, 8 * (impact + 1) * 1e-16 * expected) << "impact " << impact;
    ++impact;
  });
  EXPECT_EQ(impact, 10);
}

TEST(Engine, DiscsBouncingOnTheFloorNeverSinkIntoIt) {
  // Regression: a disc that left the floor after touching it lost its next floor event.
  EngineConfig c = testing::lattice_gas(60, 1.0, 0.01, 0.03, 1.0, 21, -9.81);
  Engine<double> engine(c);
  std::uint64_t seen = 0;
  engine.run(1e9, 20000, [&](const Engine<double>& e, const Event<double>&) {
    ++seen;
    const double t = e.check_time();
    if (t > e.now()) { ASSERT_LE(e.current_max_overlap(t), 1e-12) << "after event " << seen; }
  });
  EXPECT_GT(engine.counts().disc_wall, 1000u);
  EXPECT_LE(engine.max_overlap(), 1e-12);
}

TEST(Engine, HeadOnCollisionExchangesVelocities) {
  EngineConfig c;
  c.width = 2;
  c.discs.push_back({0.5, 0.5, 0.1, 1.0, 1.0, 0.0});
  c.discs.push_back({1.5, 0.5, 0.1, 1.0, -0.5, 0.0});
  Engine<double> engine(c);
  ASSERT_TRUE(engine.step(1.0));
  EXPECT_EQ(engine.counts().disc_disc, 1u);
  // They meet when the gap 0.8 closes at speed 1.5.
  EXPECT_NEAR(engine.now(), 0.8 / 1.5, 1e-15);
  EXPECT_DOUBLE_EQ(engine.velocity(0).x, -0.5);
  EXPECT_DOUBLE_EQ(engine.velocity(1).x, 1.0);
  EXPECT_EQ(engine.velocity(0).y, 0.0);
}

template <class T = double>
void expect_invariants_after_every_event(const EngineConfig& config, std::uint64_t events, int check_every) {
  Engine<T> engine(config);
  ASSERT_TRUE(engine.has_triangulation());
  std::ostringstream why;
  ASSERT_TRUE(engine.triangulation_is_valid(&why)) << why.str();
  std::uint64_t seen = 0, checked = 0;
  engine.run(1e9, events, [&](const Engine<T>& e, const Event<T>&) {
    if (++seen % check_every) return;
    // Checked halfway to the next event, where no certificate sits at a root; events at
    // the same time (a degenerate start) are checked once the cluster is done.
    const T t = e.check_time();
    if (!(t > e.now())) return;
    ++checked;
    std::ostringstream out;
    ASSERT_TRUE(e.tds().is_valid(&out)) << "after event " << seen << ": " << out.str();
    ASSERT_TRUE(e.triangulation_is_valid(&out, t)) << "after event " << seen << ": " << out.str();
    ASSERT_TRUE(e.contact_edge_violations(1e-9, t).empty()) << "after event " << seen;
    ASSERT_LE(e.current_max_overlap(t), 1e-12) << "after event " << seen;
  });
  EXPECT_EQ(engine.counts().total, events);
  EXPECT_GT(checked, events / check_every / 2);
  EXPECT_TRUE(engine.error().empty()) << engine.error();
  EXPECT_GT(engine.counts().flip, 0u);
  EXPECT_GT(engine.counts().disc_disc, 0u);
}

TEST(Engine, InvariantsHoldAfterEveryEventMonodisperseGas) {
  expect_invariants_after_every_event(testing::lattice_gas(40, 1.0, 0.05, 0.05, 1.0, 1), 3000, 1);
}

TEST(Engine, InvariantsHoldAfterEveryEventPolydisperseGas) {
  expect_invariants_after_every_event(testing::lattice_gas(60, 1.0, 0.005, 0.06, 1.0, 2), 3000, 1);
}

TEST(Engine, InvariantsHoldAfterEveryEventUnderGravity) {
  expect_invariants_after_every_event(testing::lattice_gas(50, 1.0, 0.02, 0.05, 1.0, 3, -9.81), 3000, 1);
}

TEST(Engine, InvariantsHoldWithNearTouchingStart) {
  // Pairs of discs 1e-9 apart in random directions, the pairs on a jittered lattice.
  EngineConfig c;
  std::mt19937_64 rng(17);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1p-53; };
  const double r = 0.03, gap = 1e-9;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      const double cx = 0.1 + 0.2 * i + 0.01 * uniform(), cy = 0.1 + 0.2 * j + 0.01 * uniform();
      const double a = 2 * M_PI * uniform(), h = r + gap / 2;
      c.discs.push_back({cx + h * std::cos(a), cy + h * std::sin(a), r, 1.0, uniform() - 0.5, uniform() - 0.5});
      c.discs.push_back({cx - h * std::cos(a), cy - h * std::sin(a), r, 1.0, uniform() - 0.5, uniform() - 0.5});
    }
  expect_invariants_after_every_event(c, 3000, 1);
}

EngineConfig near_cocircular_grid() {
  // A square lattice 1e-9 wider than touching: every cell is cocircular up to the
  // rounding of the decimal coordinates, the hull has collinear runs.
  EngineConfig c;
  const double r = 0.05, gap = 1e-9;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      c.discs.push_back({0.1 + i * (2 * r + gap), 0.1 + j * (2 * r + gap), r, 1.0,
                         0.3 * std::cos(i * 1.7 + j), 0.3 * std::sin(i * 2.3 - j)});
  return c;
}

// In double this scene makes a transient wrong decision (a flip of edge 1-8 a few events
// late, right after the degenerate start): a finding for the verifier, see the README.
// With 256 bits the decisions are right and the invariants hold after every event.
TEST(Engine, InvariantsHoldOnNearCocircularGridWithMpfr256) {
  number::set_mpfr_bits(256);
  expect_invariants_after_every_event<number::Mpfr>(near_cocircular_grid(), 600, 1);
}

// The triangulation must never miss a collision: the same scene with all-pairs detection
// gives the same impacts (kind and time). Both run with 256 bits, where the two runs'
// different operation orders stay far below the 1e-30 compared here over 400 impacts (in
// double, the chaos of a dense gas amplifies their 1e-16 differences past 1e-9 by then).
TEST(Engine, CollisionsMatchAllPairsDetection) {
  using M = number::Mpfr;
  number::set_mpfr_bits(256);
  for (std::uint64_t seed : {31u, 32u, 33u}) {
    EngineConfig c = testing::lattice_gas(40, 1.0, 0.01, 0.06, 1.0, seed, seed == 33 ? -9.81 : 0.0);
    Engine<M> tri(c);
    c.detection = EngineConfig::Detection::all_pairs;
    Engine<M> pairs(c);
    ASSERT_TRUE(tri.has_triangulation());
    ASSERT_FALSE(pairs.has_triangulation());
    auto impacts = [](Engine<M>& e, std::size_t n) {
      std::vector<std::pair<EventKind, M>> out;
      while (out.size() < n && e.step(M(1e9), [&](const Engine<M>& en, const Event<M>& ev) {
               if (ev.kind == EventKind::disc_disc || ev.kind == EventKind::disc_wall) out.emplace_back(ev.kind, en.now());
             })) {
      }
      return out;
    };
    const auto x = impacts(tri, 400), y = impacts(pairs, 400);
    ASSERT_EQ(x.size(), 400u);
    ASSERT_EQ(y.size(), 400u);
    for (std::size_t k = 0; k < x.size(); ++k) {
      ASSERT_EQ(x[k].first, y[k].first) << "impact " << k << " seed " << seed;
      ASSERT_LT(boost::multiprecision::abs(x[k].second - y[k].second), M(1e-30)) << "impact " << k << " seed " << seed;
    }
    EXPECT_GT(tri.counts().flip, 100u);
  }
}

TEST(Engine, ElasticEnergyIsConservedOver1e5Events) {
  for (double gy : {0.0, -9.81}) {
    Engine<double> engine(testing::lattice_gas(200, 1.0, 0.01, 0.025, 1.0, 7, gy));
    const double e0 = engine.energy();
    engine.run(1e9, 100000);
    ASSERT_EQ(engine.counts().total, 100000u) << engine.error();
    EXPECT_LE(std::fabs(engine.energy() - e0) / std::fabs(e0), 1e-12) << "gravity " << gy;
  }
}

TEST(Engine, MomentumIsConservedInEachDiscDiscCollision) {
  Engine<double> engine(testing::lattice_gas(100, 1.0, 0.01, 0.04, 1.0, 11));
  Vec2<double> before = engine.momentum();
  int checked = 0;
  engine.run(1e9, 20000, [&](const Engine<double>& e, const Event<double>& ev) {
    const Vec2<double> after = e.momentum();
    if (ev.kind == EventKind::disc_disc) {
      EXPECT_NEAR(after.x, before.x, 1e-13);
      EXPECT_NEAR(after.y, before.y, 1e-13);
      ++checked;
    }
    before = after;
  });
  EXPECT_GT(checked, 1000);
}

TEST(Engine, EventHashIsDeterministic) {
  const EngineConfig c = testing::lattice_gas(150, 1.0, 0.01, 0.03, 1.0, 5, -9.81);
  Engine<double> a(c), b(c);
  a.run(1e9, 20000);
  b.run(1e9, 20000);
  EXPECT_EQ(a.event_hash(), b.event_hash());
  Engine<double> other(testing::lattice_gas(150, 1.0, 0.01, 0.03, 1.0, 6, -9.81));
  other.run(1e9, 20000);
  EXPECT_NE(a.event_hash(), other.event_hash());
}

template <class T>
std::vector<std::pair<EventKind, double>> first_events(const EngineConfig& c, int n) {
  std::vector<std::pair<EventKind, double>> out;
  Engine<T> engine(c);
  engine.run(1e9, n, [&](const Engine<T>& e, const Event<T>& ev) {
    out.emplace_back(ev.kind, number::NumberTraits<T>::to_double(e.now()));
  });
  return out;
}

TEST(Engine, DoubleAndMpfr256AgreeOnTheFirst200Events) {
  // A dilute gas: few discs, little chaos over 200 events.
  const EngineConfig c = testing::lattice_gas(16, 1.0, 0.02, 0.04, 0.5, 9);
  const auto d = first_events<double>(c, 200);
  number::set_mpfr_bits(256);
  const auto m = first_events<number::Mpfr>(c, 200);
  ASSERT_EQ(d.size(), 200u);
  ASSERT_EQ(m.size(), 200u);
  for (std::size_t k = 0; k < d.size(); ++k) {
    ASSERT_EQ(d[k].first, m[k].first) << "event " << k;
    ASSERT_NEAR(d[k].second, m[k].second, 1e-9 * std::max(1.0, std::fabs(m[k].second))) << "event " << k;
  }
}

TEST(Engine, RunsOnEveryNumberType) {
  const EngineConfig c = testing::lattice_gas(30, 1.0, 0.02, 0.05, 1.0, 4, -9.81);
  Engine<long double> a(c);
  a.run(1e9, 500);
  EXPECT_EQ(a.counts().total, 500u);
  EXPECT_TRUE(a.triangulation_is_valid(nullptr, a.check_time()));
  Engine<number::Float128> b(c);
  b.run(1e9, 500);
  EXPECT_EQ(b.counts().total, 500u);
  EXPECT_TRUE(b.triangulation_is_valid(nullptr, b.check_time()));
}

// Regression (fuzz_triangulation_updates): three discs whose only triangle turns over.
TEST(Engine, ThreeDiscsWhoseTriangleTurnsOver) {
  EngineConfig c;
  c.width = 0x1.8p-3;
  c.height = 0x1.aep-4;
  c.restitution = 0.5;
  c.discs = {{0x1.94p-5, 0x1.94p-5, 0x1.98p-6, 1, 0x1.9p-6, 0},
             {0x1.5fp-3, 0x1.bcp-5, 0x1p-11, 2, 0, 0},
             {0x1.a6p-4, 0x1.a6p-4, 0x1p-9, 3, 0x1.6p-6, -0x1.1p-5}};
  Engine<double> engine(c);
  const StopReason stop = engine.run(1e9, 500);
  EXPECT_TRUE(engine.error().empty()) << engine.error();
  // e = 0.5 at every impact: the discs slow down geometrically, so the run ends at `until`
  // after some hundred events.
  EXPECT_EQ(stop, StopReason::until_reached);
  EXPECT_GT(engine.counts().disc_disc, 10u);
  EXPECT_LE(engine.current_max_overlap(engine.check_time()), 1e-12);
}

// Ears: a hull triangle (u, w, a) with w between u and a on the hull flattens; the repair
// is the spoke flip at w. A gas squeezed towards a line makes many ears flatten.
TEST(Engine, EarsOnTheHullFlattenWithoutCorruption) {
  for (std::uint64_t seed = 40; seed < 46; ++seed) {
    EngineConfig c = testing::lattice_gas(8, 1.0, 0.01, 0.03, 1.0, seed);
    for (auto& d : c.discs) d.vy = (0.5 - d.y) * 2;  // all converge on y = 0.5
    Engine<double> engine(c);
    std::uint64_t checked = 0;
    engine.run(1e9, 400, [&](const Engine<double>& e, const Event<double>&) {
      const double t = e.check_time();
      if (!(t > e.now())) return;
      std::ostringstream out;
      ASSERT_TRUE(e.tds().is_valid(&out)) << out.str();
      ASSERT_TRUE(e.triangulation_is_valid(&out, t)) << "seed " << seed << ": " << out.str();
      ++checked;
    });
    EXPECT_TRUE(engine.error().empty()) << engine.error();
    EXPECT_GT(engine.counts().hull, 0u);
    EXPECT_GT(checked, 100u);
  }
}

TEST(Engine, RefusesInelasticImpactsUnderGravityWithoutTc) {
  EngineConfig c = testing::lattice_gas(10, 1.0, 0.02, 0.05, 1.0, 4, -9.81);
  c.restitution = 0.5;
  c.tc = 0;
  EXPECT_THROW(Engine<double>{c}, UnsupportedScene);
  c.tc = 1e-5;
  EXPECT_NO_THROW(Engine<double>{c});
}

}  // namespace
}  // namespace kinetri::kinetic
