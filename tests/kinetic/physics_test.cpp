// The engine with the physics of the seed's experiments: restitution, friction and
// rotation, shaking and sliding walls, the TC model, and the energy ledger.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine_scenes.hpp"
#include "kinetri/kinetic/engine.hpp"

namespace kinetri::kinetic {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A box shaken vertically (floor and ceiling together) with Gamma = A (2 pi f)^2 / g,
/// frictional inelastic impacts, optionally with the side walls sliding up and down in
/// opposite directions (the seed's shear).
EngineConfig shaken_box(int n, double gamma, bool shear, std::uint64_t seed, double gy = -9.81) {
  EngineConfig c = testing::lattice_gas(n, 1.0, 0.01, 0.03, 0.5, seed, gy);
  c.materials = 2;  // 0: discs, 1: walls
  c.laws = {{0.5, 0.5, 0.0}, {0.6, 0.4, 0.0}, {0.6, 0.4, 0.0}, {1.0, 0.0, 0.0}};
  const double f = 5, a = gamma * 9.81 / std::pow(2 * kPi * f, 2);
  for (WallInit& w : c.walls) w.material = 1;
  c.walls[2].normal = {a, f, 0};
  c.walls[3].normal = {a, f, 0};
  if (shear) {
    c.walls[0].tangential = {a, f, 0};
    c.walls[1].tangential = {a, f, kPi};
  }
  for (DiscInit& d : c.discs) d.w = 3 * (d.vx - d.vy);  // some spin to begin with
  return c;
}

double balance_error(const Ledger<double>& l0, const Ledger<double>& l) {
  const double e0 = l0.total(), e1 = l.total();
  return std::fabs(e0 - e1 - l.dissipated + l.wall_work) / std::max(std::fabs(e0), std::fabs(e1));
}

TEST(Physics, ModelIsWhatTheSceneRequires) {
  EngineConfig gas = testing::lattice_gas(20, 1.0, 0.01, 0.03, 1.0, 1);
  const Model m = Engine<double>(gas).model();
  EXPECT_FALSE(m.gravity || m.friction || m.inelastic || m.moving_walls || m.sliding_walls);
  EXPECT_EQ(m.tc, 0);
  const Model s = Engine<double>(shaken_box(20, 3, true, 1)).model();
  EXPECT_TRUE(s.gravity && s.friction && s.inelastic && s.moving_walls && s.sliding_walls);
  EXPECT_EQ(s.tc, 1e-5);
  EngineConfig e = gas;
  e.restitution = 0.9;
  const Model i = Engine<double>(e).model();
  EXPECT_TRUE(i.inelastic);
  EXPECT_FALSE(i.friction);
}

// A disc dropped from h onto a fixed floor with restitution e: the k-th impact at
// sqrt(2h/g) [1 + 2e (1 - e^(k-1)) / (1 - e)], apex e^(2k) h after it, while the
// intervals between impacts are much longer than tc.
template <class T>
void check_drop(double e, double mu) {
  using Tr = number::NumberTraits<T>;
  const double g = 9.81, h = 1.0, r = 0.01;
  EngineConfig c;
  c.width = 1;
  c.height = 10;
  c.gy = -g;
  c.materials = 1;
  c.laws = {{e, mu, 0}};
  c.discs.push_back({0.5, h + r, r, 1.0});
  Engine<T> engine(c);
  std::vector<double> times, apexes;
  engine.run(100, 40, [&](const Engine<T>& en, const Event<T>& ev) {
    ASSERT_EQ(ev.kind, EventKind::disc_wall);
    ASSERT_EQ(ev.data, 2u);  // the floor
    times.push_back(Tr::to_double(en.now()));
    const double v = Tr::to_double(en.velocity(0).y);
    apexes.push_back(v * v / (2 * g));
  });
  const double t0 = std::sqrt(2 * h / g);
  int checked = 0;
  for (std::size_t k = 1; k <= times.size(); ++k) {
    const double interval = 2 * std::pow(e, k) * t0;
    if (interval < 1000 * c.tc) break;
    const double expected_t = t0 * (1 + 2 * e * (1 - std::pow(e, k - 1)) / (1 - e));
    EXPECT_NEAR(times[k - 1], expected_t, 1e-12 * expected_t) << "impact " << k;
    const double expected_apex = std::pow(e, 2 * k) * h;
    EXPECT_NEAR(apexes[k - 1], expected_apex, 1e-11 * h) << "apex after impact " << k;
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(Physics, DropOnFloorDouble) { check_drop<double>(0.8, 0.0); }
TEST(Physics, DropOnFloorWithFrictionNoSpin) { check_drop<double>(0.7, 0.5); }
TEST(Physics, DropOnFloorMpfr) {
  number::set_mpfr_bits(256);
  check_drop<number::Mpfr>(0.8, 0.0);
}

// The TC model keeps a disc resting on the floor from collapsing: simulated time keeps
// advancing, every impact within tc of the previous one is elastic.
TEST(Physics, RestingDiscDoesNotStall) {
  EngineConfig c;
  c.width = 1;
  c.height = 1;
  c.gy = -9.81;
  c.laws = {{0.5, 0.0, 0}};
  c.discs.push_back({0.5, 0.2, 0.01, 1.0});
  Engine<double> engine(c);
  const StopReason stop = engine.run(2.0, 2'000'000);
  EXPECT_EQ(stop, StopReason::until_reached) << engine.error();
  EXPECT_GT(engine.tc_impacts(), 0u);
  EXPECT_LT(engine.position(0).y, 0.0101);  // at rest on the floor
  const Ledger<double> l = engine.ledger();
  EXPECT_GT(l.dissipated, 0);
}

// Energy ledger over a shaken, frictional, inelastic scene: E(0) - E(T) = dissipated -
// wall work, to 1e-9 relative over 1e5 events; each event's change of E equals the
// change of the ledger's sums to rounding; dissipation never decreases; both branches
// of the friction law occur. Under gravity most impacts of a bed on a shaking floor are
// TC-elastic rattles (docs/physics.md); the gravity-free box keeps the dissipative
// branches busy as well.
class EnergyBalance : public ::testing::TestWithParam<double> {};

TEST_P(EnergyBalance, ShakenFrictionalInelastic) {
  Engine<double> engine(shaken_box(100, 3.0, true, 7, GetParam()));
  const Ledger<double> l0 = engine.ledger();
  Ledger<double> prev = l0;
  double worst_step = 0;
  std::uint64_t decreasing = 0;
  const StopReason stop = engine.run(1e9, 100'000, [&](const Engine<double>& en, const Event<double>& ev) {
    if (ev.kind != EventKind::disc_disc && ev.kind != EventKind::disc_wall) return;
    const Ledger<double> l = en.ledger();
    const double de = l.total() - prev.total();
    const double scale = std::max({std::fabs(l.total()), l.kinetic, std::fabs(l.potential)});
    worst_step = std::max(worst_step, std::fabs(de + (l.dissipated - prev.dissipated) - (l.wall_work - prev.wall_work)) / scale);
    if (l.dissipated < prev.dissipated) ++decreasing;
    prev = l;
  });
  EXPECT_EQ(stop, StopReason::max_events) << engine.error();
  const Ledger<double> l = engine.ledger();
  const double err = balance_error(l0, l);
  std::printf("shaken box: t = %.4f s, %llu events, dissipated %.6g J, wall work %.6g J, balance error %.3g, "
              "worst per-impact %.3g, stick %llu slide %llu tc %llu\n",
              engine.now(), static_cast<unsigned long long>(engine.counts().total), l.dissipated, l.wall_work, err,
              worst_step, static_cast<unsigned long long>(engine.sticking_impacts()),
              static_cast<unsigned long long>(engine.sliding_impacts()),
              static_cast<unsigned long long>(engine.tc_impacts()));
  EXPECT_LE(err, 1e-9);
  EXPECT_LE(worst_step, 1e-12);
  EXPECT_EQ(decreasing, 0u);
  EXPECT_GT(l.dissipated, 0);
  EXPECT_NE(l.wall_work, 0);
  EXPECT_GT(engine.sticking_impacts(), 0u);
  EXPECT_GT(engine.sliding_impacts(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Physics, EnergyBalance, ::testing::Values(-9.81, 0.0),
                         [](const auto& info) { return info.param == 0 ? std::string("NoGravity") : std::string("Gravity"); });

// Runs up to `events` events and checks after each (at the check time, on exact
// trajectories) that the triangulation is valid and regular, that touching pairs are
// edges, and how far anything overlaps (walls at their displaced positions included).
struct CheckedRun {
  StopReason stop;
  int checked = 0;
  double worst_overlap = 0;
};

CheckedRun run_checking_invariants(Engine<double>& engine, std::uint64_t events) {
  CheckedRun r;
  r.stop = engine.run(1e9, events, [&](const Engine<double>& en, const Event<double>&) {
    const double t = en.check_time();
    ASSERT_TRUE(en.triangulation_is_valid(nullptr, t)) << "after event " << en.counts().total;
    ASSERT_TRUE(en.contact_edge_violations(1e-9, t).empty()) << "after event " << en.counts().total;
    r.worst_overlap = std::max(r.worst_overlap, en.current_max_overlap(t));
    ++r.checked;
  });
  return r;
}

// The kinetic invariants hold with shaking and sliding walls: after every event (at the
// check time, on exact trajectories) the triangulation is valid and regular, touching
// pairs are edges, and nothing overlaps (walls at their displaced positions included).
TEST(Physics, InvariantsWithShakingWalls) {
  for (bool shear : {false, true}) {
    Engine<double> engine(shaken_box(60, 3.5, shear, 11));
    ASSERT_TRUE(engine.has_triangulation());
    const CheckedRun r = run_checking_invariants(engine, 4000);
    EXPECT_EQ(r.stop, StopReason::max_events) << engine.error();
    EXPECT_EQ(r.checked, 4000);
    EXPECT_LE(r.worst_overlap, 1e-12) << "shear " << shear;
    EXPECT_LE(engine.max_overlap(), 1e-12) << "shear " << shear;
  }
}

// Sliding side walls (no normal motion, friction) spin up a disc resting against them:
// the wall's tangential velocity enters the impact, and its work is booked.
TEST(Physics, SlidingWallDoesWorkThroughFriction) {
  EngineConfig c;
  c.width = 1;
  c.height = 1;
  c.laws = {{0.9, 0.5, 0}};
  c.discs.push_back({0.5, 0.5, 0.02, 1.0, -1.0, 0.0});  // flying at the left wall
  c.walls[0].tangential = {0.05, 4, 0};                  // the left wall slides along y
  Engine<double> engine(c);
  const Ledger<double> l0 = engine.ledger();
  engine.run(0.5, 1);
  ASSERT_EQ(engine.counts().disc_wall, 1u);
  const double vwall = engine.wall_velocity(0, engine.now()).y;
  ASSERT_GT(std::fabs(vwall), 0.1);
  // Friction drags the disc's contact point along with the wall.
  EXPECT_GT(engine.velocity(0).y * vwall, 0);
  EXPECT_NE(engine.angular_velocity(0), 0);
  const Ledger<double> l = engine.ledger();
  EXPECT_NE(l.wall_work, 0);
  EXPECT_LE(balance_error(l0, l), 1e-14);
}

}  // namespace
}  // namespace kinetri::kinetic

namespace kinetri::kinetic {
namespace {

// A disc at rest exactly on the floor under gravity, or one a plastic impact (e = 0)
// would stop dead there, is a resting contact: refused with a message, not an event
// cycle.
TEST(Physics, RestingContactWithAWallIsRefused) {
  EngineConfig c;
  c.gy = -9.81;
  c.laws = {{0.5, 0.0, 0}};
  c.discs.push_back({0.5, 0.05, 0.05, 1.0});
  try {
    Engine<double> e(c);
    FAIL() << "accepted a disc resting on the floor";
  } catch (const UnsupportedScene& e) {
    EXPECT_NE(std::string(e.what()).find("disc 0 starts at rest on the bottom wall"), std::string::npos) << e.what();
  }
  c.discs[0].y = 0.05 + 1e-6;  // a little above: it falls and bounces
  EXPECT_NO_THROW(Engine<double>{c});
  c.laws = {{0.0, 0.0, 0}};
  EXPECT_THROW(Engine<double>{c}, UnsupportedScene);
}

}  // namespace
}  // namespace kinetri::kinetic

#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri::kinetic {
namespace {

// The seed's scenes themselves (1003 discs, shaking and sliding walls, friction, TC):
// the kinetic invariants after every event of a stretch taken once the poured discs
// have landed on the shaking floor, checked on exact trajectories at the check time;
// and the clock keeps moving (no stall).
class SeedSceneInvariants : public ::testing::TestWithParam<const char*> {};

TEST_P(SeedSceneInvariants, HoldAfterEveryEventOnTheShakingFloor) {
  const auto s = scene::read_scene(std::string(KINETRI_SOURCE_DIR) + "/data/scenes/" + GetParam());
  ASSERT_TRUE(s) << s.error().format();
  Engine<double> engine(engine_config(s.value()));
  ASSERT_EQ(engine.run(0.6, 5'000'000), StopReason::until_reached) << engine.error();  // landed, shaking
  const CheckedRun r = run_checking_invariants(engine, 300);
  EXPECT_EQ(r.stop, StopReason::max_events) << engine.error();
  EXPECT_EQ(r.checked, 300);
  EXPECT_LE(r.worst_overlap, 1e-12);
  EXPECT_LE(engine.max_overlap(), 1e-12);
  EXPECT_GT(engine.counts().disc_wall, 0u);
}

INSTANTIATE_TEST_SUITE_P(Physics, SeedSceneInvariants,
                         ::testing::Values("seed-vertical.json", "seed-horizontal.json", "seed-shear.json",
                                           "seed-grid.json"),
                         [](const auto& info) {
                           std::string n = info.param;
                           return n.substr(5, n.size() - 10);
                         });

}  // namespace
}  // namespace kinetri::kinetic
