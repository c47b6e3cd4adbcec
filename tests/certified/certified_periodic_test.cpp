// Certified mode on periodic boundaries (docs/periodic.md, docs/certified.md): the torus
// and the cylinder. The certificates of edges across the seam are those of the images
// shifted by the periods; the filter bounds the shift's roundings and the exact fallback
// shifts exactly, as the shadow verifier does. Checked here:
//  * under the shadow verifier (kinetri verify --number certified), small torus and
//    cylinder gases, an exactly co-power-circular grid on the torus (every certificate at
//    t = 0 is exactly 0, so the exact fallback decides across the seam) and the shipped
//    periodic scenes: no wrong sign, order inversion, oracle mismatch, contact-edge
//    violation, overlap, pop mismatch or padded-seam contact;
//  * after every event of certified runs, the engine's own exact checks (torus
//    triangulation valid and regular, contact edges, no overlap), with flips and
//    collisions across the seam (and on a cylinder across the padded seam, and wall
//    impacts) counted and required;
//  * certified periodic runs are deterministic (the same event hash twice), also through
//    `kinetri run --number certified`.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <random>
#include <regex>
#include <sstream>
#include <string>

#include "cli/run_command.hpp"
#include "kinetic/engine_scenes.hpp"
#include "kinetri/kinetic/engine.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/scene/reader.hpp"
#include "support/periodic_scenes.hpp"
#include "support/verify_support.hpp"
#include "verify/shadow_verifier.hpp"

namespace kinetri {
namespace {

using kinetic::DiscInit;
using kinetic::Engine;
using kinetic::EngineConfig;
using kinetic::EventKind;
using triangulation::Cell;

namespace fs = std::filesystem;
const fs::path kScenes = fs::path(KINETRI_SOURCE_DIR) / "data" / "scenes";

// The torus gas: kinetic::testing::periodic_gas (tests/support/periodic_scenes.hpp), a
// jittered lattice shifted by half a cell and wrapped, so discs straddle the seams at t = 0.
using kinetic::testing::periodic_gas;

/// nx x ny discs in a width x height box periodic in x (walls at the bottom and top),
/// shifted by half a cell along x and wrapped (a column straddles the seam).
EngineConfig channel_gas(int nx, int ny, double width, double height, double r_min, double r_max, double speed,
                         std::uint64_t seed) {
  EngineConfig c;
  c.width = width;
  c.height = height;
  c.periodic_x = true;
  std::mt19937_64 rng(seed);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1p-53; };
  const double cw = width / nx, ch = height / ny;
  for (int row = 0; row < ny; ++row)
    for (int col = 0; col < nx; ++col) {
      const double r = r_min + (r_max - r_min) * uniform();
      const double x = std::fmod((col + 0.5) * cw + (2 * uniform() - 1) * (cw / 2 - r) * 0.9 + cw / 2, width);
      const double y = (row + 0.5) * ch + (2 * uniform() - 1) * (ch / 2 - r) * 0.9;
      const double angle = 2 * M_PI * uniform();
      c.discs.push_back({x, y, r, r * r, speed * std::cos(angle), speed * std::sin(angle)});
    }
  return c;
}

/// A k x k grid on the torus of side k / 8 with spacing 1/8 and radius 1/32 (all binary):
/// every cell's four discs are exactly co-power-circular at t = 0, across the seam too,
/// so the flip certificates start at exactly 0 and the filter cannot decide them. The
/// grid is offset by 1/16 so that the seam runs between columns. Velocities of few bits.
EngineConfig torus_grid(int k, std::uint64_t seed) {
  EngineConfig c;
  c.width = c.height = k * 0.125;
  c.periodic_x = c.periodic_y = true;
  std::mt19937_64 rng(seed);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const double vx = static_cast<int>(rng() % 33) / 16.0 - 1, vy = static_cast<int>(rng() % 33) / 16.0 - 1;
      c.discs.push_back({0.0625 + 0.125 * i, 0.0625 + 0.125 * j, 0x1p-5, 1.0, vx, vy});
    }
  return c;
}

verify::VerifyReport expect_clean(const std::string& name, const EngineConfig& base, std::uint64_t events,
                                  std::uint64_t oracle_every = 25) {
  EngineConfig config = base;
  config.certified = true;
  Engine<double> engine(config);
  verify::VerifyOptions o;
  o.oracle_every = oracle_every;
  o.command = "certified periodic " + name;
  verify::ShadowVerifier<double> v(engine, o);
  v.run(std::numeric_limits<double>::infinity(), events);
  const verify::VerifyReport r = v.report();
  std::string broken;
  for (const std::string& b : r.broken()) broken += " " + b;
  std::cout << "[certified periodic verify] " << name << ": " << r.events_checked << " events, " << r.slots_checked
            << " slots, " << r.oracle_checks << " state checks, " << r.kernel_solves << " kernel solves, exact slots "
            << engine.certified_stats().exact_slots << ", exact orders " << engine.certified_stats().exact_orders
            << (broken.empty() ? "" : ", broken:" + broken) << "\n";
  for (const verify::Finding& f : r.worst)
    if (f.violation) std::cout << "  event " << f.event << " " << f.kind << ": " << f.what << " (" << f.value << ")\n";
  verify::testing::expect_certified_clean(r, name);
  EXPECT_EQ(r.events_checked, events) << name;
  EXPECT_EQ(r.padded_seam_contacts, 0u) << name;
  EXPECT_TRUE(broken.empty()) << name << ":" << broken;
  EXPECT_GE(r.oracle_checks, events / oracle_every) << name;
  return r;
}

struct SeamCounts {
  std::uint64_t checked = 0, flips_across = 0, flips_across_pad = 0, collisions_across = 0, walls = 0;
};

/// A certified run with the engine's exact checks after every event; counts what crossed
/// the seams.
SeamCounts expect_exact_invariants(const EngineConfig& base, std::uint64_t events) {
  EngineConfig config = base;
  config.certified = true;
  Engine<double> engine(config);
  EXPECT_TRUE(engine.periodic());
  const Cell padded = config.periodic_x == config.periodic_y ? Cell{0, 0}
                      : config.periodic_x                   ? Cell{0, 1}
                                                            : Cell{1, 0};
  const auto across_pad = [&](const Cell& c) { return c.x * padded.x + c.y * padded.y != 0; };
  const double e0 = engine.ledger().total();
  SeamCounts sc;
  std::uint64_t seen = 0;
  // The state checks after every event: tests/support/periodic_scenes.hpp.
  sc.checked = kinetic::testing::run_checking_periodic_state(
      engine, events, 1, [&](const Engine<double>& e, const kinetic::Event<double>& ev) {
    ++seen;
    if (ev.kind == EventKind::flip) {
      // The slot's quadrilateral after the flip: the new diagonal's (apply_flip reuses it).
      Cell q[4];
      triangulation::quad_cells(e.tds(), e.corner_cells(), ev.slot, q);
      if (!(q[1] == Cell{}) || !(q[2] == Cell{}) || !(q[3] == Cell{})) ++sc.flips_across;
      if (across_pad(q[1]) || across_pad(q[2]) || across_pad(q[3])) ++sc.flips_across_pad;
    } else if (ev.kind == EventKind::disc_disc) {
      const Cell o = triangulation::edge_offset(e.corner_cells(), ev.slot);
      if (!(o == Cell{})) ++sc.collisions_across;
      EXPECT_FALSE(across_pad(o)) << "a collision across the padded seam at event " << seen;
    } else if (ev.kind == EventKind::disc_wall) {
      ++sc.walls;
    } else {
      ADD_FAILURE() << "a hull event on the torus";
    }
  });
  const double e1 = engine.ledger().total();
  EXPECT_NEAR(e1, e0, 1e-11 * e0);
  return sc;
}

TEST(CertifiedPeriodic, TorusGasIsCleanUnderTheVerifier) {
  expect_clean("torus 36", periodic_gas(36, 1.0, 0.05, 0.05, 1.0, 1), 1500);
  expect_clean("torus 64 polydisperse", periodic_gas(64, 1.0, 0.005, 0.05, 1.0, 2), 1500);
  expect_clean("torus 49 dense", periodic_gas(49, 1.0, 0.06, 0.065, 1.0, 3), 1500);
}

TEST(CertifiedPeriodic, CylinderGasIsCleanUnderTheVerifier) {
  expect_clean("channel 6 x 4", channel_gas(6, 4, 1.0, 0.75, 0.05, 0.07, 1.0, 4), 1500);
  EngineConfig gravity = channel_gas(8, 5, 1.6, 1.0, 0.04, 0.05, 1.0, 8);
  gravity.gy = -2;
  expect_clean("channel under gravity", gravity, 1500);
  // Periodic in y, walls left and right.
  EngineConfig y = channel_gas(6, 4, 1.0, 0.75, 0.05, 0.07, 1.0, 5);
  std::swap(y.width, y.height);
  y.periodic_x = false;
  y.periodic_y = true;
  for (DiscInit& d : y.discs) std::swap(d.x, d.y), std::swap(d.vx, d.vy);
  expect_clean("channel periodic in y", y, 1500);
}

TEST(CertifiedPeriodic, ExactFallbackAcrossTheSeam) {
  // Co-power-circular quadrilaterals everywhere, the seam's included: the filter sends
  // them to exact arithmetic, which must shift the images exactly as the verifier does.
  const int k = 6;
  EngineConfig c = torus_grid(k, 7);
  c.certified = true;
  Engine<double> e(c);
  // Each of the k^2 cells is a co-power-circular quadrilateral whose diagonal is an edge
  // with a certificate exactly 0 at t = 0 (2k - 1 cells straddle the seam): at least that
  // many holders went to exact arithmetic when the schedule was built.
  std::uint64_t across = 0;
  e.tds().for_each_edge([&](triangulation::HalfEdge h) {
    if (!(triangulation::edge_offset(e.corner_cells(), h) == Cell{})) ++across;
  });
  EXPECT_GT(across, 0u);
  EXPECT_GE(e.certified_stats().exact_slots, static_cast<std::uint64_t>(k * k));
  expect_clean("torus grid 6 x 6", torus_grid(k, 7), 600);
  const SeamCounts sc = expect_exact_invariants(torus_grid(k, 8), 1500);
  EXPECT_GT(sc.flips_across, 0u);
  EXPECT_GT(sc.collisions_across, 0u);
}

TEST(CertifiedPeriodic, ExactInvariantsAfterEveryEventAndTheSeamIsCrossed) {
  const SeamCounts torus = expect_exact_invariants(periodic_gas(49, 1.0, 0.04, 0.06, 1.0, 11), 3000);
  EXPECT_GT(torus.flips_across, 0u);
  EXPECT_GT(torus.collisions_across, 0u);
  EXPECT_EQ(torus.walls, 0u);
  const SeamCounts channel = expect_exact_invariants(channel_gas(6, 4, 1.0, 0.75, 0.05, 0.07, 1.0, 12), 3000);
  EXPECT_GT(channel.flips_across, 0u);
  EXPECT_GT(channel.flips_across_pad, 0u);
  EXPECT_GT(channel.collisions_across, 0u);
  EXPECT_GT(channel.walls, 0u);
}

TEST(CertifiedPeriodic, ShippedPeriodicScenesAreClean) {
  for (const char* name : {"periodic-gas-1024", "periodic-gas-1024-phi0.3", "periodic-x-channel"}) {
    auto s = scene::read_scene(kScenes / (std::string(name) + ".json"));
    ASSERT_TRUE(s) << name << ": " << s.error().format();
    const EngineConfig c = kinetic::engine_config(s.value());
    ASSERT_TRUE(c.periodic_x || c.periodic_y) << name;
    expect_clean(name, c, 400, 200);
  }
}

TEST(CertifiedPeriodic, RunsAreDeterministic) {
  for (const EngineConfig& base : {periodic_gas(36, 1.0, 0.04, 0.06, 1.0, 21), channel_gas(6, 4, 1.0, 0.75, 0.05, 0.07, 1.0, 22)}) {
    EngineConfig c = base;
    c.certified = true;
    Engine<double> a(c), b(c);
    a.run(1e9, 4000);
    b.run(1e9, 4000);
    EXPECT_EQ(a.counts().total, 4000u) << a.error();
    EXPECT_EQ(a.event_hash(), b.event_hash());
    for (std::uint32_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a.position(i).x, b.position(i).x);
      EXPECT_EQ(a.position(i).y, b.position(i).y);
    }
  }
}

std::string event_hash_of(const fs::path& dir) {
  const std::string summary = testing::read_all(dir / "summary.json");
  std::smatch m;
  if (!std::regex_search(summary, m, std::regex("\"event_hash\" *: *\"([0-9a-f]+)\""))) return "";
  return m[1];
}

TEST(CertifiedPeriodic, CliRunsAreDeterministic) {
  for (const char* name : {"periodic-gas-1024", "periodic-x-channel"}) {
    std::string hashes[2];
    for (int k = 0; k < 2; ++k) {
      const fs::path dir =
          fs::temp_directory_path() / ("kinetri-cert-periodic-" + std::to_string(::getpid()) + "-" + name + std::to_string(k));
      fs::remove_all(dir);
      const auto r = testing::run_kinetri("run '" + (kScenes / (std::string(name) + ".json")).string() +
                                          "' --number certified --max-events 3000 --quiet --out '" + dir.string() + "'");
      EXPECT_EQ(r.exit_code, 0) << name << ": " << r.out << r.err;
      hashes[k] = event_hash_of(dir);
      fs::remove_all(dir);
    }
    EXPECT_FALSE(hashes[0].empty()) << name;
    EXPECT_EQ(hashes[0], hashes[1]) << name;
  }
}

}  // namespace
}  // namespace kinetri
