// Certified mode against an exact recount (recount.hpp): on the shipped scenes and on
// adversarial configurations, every event the certified engine pops is the exact earliest
// of all holders, of the right kind, never after its exact time. The plain double engine
// runs on the same inputs and its violations are printed (a finding, not a failure).
// KINETRI_CERTIFIED_EVENTS=N raises the event counts (default: what a test run affords).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <random>

#include "certified/recount.hpp"
#include "kinetri/kinetic/certified.hpp"
#include "kinetri/kinetic/engine.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri::certified_test {
namespace {

using kinetic::DiscInit;
using kinetic::Engine;
using kinetic::EngineConfig;
using kinetic::Event;

std::uint64_t events_for(std::uint64_t default_events) {
  if (const char* s = std::getenv("KINETRI_CERTIFIED_EVENTS")) return std::strtoull(s, nullptr, 10);
  return default_events;
}

struct Outcome {
  Report report;
  std::string error;
  std::uint64_t events;
  kinetic::CertifiedStats stats;
  double seconds;
};

Outcome recount(EngineConfig c, bool certified, std::uint64_t events) {
  c.certified = certified;
  const auto t0 = std::chrono::steady_clock::now();
  Engine<double> engine(c);
  Recount rc(engine);
  engine.run(std::numeric_limits<double>::infinity(), events,
             [&](const Engine<double>&, const Event<double>& e) { rc.check(e); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {rc.report(), engine.error(), engine.counts().total, engine.certified_stats(), seconds};
}

/// Certified: clean and error-free. Double: the same recount, printed.
void expect_certified_exact(const std::string& name, const EngineConfig& c, std::uint64_t events) {
  const Outcome cert = recount(c, true, events);
  std::cout << "[recount] " << name << " certified: " << cert.report.summary() << "; exact slots "
            << cert.stats.exact_slots << ", exact orders " << cert.stats.exact_orders << ", close calls "
            << cert.stats.close_calls << " (" << cert.seconds << " s)\n";
  EXPECT_TRUE(cert.error.empty()) << name << ": " << cert.error;
  EXPECT_GT(cert.events, 0u) << name;
  EXPECT_EQ(cert.report.events, cert.events) << name;
  EXPECT_TRUE(cert.report.clean()) << name << ": " << cert.report.summary() << "\n"
                                   << cert.report.first_problem << cert.report.first_late;
  // Accuracy, not a decision. Every event happens at the lower end of its enclosure, made
  // exact when wider than kTightening (relative): that is certified mode's promise for
  // event times, checked here against CGAL (the factor covers normalizing by the exact
  // time instead of the enclosure's upper end). Impacts' enclosures are a few ulps of
  // their conditioning, far inside it in these scenes (docs/certified.md).
  const double* by_kind = cert.report.max_error_by_kind;
  const double promise = kinetic::certified::kTightening * (1 + 0x1p-20);
  EXPECT_LE(by_kind[static_cast<int>(kinetic::EventKind::disc_disc)], 1e-11) << name;
  EXPECT_LE(by_kind[static_cast<int>(kinetic::EventKind::disc_wall)], 1e-11) << name;
  EXPECT_LE(by_kind[static_cast<int>(kinetic::EventKind::hull)], promise) << name;
  EXPECT_LE(by_kind[static_cast<int>(kinetic::EventKind::flip)], promise) << name;
  const Outcome dbl = recount(c, false, events);
  std::cout << "[recount] " << name << " double:    " << dbl.report.summary()
            << (dbl.error.empty() ? "" : "; stopped: " + dbl.error) << "\n";
  if (!dbl.report.first_problem.empty()) std::cout << "[recount]   first: " << dbl.report.first_problem << "\n";
}

EngineConfig from_file(const std::string& path) {
  auto s = scene::read_scene(path);
  EXPECT_TRUE(static_cast<bool>(s)) << path;
  return kinetic::engine_config(s.value());
}

TEST(CertifiedRecount, ShippedScenes) {
  // The recount models static walls only (its wall holders are polynomial): the seed
  // scenes' shaken walls are outside it (certified_verify_test covers those scenes).
  int recounted = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(KINETRI_SOURCE_DIR) + "/data/scenes")) {
    if (entry.path().extension() != ".json") continue;
    const EngineConfig c = from_file(entry.path().string());
    bool moving = false;
    for (const auto& w : c.walls) moving = moving || w.normal.active();
    if (moving) {
      std::cout << "[recount] " << entry.path().filename().string() << ": moving walls, outside the recount\n";
      continue;
    }
    if (c.periodic_x || c.periodic_y) {  // the recount is planar (certified_periodic_test verifies the torus)
      std::cout << "[recount] " << entry.path().filename().string() << ": periodic, outside the planar recount\n";
      continue;
    }
    ++recounted;
    expect_certified_exact(entry.path().filename().string(), c, events_for(150));
  }
  EXPECT_GE(recounted, 4);  // default, gas-1024, grid, ring
}

/// An exactly cocircular k x k grid (binary spacing and radius: every cell's four discs
/// are co-power-circular at t = 0, the seed's grid start) with random velocities of few bits.
EngineConfig cocircular_grid(int k, std::uint64_t seed, bool at_rest) {
  EngineConfig c;
  std::mt19937_64 rng(seed);
  const double spacing = 0x1p-3, r = 0x1p-5;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const double vx = at_rest ? 0 : static_cast<int>(rng() % 33) / 16.0 - 1;
      const double vy = at_rest ? 0 : static_cast<int>(rng() % 33) / 16.0 - 1;
      c.discs.push_back({spacing * (i + 1), spacing * (j + 1), r, 1.0, vx, vy});
    }
  if (at_rest) c.discs.push_back({0.5625, 0.96875, r, 1.0, 0.125, -1.0});  // a striker
  return c;
}

TEST(CertifiedRecount, CocircularGridMoving) {
  expect_certified_exact("cocircular grid 7x7, moving", cocircular_grid(7, 1, false), events_for(600));
}

TEST(CertifiedRecount, CocircularGridStruck) {
  expect_certified_exact("cocircular grid 7x7 at rest, struck", cocircular_grid(7, 2, true), events_for(600));
}

/// Mirror images about x = 1/2 (1 - x is exact for x in [1/2, 1]): events come in pairs
/// at exactly the same time.
EngineConfig mirrored(int n, std::uint64_t seed) {
  EngineConfig c;
  std::mt19937_64 rng(seed);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1p-53; };
  std::vector<DiscInit> half;
  while (static_cast<int>(half.size()) < n) {
    const double r = 0.03 + 0.02 * uniform();
    const double x = 0.5 + r + 0.01 + (0.5 - 2 * r - 0.02) * uniform(), y = r + (1 - 2 * r) * uniform();
    bool ok = true;
    for (const DiscInit& d : half) ok = ok && std::hypot(d.x - x, d.y - y) > d.r + r + 1e-3;
    if (ok) half.push_back({x, y, r, r * r, uniform() - 0.5, uniform() - 0.5});
  }
  for (const DiscInit& d : half) {
    c.discs.push_back(d);
    c.discs.push_back({1 - d.x, d.y, d.r, d.mass, -d.vx, d.vy});
  }
  return c;
}

TEST(CertifiedRecount, MirroredSimultaneousEvents) {
  expect_certified_exact("mirrored pairs", mirrored(12, 3), events_for(600));
}

/// Newton's cradle: a row of exactly touching discs at rest, hit end-on.
EngineConfig cradle(int n) {
  EngineConfig c;
  const double r = 0x1p-5;
  for (int i = 0; i < n; ++i) c.discs.push_back({0.25 + 2 * r * i, 0.5, r, 1.0, 0, 0});
  c.discs.push_back({0.125, 0.5, r, 1.0, 1.0, 0});
  // Spectators off the line, so that the scene has a 2-D triangulation.
  c.discs.push_back({0.5, 0.875, r, 1.0, 0, 0});
  c.discs.push_back({0.5, 0.125, r, 1.0, 0, 0});
  return c;
}

TEST(CertifiedRecount, NewtonsCradle) { expect_certified_exact("Newton's cradle", cradle(6), events_for(400)); }

/// A symmetric break: a triangle of touching discs (rows of a hexagonal packing) hit by a
/// striker along its axis of symmetry.
EngineConfig triangle_break(int rows) {
  EngineConfig c;
  const double r = 0x1p-5, dy = 2 * r * std::sqrt(3.0) / 2;
  for (int row = 0; row < rows; ++row)
    for (int i = 0; i <= row; ++i) c.discs.push_back({0.5 + (2 * i - row) * r, 0.7 - row * dy, r, 1.0, 0, 0});
  c.discs.push_back({0.5, 0.15, r, 1.0, 0, 2.0});
  return c;
}

TEST(CertifiedRecount, SymmetricBreak) { expect_certified_exact("triangle break", triangle_break(5), events_for(500)); }

EngineConfig lattice(int n, double r_min, double r_max, std::uint64_t seed, double gy) {
  EngineConfig c;
  c.gy = gy;
  std::mt19937_64 rng(seed);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1p-53; };
  const int k = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double cell = 1.0 / k;
  for (int i = 0; i < n; ++i) {
    const double r = r_min + (r_max - r_min) * uniform(), room = cell / 2 - r;
    const double x = (i % k + 0.5) * cell + (2 * uniform() - 1) * room * 0.9;
    const double y = (i / k + 0.5) * cell + (2 * uniform() - 1) * room * 0.9;
    const double a = 2 * M_PI * uniform();
    c.discs.push_back({x, y, r, r * r, std::cos(a), std::sin(a)});
  }
  return c;
}

TEST(CertifiedRecount, PolydisperseGasUnderGravity) {
  expect_certified_exact("polydisperse gas, gravity", lattice(50, 0.01, 0.05, 4, -9.81), events_for(400));
}

TEST(CertifiedRecount, NearTouchingPairs) {
  EngineConfig c;
  std::mt19937_64 rng(17);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1p-53; };
  const double r = 0.03, gap = 1e-9;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const double cx = 0.15 + 0.23 * i + 0.01 * uniform(), cy = 0.15 + 0.23 * j + 0.01 * uniform();
      const double a = 2 * M_PI * uniform(), h = r + gap / 2;
      c.discs.push_back({cx + h * std::cos(a), cy + h * std::sin(a), r, 1.0, uniform() - 0.5, uniform() - 0.5});
      c.discs.push_back({cx - h * std::cos(a), cy - h * std::sin(a), r, 1.0, uniform() - 0.5, uniform() - 0.5});
    }
  expect_certified_exact("near-touching pairs", c, events_for(400));
}

TEST(CertifiedRecount, ThreeDiscsAllPairs) {
  EngineConfig c;
  c.discs.push_back({0.25, 0.5, 0x1p-4, 1.0, 1.0, 0});
  c.discs.push_back({0.5, 0.5, 0x1p-4, 1.0, 0, 0});
  c.discs.push_back({0.75, 0.5, 0x1p-4, 1.0, -1.0, 0});  // two collisions at the same time
  expect_certified_exact("three discs (all pairs)", c, events_for(200));
}

}  // namespace
}  // namespace kinetri::certified_test
