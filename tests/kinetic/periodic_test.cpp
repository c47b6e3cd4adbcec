// Periodic boundaries (docs/periodic.md): the kinetic regular triangulation on the flat
// torus keeps every invariant of the walled engine across the seam.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "kinetic/engine_scenes.hpp"
#include "kinetri/kinetic/engine.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/scene/reader.hpp"
#include "support/periodic_scenes.hpp"

namespace kinetri::kinetic {
namespace {

using testing::periodic_gas;  // tests/support/periodic_scenes.hpp

template <class T>
bool straddles(const Engine<T>& e, std::uint32_t i, double side) {
  using Tr = number::NumberTraits<T>;
  const Vec2<T> p = e.wrapped_position(i);
  const double x = Tr::to_double(p.x), y = Tr::to_double(p.y), r = Tr::to_double(e.radius(i));
  return x < r || x > side - r || y < r || y > side - r;
}

struct SeamCounts {
  std::uint64_t checked = 0, flips_across = 0, flips_straddling = 0, collisions_across = 0;
};

template <class T = double>
SeamCounts expect_periodic_invariants(const EngineConfig& config, std::uint64_t events, int check_every = 1) {
  using Tr = number::NumberTraits<T>;
  SeamCounts sc;
  Engine<T> engine(config);
  EXPECT_TRUE(engine.periodic());
  EXPECT_TRUE(engine.has_triangulation());
  std::ostringstream why;
  EXPECT_TRUE(engine.triangulation_is_valid(&why)) << why.str();
  const Ledger<T> l0 = engine.ledger();
  const Vec2<T> p0 = engine.momentum();
  const double pscale = testing::momentum_scale(engine);
  const double side = config.width;
  sc.checked = testing::run_checking_periodic_state(engine, events, check_every, [&](const Engine<T>& e,
                                                                                     const Event<T>& ev) {
    using triangulation::Cell;
    const triangulation::HalfEdge h = ev.slot;
    if (ev.kind == EventKind::flip) {
      const testing::FlipQuad f = testing::flip_quad(e, h);
      if (!(f.cells[1] == Cell{}) || !(f.cells[2] == Cell{}) || !(f.cells[3] == Cell{})) ++sc.flips_across;
      for (auto x : f.discs)
        if (straddles(e, x, side)) {
          ++sc.flips_straddling;
          break;
        }
    } else if (ev.kind == EventKind::disc_disc) {
      if (!(triangulation::edge_offset(e.corner_cells(), h) == Cell{})) ++sc.collisions_across;
    } else {
      ADD_FAILURE() << "a periodic scene had a " << (ev.kind == EventKind::hull ? "hull" : "wall")
                    << " event";
    }
  });
  const Ledger<T> l1 = engine.ledger();
  const double e0 = Tr::to_double(l0.total());
  EXPECT_NEAR(Tr::to_double(l1.total()), e0, 1e-11 * e0);
  const Vec2<T> p1 = engine.momentum();
  EXPECT_NEAR(Tr::to_double(p1.x - p0.x), 0.0, 1e-12 * pscale);
  EXPECT_NEAR(Tr::to_double(p1.y - p0.y), 0.0, 1e-12 * pscale);
  return sc;
}

void expect_seam_exercised(const SeamCounts& s) {
  EXPECT_GT(s.flips_across, 0u);
  EXPECT_GT(s.flips_straddling, 0u);
  EXPECT_GT(s.collisions_across, 0u);
}

TEST(Periodic, InvariantsAfterEveryEventMonodisperse) {
  expect_seam_exercised(expect_periodic_invariants(periodic_gas(36, 1.0, 0.05, 0.05, 1.0, 1), 4000));
}

TEST(Periodic, InvariantsAfterEveryEventPolydisperse) {
  expect_seam_exercised(expect_periodic_invariants(periodic_gas(64, 1.0, 0.005, 0.05, 1.0, 2), 4000));
}

TEST(Periodic, InvariantsAfterEveryEventDense) {
  // Packing fraction about 0.55: contacts across the seam at every turn.
  expect_seam_exercised(expect_periodic_invariants(periodic_gas(100, 1.0, 0.04, 0.044, 1.0, 3), 4000));
}

TEST(Periodic, InvariantsAfterEveryEventSmallScenes) {
  // The fewest discs the 3 x 3 construction accepts at these densities.
  for (std::uint64_t seed = 10; seed < 16; ++seed) {
    const EngineConfig c = periodic_gas(16, 1.0, 0.08, 0.11, 1.0, seed);
    expect_periodic_invariants(c, 1500);
  }
}

TEST(Periodic, InvariantsForEveryNumberType) {
  const EngineConfig c = periodic_gas(25, 1.0, 0.05, 0.08, 1.0, 5);
  expect_seam_exercised(expect_periodic_invariants<double>(c, 800));
  expect_seam_exercised(expect_periodic_invariants<long double>(c, 800));
  expect_seam_exercised(expect_periodic_invariants<number::Float128>(c, 800));
  const unsigned bits = number::mpfr_bits();
  number::set_mpfr_bits(128);
  expect_seam_exercised(expect_periodic_invariants<number::Mpfr>(c, 400));
  number::set_mpfr_bits(bits);  // leave the process's precision as it was
}

TEST(Periodic, EventHashIsDeterministic) {
  const EngineConfig c = periodic_gas(49, 1.0, 0.03, 0.06, 1.0, 7);
  Engine<double> a(c), b(c);
  a.run(1e9, 5000);
  b.run(1e9, 5000);
  EXPECT_EQ(a.counts().total, 5000u);
  EXPECT_EQ(a.event_hash(), b.event_hash());
  for (std::uint32_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.position(i).x, b.position(i).x);
    EXPECT_EQ(a.position(i).y, b.position(i).y);
  }
  Engine<double> other(periodic_gas(49, 1.0, 0.03, 0.06, 1.0, 8));
  other.run(1e9, 5000);
  EXPECT_NE(a.event_hash(), other.event_hash());
}

TEST(Periodic, DoubleAndFloat128AgreeOnTheFirstEvents) {
  // Different rounding, the same physics: the first events match in kind, discs and time.
  const EngineConfig c = periodic_gas(36, 1.0, 0.04, 0.06, 1.0, 9);
  Engine<double> a(c);
  Engine<number::Float128> b(c);
  for (int k = 0; k < 150; ++k) {
    ASSERT_TRUE(a.step(1e9));
    ASSERT_TRUE(b.step(number::Float128(1e9)));
    ASSERT_NEAR(a.now(), static_cast<double>(b.now()), 1e-9) << "event " << k;
  }
  EXPECT_EQ(a.counts().disc_disc, b.counts().disc_disc);
  EXPECT_EQ(a.counts().flip, b.counts().flip);
}

TEST(Periodic, DiscsLeaveTheBoxAndComeBackWrapped) {
  // Positions are unwrapped: after many crossings some disc is outside the box, and its
  // wrapped position is inside.
  const EngineConfig c = periodic_gas(36, 1.0, 0.03, 0.03, 2.0, 11);
  Engine<double> e(c);
  e.run(1e9, 20000);
  ASSERT_TRUE(e.error().empty()) << e.error();
  bool outside = false;
  for (std::uint32_t i = 0; i < e.size(); ++i) {
    const Vec2<double> p = e.position(i), w = e.wrapped_position(i);
    outside = outside || p.x < 0 || p.x >= 1 || p.y < 0 || p.y >= 1;
    EXPECT_TRUE(w.x >= 0 && w.x < 1 && w.y >= 0 && w.y < 1) << i;
    EXPECT_NEAR(std::remainder(p.x - w.x, 1.0), 0.0, 1e-12);
    EXPECT_NEAR(std::remainder(p.y - w.y, 1.0), 0.0, 1e-12);
  }
  EXPECT_TRUE(outside);
  EXPECT_TRUE(e.triangulation_is_valid(nullptr, e.check_time()));
}

TEST(Periodic, TooSparseSceneIsRefusedWithAMessage) {
  // Five small discs in one corner: power circles much wider than the box.
  EngineConfig c;
  c.periodic_x = c.periodic_y = true;
  for (int i = 0; i < 5; ++i) c.discs.push_back({0.1 + 0.03 * i, 0.1 + 0.02 * (i % 2), 0.01, 1.0});
  try {
    Engine<double> e(c);
    FAIL() << "a 5-disc periodic scene was accepted";
  } catch (const UnsupportedScene& ex) {
    EXPECT_NE(std::string(ex.what()).find("too small or sparse"), std::string::npos) << ex.what();
  }
}

TEST(Periodic, GravityAndWallsAreRefused) {
  // (Periodic in one direction only is a cylinder: periodic_cylinder_test.cpp.)
  EngineConfig c = periodic_gas(36, 1.0, 0.05, 0.05, 1.0, 1);
  c.gy = -9.81;
  EXPECT_THROW(Engine<double>{c}, UnsupportedScene);
  c.gy = 0;
  c.walls[0].normal = {0.01, 10, 0};
  EXPECT_THROW(Engine<double>{c}, UnsupportedScene);
}

TEST(Periodic, ValidityCheckCatchesAWrongOffset) {
  // The exact check reads the offsets: corrupting one corner cell must be caught.
  const EngineConfig c = periodic_gas(36, 1.0, 0.05, 0.05, 1.0, 1);
  Engine<double> e(c);
  ASSERT_TRUE(e.triangulation_is_valid());
  triangulation::Corners cells = e.corner_cells();
  cells[0].x += 1;
  std::ostringstream why;
  std::vector<geometry::Disc<number::Rational>> d = e.discs_exact();
  EXPECT_FALSE(
      triangulation::periodic_is_valid(e.tds(), cells, d, number::Rational(1), number::Rational(1), &why));
  EXPECT_FALSE(why.str().empty());
}

// --- the scene format ---

scene::Result<scene::Scene> parse(const std::string& text) { return scene::parse_scene(text, "t.json"); }

std::string with_periodic(const std::string& periodic, const std::string& extra = "") {
  return R"({"kinetri_scene": 1, "box": {"width": 1, "height": 1}, )" + extra + R"("periodic": )" + periodic +
         R"(, "discs": [{"x": 0.99, "y": 0.5, "r": 0.05}, {"x": 0.5, "y": 0.01, "r": 0.05}]})";
}

TEST(PeriodicScene, StraddlingDiscsAreAccepted) {
  auto s = parse(with_periodic(R"({"x": true, "y": true})"));
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_TRUE(s.value().periodic_x && s.value().periodic_y);
  EXPECT_TRUE(engine_config(s.value()).periodic_x);
  // Without periodic boundaries the same discs stick out of the box.
  auto w = parse(with_periodic(R"({"x": false, "y": false})"));
  EXPECT_FALSE(w);
}

TEST(PeriodicScene, BadInputNamesThePath) {
  auto expect_error = [](const std::string& text, const std::string& path, const std::string& words) {
    auto s = parse(text);
    ASSERT_FALSE(s) << text;
    EXPECT_EQ(s.error().file, "t.json");
    EXPECT_EQ(s.error().path, path) << s.error().message;
    EXPECT_NE(s.error().message.find(words), std::string::npos) << s.error().message;
  };
  expect_error(with_periodic(R"({"x": 1, "y": true})"), "periodic.x", "true or false");
  expect_error(with_periodic(R"({"x": true, "z": true})"), "periodic.z", "unknown key");
  // One direction is a cylinder: the other is walled, and disc 1 (y 0.01, r 0.05) sticks
  // out through the bottom wall.
  expect_error(with_periodic(R"({"x": true})"), "discs[1]", "between the bottom and top walls");
  expect_error(with_periodic("true"), "periodic", "must be an object");
  const std::string both = R"({"x": true, "y": true})";
  expect_error(with_periodic(both, R"("gravity": [0, -9.81], )"), "gravity", "no gravity");
  expect_error(with_periodic(both, R"("walls": {"left": {"material": "wall"}}, )"), "walls", "no walls");
  // Overlap across the seam (0.99 and 0.03 are 0.04 apart through it).
  auto s = parse(R"({"kinetri_scene": 1, "box": {"width": 1, "height": 1}, "periodic": {"x": true, "y": true},
                    "discs": [{"x": 0.99, "y": 0.5, "r": 0.05}, {"x": 0.03, "y": 0.5, "r": 0.05}]})");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("across the periodic seam"), std::string::npos) << s.error().message;
  expect_error(R"({"kinetri_scene": 1, "box": {"width": 1, "height": 1}, "periodic": {"x": true, "y": true},
                  "discs": [{"x": 1.0, "y": 0.5, "r": 0.05}]})",
               "discs[0]", "periodic box");
}

TEST(PeriodicScene, ShippedScenesRunWithValidTriangulations) {
  for (const char* name : {"periodic-gas-1024.json", "periodic-gas-1024-phi0.3.json"}) {
    const std::filesystem::path file = std::filesystem::path(KINETRI_SOURCE_DIR) / "data/scenes" / name;
    auto s = scene::read_scene(file);
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_EQ(s.value().discs.size(), 1024u);
    Engine<double> e(engine_config(s.value()));
    ASSERT_TRUE(e.periodic());
    std::ostringstream why;
    ASSERT_TRUE(e.triangulation_is_valid(&why)) << name << ": " << why.str();
    e.run(1e9, 20000);
    ASSERT_TRUE(e.error().empty()) << e.error();
    EXPECT_TRUE(e.triangulation_is_valid(&why, e.check_time())) << name << ": " << why.str();
    EXPECT_TRUE(e.contact_edge_violations(1e-9, e.check_time()).empty());
    EXPECT_EQ(e.counts().hull + e.counts().disc_wall, 0u);
  }
}

}  // namespace
}  // namespace kinetri::kinetic
