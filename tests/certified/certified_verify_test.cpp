// Certified mode under the shadow verifier (kinetri verify --number certified): on every
// shipped scene and every extreme case, the decisions the verifier checks exactly (signs
// at now, the order of events, the triangulation against CGAL, the contact-edge property,
// overlaps) are all right. The default run affords a few hundred events per file;
// KINETRI_LONG=1 runs 5000.
//
// Seven files that start degenerate (exact grids, a ring, collinear and symmetric starts,
// Newton's cradle) failed here until the verifier's choice of the pop was made with a fresh
// exact-time cache, slots were decided from the applied event's exact time, and certified
// mode kept a chain of exactly simultaneous impacts at one clock (docs/certified.md §8).
// KINETRI_CERTIFIED_CASES=SUBSTRING runs only the files whose name contains it.
// Periodic scenes are verified on the torus's images like the others (certified_periodic_test.cpp
// has longer periodic runs).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "kinetri/kinetic/engine.hpp"
#include "support/strict_run.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/scene/reader.hpp"
#include "support/verify_support.hpp"
#include "verify/shadow_verifier.hpp"

namespace kinetri {
namespace {

namespace fs = std::filesystem;
const fs::path kData = fs::path(KINETRI_SOURCE_DIR) / "data";

std::vector<fs::path> scene_files() {
  std::vector<fs::path> out;
  for (const char* dir : {"scenes", "extremes"})
    for (const auto& f : fs::directory_iterator(kData / dir))
      if (f.path().extension() == ".json") out.push_back(f.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(CertifiedVerify, EveryShippedSceneAndExtremeCaseIsClean) {
  const bool long_run = std::getenv("KINETRI_LONG") != nullptr;
  const std::uint64_t events = long_run ? 5000 : 150;
  const std::vector<fs::path> files = scene_files();
  ASSERT_GE(files.size(), 20u);  // data/scenes and data/extremes
  std::size_t checked = 0;
  for (const fs::path& file : files) {
    const std::string name = file.parent_path().filename().string() + "/" + file.filename().string();
    if (const char* only = std::getenv("KINETRI_CERTIFIED_CASES"); only && name.find(only) == std::string::npos)
      continue;
    auto scene = scene::read_scene(file);
    ASSERT_TRUE(scene) << name << ": " << scene.error().format();
    kinetic::EngineConfig config = kinetic::engine_config(scene.value());
    config.certified = true;
    ++checked;
    const auto t0 = std::chrono::steady_clock::now();
    kinetic::Engine<double> engine(config);
    verify::VerifyOptions o;
    o.oracle_every = 50;
    o.command = "kinetri verify " + name + " --number certified";
    verify::ShadowVerifier<double> v(engine, o);
    v.run(std::numeric_limits<double>::infinity(), events);
    const verify::VerifyReport r = v.report();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::string broken;
    for (const std::string& b : r.broken()) broken += " " + b;
    std::cout << "[certified verify] " << name << ": " << r.events_checked << " events, " << r.rechecks_checked
              << " rechecks, " << r.slots_checked << " slots, " << r.oracle_checks << " state checks, "
              << r.kernel_solves << " kernel solves, flip error " << r.flip_roots.max_rel_error
              << ", contact error " << r.collision_times.max_rel_error << ", moving walls unchecked "
              << r.wall_moving_unchecked << ", state checks deferred " << r.oracle_deferred << " (" << r.oracle_deferred_checked
              << " decided at their own time)" << (broken.empty() ? "" : ", broken:" + broken) << " (" << s << " s)\n";
    verify::testing::expect_certified_clean(r, name);
    EXPECT_GE(r.oracle_checks, 1u) << name;
    if (engine.has_triangulation()) {  // every deferred check still decided at its own time
      EXPECT_EQ(r.oracle_deferred_checked, r.oracle_deferred) << name;
    }
    int shown = 0;
    for (const verify::Finding& f : r.worst)
      if (f.violation && !broken.empty() && shown++ < 3) {
        std::cout << "  event " << f.event << " t = " << f.time << " " << f.kind << " discs";
        for (std::uint32_t d : f.discs) std::cout << " " << d;
        std::cout << ": " << f.what << " (" << f.value << ")\n";
      }
  }
  if (!std::getenv("KINETRI_CERTIFIED_CASES")) {
    EXPECT_GE(checked, 19u);  // the three periodic scenes included
  }
}

// Fuzzing finding 15 (tests/kinetic/finding15_test.cpp): discs 2, 5, 6 co-moving on one
// line. Before finding 9 (b)'s clock move, seven checks halfway to the next event lay before
// the exact time of the flip or hull event just applied, where its new edge is illegal; the
// verifier moved each such state check to a later event (oracle_deferred), where the state
// was regular again, and reported the run clean. Now the engine's clock moves past those
// exact times, and a deferred check still decides the triangulation at its own time.
TEST(CertifiedVerify, Finding15StateChecksAmongCoMovingCollinearDiscs) {
  kinetic::EngineConfig c = kinetic::testing::finding15_scene();
  c.certified = true;
  const verify::VerifyReport r = verify::testing::verify(c, 400, 1);
  std::cout << "[certified verify] finding 15: " << r.events_checked << " events, " << r.oracle_checks
            << " state checks, " << r.oracle_deferred << " deferred (" << r.oracle_deferred_checked
            << " decided at their own time, " << r.oracle_deferred_mismatches << " not regular there)\n";
  verify::testing::expect_certified_clean(r, "finding 15");
  EXPECT_EQ(r.events_checked, 400u);
  EXPECT_EQ(r.oracle_deferred_checked, r.oracle_deferred);
  EXPECT_EQ(r.oracle_deferred_mismatches, 0u);
  // Every event's check is made, but those whose next event shares the clock.
  EXPECT_GE(r.oracle_checks + r.oracle_deferred, 390u);
}

}  // namespace
}  // namespace kinetri
