// Periodic in one direction only (a cylinder; docs/periodic.md): the torus triangulation
// with the walled direction's period padded, walls in that direction. Every property of
// the torus tests, plus the walls: disc-wall events happen, flips cross both seams,
// collisions cross the periodic one only, and gravity and moving walls along the walled
// direction keep the invariants.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>

#include "kinetri/kinetic/engine.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/measure/pressure.hpp"
#include "kinetri/scene/reader.hpp"
#include "support/periodic_scenes.hpp"

namespace kinetri::kinetic {
namespace {

using testing::Axis;  // tests/support/periodic_scenes.hpp
using testing::cylinder_gas;

struct SeamCounts {
  std::uint64_t checked = 0, flips_across = 0, flips_across_pad = 0, flips_straddling = 0, collisions_across = 0,
                collisions_across_pad = 0, walls = 0, wall_lo = 0, wall_hi = 0;
};

template <class T = double>
SeamCounts expect_cylinder_invariants(const EngineConfig& config, std::uint64_t events, int check_every = 1) {
  using Tr = number::NumberTraits<T>;
  using triangulation::Cell;
  SeamCounts sc;
  Engine<T> engine(config);
  EXPECT_TRUE(engine.periodic());
  EXPECT_TRUE(engine.has_triangulation());
  const bool px = config.periodic_x;
  EXPECT_EQ(engine.periodic_x(), px);
  EXPECT_EQ(engine.periodic_y(), !px);
  // The walled direction's period is padded; the periodic one is the box.
  EXPECT_EQ(Tr::to_double(px ? engine.period_x() : engine.period_y()), px ? config.width : config.height);
  EXPECT_GT(Tr::to_double(px ? engine.period_y() : engine.period_x()), px ? config.height : config.width);
  std::ostringstream why;
  EXPECT_TRUE(engine.triangulation_is_valid(&why)) << why.str();
  const Ledger<T> l0 = engine.ledger();
  const Vec2<T> p0 = engine.momentum();
  const double pscale = testing::momentum_scale(engine);
  const double size = px ? config.width : config.height;
  auto along = [&](const Cell& c) { return px ? c.x : c.y; };   // the periodic component
  auto across = [&](const Cell& c) { return px ? c.y : c.x; };  // the padded one
  auto straddles = [&](const Engine<T>& e, std::uint32_t i) {
    const Vec2<T> p = e.wrapped_position(i);
    const double c = Tr::to_double(px ? p.x : p.y), r = Tr::to_double(e.radius(i));
    return c < r || c > size - r;
  };
  sc.checked = testing::run_checking_periodic_state(engine, events, check_every, [&](const Engine<T>& e,
                                                                                     const Event<T>& ev) {
    const triangulation::HalfEdge h = ev.slot;
    if (ev.kind == EventKind::flip) {
      const testing::FlipQuad f = testing::flip_quad(e, h);
      if (along(f.cells[1]) || along(f.cells[2]) || along(f.cells[3])) ++sc.flips_across;
      if (across(f.cells[1]) || across(f.cells[2]) || across(f.cells[3])) ++sc.flips_across_pad;
      for (auto x : f.discs)
        if (straddles(e, x)) {
          ++sc.flips_straddling;
          break;
        }
    } else if (ev.kind == EventKind::disc_disc) {
      const Cell o = triangulation::edge_offset(e.corner_cells(), h);
      if (along(o)) ++sc.collisions_across;
      if (across(o)) ++sc.collisions_across_pad;
    } else if (ev.kind == EventKind::disc_wall) {
      ++sc.walls;
      // Only the walled direction's walls: bottom (2) and top (3) for periodic x.
      EXPECT_EQ(ev.data / 2, px ? 1u : 0u) << "a disc hit the " << ev.data << " wall";
      (ev.data % 2 == 0 ? sc.wall_lo : sc.wall_hi) += 1;
    } else {
      ADD_FAILURE() << "a cylinder had a hull event";
    }
  });
  // Energy: conserved with static walls, and balanced by the walls' work when they move.
  const Ledger<T> l1 = engine.ledger();
  const double e0 = Tr::to_double(l0.total()), e1 = Tr::to_double(l1.total());
  const double scale = std::max(std::fabs(e0), Tr::to_double(l0.kinetic));
  EXPECT_NEAR(e1 - Tr::to_double(l1.wall_work) + Tr::to_double(l1.dissipated), e0, 1e-11 * scale);
  // Momentum along the periodic direction only (the walls push along the other).
  const Vec2<T> p1 = engine.momentum();
  EXPECT_NEAR(Tr::to_double(px ? p1.x - p0.x : p1.y - p0.y), 0.0, 1e-12 * pscale);
  // The walls keep the padded seam from ever being a contact.
  EXPECT_EQ(sc.collisions_across_pad, 0u);
  return sc;
}

void expect_seams_exercised(const SeamCounts& s, bool both_walls = true) {
  EXPECT_GT(s.flips_across, 0u);
  EXPECT_GT(s.flips_across_pad, 0u);
  EXPECT_GT(s.flips_straddling, 0u);
  EXPECT_GT(s.collisions_across, 0u);
  EXPECT_GT(s.wall_lo, 0u);
  if (both_walls) { EXPECT_GT(s.wall_hi, 0u); }
}

TEST(Cylinder, InvariantsAfterEveryEventPeriodicInX) {
  expect_seams_exercised(expect_cylinder_invariants(cylinder_gas(Axis::x, 8, 5, 1.6, 1.0, 0.05, 0.05, 1.0, 1), 5000));
}

TEST(Cylinder, InvariantsAfterEveryEventPeriodicInY) {
  expect_seams_exercised(expect_cylinder_invariants(cylinder_gas(Axis::y, 5, 8, 1.0, 1.6, 0.05, 0.05, 1.0, 2), 5000));
}

TEST(Cylinder, InvariantsAfterEveryEventPolydisperse) {
  expect_seams_exercised(
      expect_cylinder_invariants(cylinder_gas(Axis::x, 8, 8, 1.0, 1.0, 0.005, 0.05, 1.0, 3), 4000));
  expect_seams_exercised(
      expect_cylinder_invariants(cylinder_gas(Axis::y, 8, 8, 1.0, 1.0, 0.005, 0.05, 1.0, 4), 4000));
}

TEST(Cylinder, InvariantsAfterEveryEventDense) {
  // Packing fraction about 0.55: contacts across the seam and at the walls at every turn.
  expect_seams_exercised(
      expect_cylinder_invariants(cylinder_gas(Axis::x, 10, 10, 1.0, 1.0, 0.04, 0.044, 1.0, 5), 4000));
  expect_seams_exercised(
      expect_cylinder_invariants(cylinder_gas(Axis::y, 10, 10, 1.0, 1.0, 0.04, 0.044, 1.0, 6), 4000));
}

TEST(Cylinder, InvariantsAfterEveryEventSmallScenes) {
  // Few discs: a narrow channel four discs wide, two rows between the walls.
  for (std::uint64_t seed = 10; seed < 14; ++seed) {
    expect_cylinder_invariants(cylinder_gas(Axis::x, 4, 3, 1.0, 0.75, 0.08, 0.11, 1.0, seed), 1500);
    expect_cylinder_invariants(cylinder_gas(Axis::y, 3, 4, 0.75, 1.0, 0.08, 0.11, 1.0, seed), 1500);
  }
}

TEST(Cylinder, InvariantsForEveryNumberType) {
  for (Axis axis : {Axis::x, Axis::y}) {
    const EngineConfig c = cylinder_gas(axis, 6, 5, 1.2, 1.0, 0.05, 0.08, 1.0, 7);
    expect_seams_exercised(expect_cylinder_invariants<double>(c, 1500));
    expect_seams_exercised(expect_cylinder_invariants<long double>(c, 1500));
    expect_seams_exercised(expect_cylinder_invariants<number::Float128>(c, 1500));
    const unsigned bits = number::mpfr_bits();
    number::set_mpfr_bits(128);
    expect_seams_exercised(expect_cylinder_invariants<number::Mpfr>(c, 1000));
    number::set_mpfr_bits(bits);  // leave the process's precision as it was
  }
}

TEST(Cylinder, GravityAlongTheWalledDirection) {
  // A periodic-in-x bed under gravity (and the transposed one): the discs fall between
  // the seam's images, in the free-fall frame the certificates are those without gravity.
  // g = 2 m/s^2 with speeds of 1 m/s: the discs still reach the ceiling now and then.
  EngineConfig cx = cylinder_gas(Axis::x, 8, 5, 1.6, 1.0, 0.04, 0.05, 1.0, 8);
  cx.gy = -2;
  expect_seams_exercised(expect_cylinder_invariants(cx, 4000));
  EngineConfig cy = cylinder_gas(Axis::y, 5, 8, 1.0, 1.6, 0.04, 0.05, 1.0, 9);
  cy.gx = -2;  // towards the left wall
  expect_seams_exercised(expect_cylinder_invariants(cy, 4000));
  // Earth's gravity: the bed settles on the floor and never reaches the ceiling.
  cx.gy = -9.81;
  expect_seams_exercised(expect_cylinder_invariants(cx, 4000), false);
  expect_cylinder_invariants<number::Float128>(cx, 1000);
  expect_cylinder_invariants<long double>(cy, 1000);
}

TEST(Cylinder, ShakenBedWithAMovingFloor) {
  // The floor oscillates (the walled direction): the pad grows by its amplitude; the
  // energy is balanced by the wall's work.
  EngineConfig c = cylinder_gas(Axis::x, 8, 4, 1.6, 1.0, 0.04, 0.05, 1.0, 10);
  for (DiscInit& d : c.discs) d.y = 0.1 + d.y * 0.85;
  c.gy = -9.81;
  c.walls[2].normal = {0.02, 20, 0};
  double r_max = 0;
  for (const DiscInit& d : c.discs) r_max = std::max(r_max, d.r);
  Engine<double> probe(c);
  EXPECT_GE(probe.period_y(), 1.0 + 0.02 + 2 * r_max);
  const SeamCounts s = expect_cylinder_invariants(c, 4000);
  expect_seams_exercised(s, false);
  EXPECT_GT(probe.model().moving_walls ? 1 : 0, 0);
}

TEST(Cylinder, ASettledGasInANarrowChannelStopsWithAMessage) {
  // A channel three discs wide (0.3 m) and 3 m tall under gravity, rows 0.25 m apart: gaps
  // about as wide as the period open between the rows within a few events, where a disc's
  // own images become its neighbours. The torus's Tds cannot hold that edge: the run stops
  // with a clear error (never a corrupt triangulation: checked until then).
  EngineConfig c = cylinder_gas(Axis::x, 3, 12, 0.3, 3.0, 0.03, 0.04, 0.5, 15);
  c.gy = -9.81;
  Engine<double> e(c);
  std::uint64_t seen = 0;
  e.run(1e9, 200000, [&](const Engine<double>& en, const Event<double>&) {
    if (++seen % 10) return;
    const double t = en.check_time();
    if (!(t > en.now())) return;
    ASSERT_TRUE(en.triangulation_is_valid(nullptr, t)) << "after event " << seen;
  });
  EXPECT_NE(e.error().find("own periodic image"), std::string::npos) << e.error();
}

TEST(Cylinder, EventHashIsDeterministic) {
  for (Axis axis : {Axis::x, Axis::y}) {
    const EngineConfig c = cylinder_gas(axis, 7, 7, 1.0, 1.0, 0.03, 0.06, 1.0, 11);
    Engine<double> a(c), b(c);
    a.run(1e9, 5000);
    b.run(1e9, 5000);
    EXPECT_EQ(a.counts().total, 5000u);
    EXPECT_EQ(a.event_hash(), b.event_hash());
    for (std::uint32_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a.position(i).x, b.position(i).x);
      EXPECT_EQ(a.position(i).y, b.position(i).y);
    }
    Engine<double> other(cylinder_gas(axis, 7, 7, 1.0, 1.0, 0.03, 0.06, 1.0, 12));
    other.run(1e9, 5000);
    EXPECT_NE(a.event_hash(), other.event_hash());
  }
}

TEST(Cylinder, DiscsWrapAlongThePeriodicDirectionOnly) {
  const EngineConfig c = cylinder_gas(Axis::x, 6, 6, 1.0, 1.0, 0.03, 0.03, 2.0, 13);
  Engine<double> e(c);
  e.run(1e9, 20000);
  ASSERT_TRUE(e.error().empty()) << e.error();
  bool outside = false;
  for (std::uint32_t i = 0; i < e.size(); ++i) {
    const Vec2<double> p = e.position(i), w = e.wrapped_position(i);
    outside = outside || p.x < 0 || p.x >= 1;
    EXPECT_TRUE(w.x >= 0 && w.x < 1) << i;
    EXPECT_NEAR(std::remainder(p.x - w.x, 1.0), 0.0, 1e-12);
    EXPECT_EQ(p.y, w.y);  // the walls keep y in the box
    EXPECT_TRUE(p.y > 0 && p.y < 1) << i;
  }
  EXPECT_TRUE(outside);
  EXPECT_TRUE(e.triangulation_is_valid(nullptr, e.check_time()));
}

TEST(Cylinder, UnsupportedConfigurationsAreRefusedWithAMessage) {
  auto refused = [](const EngineConfig& c, const std::string& words) {
    try {
      Engine<double> e(c);
      ADD_FAILURE() << "accepted; expected a refusal with \"" << words << "\"";
    } catch (const UnsupportedScene& ex) {
      EXPECT_NE(std::string(ex.what()).find(words), std::string::npos) << ex.what();
    }
  };
  const EngineConfig base = cylinder_gas(Axis::x, 6, 6, 1.0, 1.0, 0.05, 0.05, 1.0, 1);
  EngineConfig c = base;
  c.gx = 1;  // along the periodic direction
  refused(c, "gravity along a periodic direction");
  c = base;
  c.walls[0].normal = {0.01, 10, 0};  // the left wall does not exist
  refused(c, "there is no left wall");
  c = base;
  c.walls[1].tangential = {0.01, 10, 0};
  refused(c, "there is no right wall");
  c = base;
  c.detection = EngineConfig::Detection::all_pairs;
  refused(c, "all-pairs");
  // A single row of discs between the walls: each disc's own image across the padded
  // seam is its neighbour, which the torus construction cannot represent.
  EngineConfig row;
  row.width = 1;
  row.height = 0.2;
  row.periodic_x = true;
  for (int i = 0; i < 5; ++i) row.discs.push_back({0.1 + 0.2 * i, 0.1, 0.05, 1.0, 0.3, 0.1 * (i % 2 ? 1 : -1)});
  refused(row, "use more discs");
}

TEST(Cylinder, PressureUsesTheWallsThatExist) {
  // A dilute cylinder: the collision virial Z is near 1, and the walls' flux over their
  // length 2 W (not the perimeter 2 (W + H)) is the pressure of the centres' strip.
  const EngineConfig c = cylinder_gas(Axis::x, 12, 12, 1.0, 1.0, 0.005, 0.005, 1.0, 14);
  Engine<double> e(c);
  measure::PressureMeter<double> meter(0.5, 20.5, 20, static_cast<std::uint32_t>(e.size()), c.width, c.height,
                                       measure::walls_of(e));
  e.set_impact_observer([&](const ImpactRecord<double>& r) { meter.record(r); });
  e.run(20.5, 100000000);
  ASSERT_TRUE(e.error().empty()) << e.error();
  const measure::PressureResult r = meter.result(e.now(), measure::translational_kT(e));
  EXPECT_EQ(r.perimeter, 2 * c.width);
  EXPECT_EQ(r.blocks, 20u);
  EXPECT_GT(r.wall_impacts, 500u);
  EXPECT_GT(r.collisions, 100u);
  std::printf("dilute cylinder: Z %.4f +- %.4f, Z_wall %.4f +- %.4f, %llu wall impacts\n", r.z.mean, r.z.error,
              r.z_wall.mean, r.z_wall.error, static_cast<unsigned long long>(r.wall_impacts));
  // Packing fraction 0.011: the virial is a small correction.
  EXPECT_NEAR(r.z.mean, 1.0, 0.05);
  // Nearly ideal gas in the strip of the centres, height H - 2r, pushing on the two walls of
  // length W: Z_wall = H / (H - 2r) = 1.01 (the whole perimeter 2 (W + H) would give half).
  EXPECT_NEAR(r.z_wall.mean, 1.0 / (1.0 - 2 * 0.005), 5 * r.z_wall.error + 0.03);
  EXPECT_EQ(measure::boundary_name(e), "periodic-x");
  Engine<double> torus([] {
    EngineConfig t = cylinder_gas(Axis::x, 6, 6, 1.0, 1.0, 0.05, 0.05, 1.0, 1);
    t.periodic_y = true;
    return t;
  }());
  EXPECT_EQ(measure::walls_of(torus).length(1, 1), 0.0);
  EXPECT_EQ(measure::boundary_name(torus), "periodic");
}

// --- the scene format ---

scene::Result<scene::Scene> parse(const std::string& text) { return scene::parse_scene(text, "t.json"); }

std::string channel(const std::string& periodic, const std::string& extra = "",
                    const std::string& discs = R"([{"x": 0.99, "y": 0.5, "r": 0.05}, {"x": 0.5, "y": 0.06, "r": 0.05}])") {
  return R"({"kinetri_scene": 1, "box": {"width": 1, "height": 1}, )" + extra + R"("periodic": )" + periodic +
         R"(, "discs": )" + discs + "}";
}

TEST(CylinderScene, OneDirectionIsAccepted) {
  auto s = parse(channel(R"({"x": true})", R"("gravity": [0, -9.81], "walls": {"bottom": {"normal": {"amplitude": 0.01, "frequency": 5}}}, )"));
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_TRUE(s.value().periodic_x);
  EXPECT_FALSE(s.value().periodic_y);
  const EngineConfig c = engine_config(s.value());
  EXPECT_TRUE(c.periodic_x && !c.periodic_y);
  // Straddling the x seam is fine; the same disc sticks out of a walled box.
  EXPECT_FALSE(parse(channel(R"({"x": false})")));
  auto sy = parse(channel(R"({"y": true, "x": false})", "",
                          R"([{"x": 0.5, "y": 0.99, "r": 0.05}, {"x": 0.06, "y": 0.5, "r": 0.05}])"));
  ASSERT_TRUE(sy) << sy.error().message;
  EXPECT_TRUE(sy.value().periodic_y && !sy.value().periodic_x);
}

TEST(CylinderScene, BadInputNamesThePath) {
  auto expect_error = [](const std::string& text, const std::string& path, const std::string& words) {
    auto s = parse(text);
    ASSERT_FALSE(s) << text;
    EXPECT_EQ(s.error().file, "t.json");
    EXPECT_EQ(s.error().path, path) << s.error().message;
    EXPECT_NE(s.error().message.find(words), std::string::npos) << s.error().message;
  };
  expect_error(channel(R"({"x": true})", R"("gravity": [1, -9.81], )"), "gravity", "periodic in x");
  expect_error(channel(R"({"y": true})", R"("gravity": [0, -9.81], )",
                       R"([{"x": 0.5, "y": 0.99, "r": 0.05}, {"x": 0.06, "y": 0.5, "r": 0.05}])"),
               "gravity", "periodic in y");
  expect_error(channel(R"({"x": true})", R"("walls": {"left": {"material": "wall"}}, )"), "walls.left",
               "no left wall");
  expect_error(channel(R"({"y": true})", R"("walls": {"top": {"normal": {"amplitude": 0.01, "frequency": 5}}}, )",
                       R"([{"x": 0.5, "y": 0.99, "r": 0.05}, {"x": 0.06, "y": 0.5, "r": 0.05}])"),
               "walls.top", "no top wall");
  // Through the bottom wall (y - r < 0), and out of the periodic range.
  expect_error(channel(R"({"x": true})", "", R"([{"x": 0.5, "y": 0.04, "r": 0.05}])"), "discs[0]",
               "between the bottom and top walls");
  expect_error(channel(R"({"x": true})", "", R"([{"x": 1.0, "y": 0.5, "r": 0.05}])"), "discs[0]",
               "periodic in x");
  expect_error(channel(R"({"y": true})", "", R"([{"x": 0.97, "y": 0.5, "r": 0.05}])"), "discs[0]",
               "between the left and right walls");
  // Overlap across the periodic seam (x 0.99 and 0.03 are 0.04 apart through it).
  auto s = parse(channel(R"({"x": true})", "", R"([{"x": 0.99, "y": 0.5, "r": 0.05}, {"x": 0.03, "y": 0.5, "r": 0.05}])"));
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("across the periodic seam"), std::string::npos) << s.error().message;
}

TEST(CylinderScene, ShippedChannelRunsWithValidTriangulations) {
  const std::filesystem::path file = std::filesystem::path(KINETRI_SOURCE_DIR) / "data/scenes/periodic-x-channel.json";
  auto s = scene::read_scene(file);
  ASSERT_TRUE(s) << s.error().message;
  Engine<double> e(engine_config(s.value()));
  ASSERT_TRUE(e.periodic() && e.periodic_x() && !e.periodic_y());
  std::ostringstream why;
  ASSERT_TRUE(e.triangulation_is_valid(&why)) << why.str();
  e.run(1e9, 20000);
  ASSERT_TRUE(e.error().empty()) << e.error();
  EXPECT_TRUE(e.triangulation_is_valid(&why, e.check_time())) << why.str();
  EXPECT_TRUE(e.contact_edge_violations(1e-9, e.check_time()).empty());
  EXPECT_EQ(e.counts().hull, 0u);
  EXPECT_GT(e.counts().disc_wall, 0u);
}

}  // namespace
}  // namespace kinetri::kinetic
