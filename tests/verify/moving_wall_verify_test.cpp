// The shadow verifier on moving walls: every moving-wall contact time the run uses is
// checked against the MPFI enclosure of the first contact (verify/wall_roots_certified)
// for the exact disc state. Clean on the shipped shaken scenes (data/scenes/seed-*.json),
// plain double and certified mode; a contact time moved by 1e-6 of its distance from the
// clock is named in `worst` with its event. The order of moving-wall events and overlaps
// with moving walls are decided against the same enclosures: a moving-wall contact delayed
// past another event is an order inversion, a contact erased lets the disc into the wall
// (an overlap, and a missed contact), both named at their events.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>

#include "kinetic/engine_scenes.hpp"
#include "kinetri/kinetic/engine.hpp"
#include "kinetri/kinetic/engine_inspector.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/scene/reader.hpp"
#include "support/verify_support.hpp"
#include "verify/shadow_verifier.hpp"
#include "verify/state_checks.hpp"

namespace kinetri::verify {
namespace {

namespace fs = std::filesystem;
using Insp = kinetic::EngineInspector<double>;
constexpr double kForever = std::numeric_limits<double>::infinity();
const fs::path kScenes = fs::path(KINETRI_SOURCE_DIR) / "data" / "scenes";

kinetic::EngineConfig seed_config(const std::string& name, bool certified) {
  auto scene = scene::read_scene(kScenes / name);
  EXPECT_TRUE(scene) << name;
  kinetic::EngineConfig c = kinetic::engine_config(scene.value());
  c.certified = certified;
  return c;
}

VerifyReport verify(const kinetic::EngineConfig& c, std::uint64_t events, const FaultHook<double>& hook = {},
                    std::uint64_t oracle_every = 100) {
  return testing::verify(c, events, oracle_every, hook);
}

/// The slot of the earliest queued moving-wall contact (not a recheck), if any.
std::optional<kinetic::Event<double>> earliest_moving_wall(const kinetic::Engine<double>& e) {
  const auto& q = Insp::queue(e);
  std::optional<kinetic::Event<double>> best;
  for (std::uint32_t s = Insp::wall_slot0(e); s < q.slots(); ++s) {
    if (!q.contains(s)) continue;
    const kinetic::Event<double>& ev = q.at(s);
    if (ev.kind != kinetic::EventKind::disc_wall || ev.data >= 4 || Insp::wall_amplitude(e, ev.data) == 0) continue;
    if (!best || ev.time < best->time) best = ev;
  }
  return best;
}

TEST(MovingWallVerify, SeedScenesAreCleanAndEveryMovingWallTimeIsChecked) {
  for (const char* name : {"seed-grid.json", "seed-horizontal.json", "seed-shear.json", "seed-vertical.json"})
    for (const bool certified : {false, true}) {
      const kinetic::EngineConfig c = seed_config(name, certified);
      const auto t0 = std::chrono::steady_clock::now();
      {
        kinetic::Engine<double> plain(c);
        plain.run(kForever, 300);
      }
      const double plain_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const VerifyReport r = verify(c, 300);
      std::string broken;
      for (const std::string& b : r.broken()) broken += " " + b;
      std::cout << "[moving walls] " << name << (certified ? " certified" : " double") << ": "
                << r.events_checked << " events, moving-wall times checked " << r.wall_times.checked
                << " (computed " << r.wall_times.computed << "), max error " << r.wall_times.max_rel_error
                << ", unchecked " << r.wall_moving_unchecked << (broken.empty() ? "" : ", broken:" + broken) << "\n";
      const auto& m = r.moving_walls;
      std::cout << "[moving walls] " << name << (certified ? " certified" : " double") << ": overlap checks "
                << m.overlap_checks << " (undecided " << m.overlaps_undecided << ", max depth " << m.max_depth
                << "), claims " << m.claims_checked << " (undecided " << m.claims_undecided << "), order compared "
                << m.order_compared << " (undecided " << m.order_undecided << ", pops unchecked "
                << m.order_unchecked << "); verify " << r.seconds << " s (moving-wall claims and overlaps "
                << m.seconds << " s), plain " << plain_s << " s\n";
      // Plain double breaks grid invariants on seed-grid (an exactly cocircular start, not
      // a wall matter); certified mode holds them all, and so does double on the others.
      if (certified || std::string(name) != "seed-grid.json") { EXPECT_TRUE(r.broken().empty()) << name << broken; }
      // Overlaps with the moving walls and their order were checked, and hold.
      EXPECT_GT(m.overlap_checks, 0u) << name;
      EXPECT_EQ(m.overlaps, 0u) << name;
      EXPECT_GT(m.claims_checked, 0u) << name;
      EXPECT_EQ(r.wall_times.missed, 0u) << name;
      for (const Finding& f : r.worst)
        if (f.violation) { EXPECT_EQ(f.kind.find("disc_wall"), std::string::npos) << name << ": " << f.what; }
      EXPECT_GT(r.wall_times.computed, 0u) << name;
      EXPECT_GT(r.wall_times.computed, r.wall_moving_unchecked) << name;
      // Every moving-wall time is within the double search's tolerance of the certified
      // enclosure, and within 1e-9 of it on these scenes.
      EXPECT_LT(r.wall_times.max_rel_error_computed, 1e-9) << name;
      for (const Finding& f : r.worst) {
        EXPECT_EQ(f.what.find("outside the certified enclosure"), std::string::npos) << name << ": " << f.what;
        EXPECT_EQ(f.what.find("before the certified first contact"), std::string::npos) << name << ": " << f.what;
      }
    }
}

TEST(MovingWallVerify, PerturbedMovingWallTimeIsNamed) {
  const kinetic::EngineConfig c = seed_config("seed-vertical.json", false);
  std::uint64_t planted = 0;
  double planted_at = 0, planted_error = 0;
  const VerifyReport r = verify(c, 400, [&](kinetic::Engine<double>& e, FaultPhase phase, std::uint64_t event) {
    if (planted || phase != FaultPhase::after_step || event < 50) return;
    const auto ev = earliest_moving_wall(e);
    if (!ev) return;
    planted = event;
    planted_at = e.now() + (ev->time - e.now()) * (1 + 1e-6);
    planted_error = (planted_at - ev->time) / planted_at;  // relative to the absolute time
    ASSERT_TRUE(Insp::set_event_time(e, ev->slot, planted_at));
  });
  ASSERT_GT(planted, 0u) << "no moving-wall contact queued after event 50";
  bool named = false;
  for (const Finding& f : r.worst)
    if (f.event == planted && f.what.find("outside the certified enclosure") != std::string::npos) {
      named = true;
      EXPECT_GT(f.value, 0.5 * planted_error);
      EXPECT_NE(f.command.find("--max-events " + std::to_string(planted)), std::string::npos);
    }
  EXPECT_TRUE(named) << "the perturbed moving-wall time (event " << planted << ", t = " << planted_at
                     << ") is not in worst";
  EXPECT_GT(r.wall_times.max_rel_error_computed, 0.5 * planted_error);
  EXPECT_GT(planted_error, 1e-10);  // far above the clean runs' errors (<= 2e-12 on the seed scenes)
}

/// The earliest queued event other than in `slot`, if any.
std::optional<kinetic::Event<double>> earliest_other(const kinetic::Engine<double>& e, std::uint32_t slot) {
  const auto& q = Insp::queue(e);
  std::optional<kinetic::Event<double>> best;
  for (std::uint32_t s = 0; s < q.slots(); ++s) {
    if (s == slot || !q.contains(s) || Insp::is_recheck(q.at(s))) continue;
    if (!best || q.at(s).time < best->time) best = q.at(s);
  }
  return best;
}

TEST(MovingWallVerify, MovingWallContactDelayedPastAnotherEventIsAnOrderInversion) {
  const kinetic::EngineConfig c = seed_config("seed-vertical.json", false);
  std::uint64_t planted = 0;
  std::uint32_t disc = 0;
  double other_time = 0;
  const VerifyReport r = verify(c, 400, [&](kinetic::Engine<double>& e, FaultPhase phase, std::uint64_t event) {
    if (planted || phase != FaultPhase::after_step || event < 50) return;
    const auto ev = earliest_moving_wall(e);
    if (!ev) return;
    // The next event after the contact (in another slot): the contact moved just past it.
    const auto other = earliest_other(e, ev->slot);
    if (!other || !(ev->time < other->time)) return;
    planted = event;
    disc = ev->slot - Insp::wall_slot0(e);
    other_time = other->time;
    ASSERT_TRUE(Insp::set_event_time(e, ev->slot, other->time + (other->time - e.now())));
  });
  ASSERT_GT(planted, 0u) << "no moving-wall contact queued before another event after event 50";
  EXPECT_GE(r.order_inversions, 1u);
  bool named = false;
  for (const Finding& f : r.worst)
    if (f.violation && f.what.find("order inversion: a queued disc_wall event") != std::string::npos &&
        std::find(f.discs.begin(), f.discs.end(), disc) != f.discs.end()) {
      named = true;
      EXPECT_GT(f.event, planted);
      EXPECT_GE(f.time, 0.0);
      EXPECT_NE(f.command.find("--max-events " + std::to_string(f.event)), std::string::npos);
    }
  EXPECT_TRUE(named) << "the delayed moving-wall contact of disc " << disc << " (planted after event " << planted
                     << ", moved past t = " << other_time << ") is not named as an order inversion";
  // Its queued time is also outside the certified enclosure of its contact.
  bool outside = false;
  for (const Finding& f : r.worst)
    if (f.event == planted && f.what.find("outside the certified enclosure") != std::string::npos) outside = true;
  EXPECT_TRUE(outside);
}

TEST(MovingWallVerify, DiscLetIntoAMovingWallIsAnOverlap) {
  const kinetic::EngineConfig c = seed_config("seed-vertical.json", false);
  std::uint64_t planted = 0;
  std::uint32_t disc = 0, wall = 0;
  const VerifyReport r = verify(
      c, 400,
      [&](kinetic::Engine<double>& e, FaultPhase phase, std::uint64_t event) {
        if (planted || phase != FaultPhase::before_step || event < 50) return;
        // The moving-wall contact on top of the queue erased (a corrupted queue the log does
        // not see): the disc flies on into the wall.
        const auto& q = Insp::queue(e);
        if (q.empty()) return;
        const kinetic::Event<double> top = q.top();
        if (top.kind != kinetic::EventKind::disc_wall || top.data >= 4 || Insp::wall_amplitude(e, top.data) == 0)
          return;
        planted = event;
        disc = top.slot - Insp::wall_slot0(e);
        wall = top.data;
        ASSERT_TRUE(Insp::erase_event(e, top.slot));
      },
      1);
  ASSERT_GT(planted, 0u) << "no moving-wall contact on top of the queue after event 50";
  EXPECT_GE(r.moving_walls.overlaps, 1u);
  EXPECT_GE(r.overlaps, r.moving_walls.overlaps);
  EXPECT_GT(r.moving_walls.max_depth, 0.0);
  bool named = false, missed = false;
  for (const Finding& f : r.worst) {
    if (f.violation && f.what.find("past the moving") != std::string::npos && f.discs.size() == 2 &&
        f.discs[0] == disc && f.discs[1] == kWall + wall) {
      named = true;
      EXPECT_GE(f.event, planted);
    }
    if (f.violation && f.what.find("missed: a disc_wall event") != std::string::npos &&
        std::find(f.discs.begin(), f.discs.end(), disc) != f.discs.end())
      missed = true;
  }
  EXPECT_TRUE(named) << "disc " << disc << " let into wall " << wall << " after event " << planted
                     << " is not named as an overlap";
  EXPECT_TRUE(missed) << "the erased moving-wall contact of disc " << disc << " is not named as missed";
  std::cout << "[moving walls] erased contact of disc " << disc << " (wall " << wall << ", event " << planted
            << "): overlaps " << r.moving_walls.overlaps << ", max depth " << r.moving_walls.max_depth
            << ", wall_times.missed " << r.wall_times.missed << "\n";
}

TEST(MovingWallVerify, WallWithAmplitudeButNoFrequencyIsStaticAsInTheEngine) {
  // A = 2 cm, f = 0 and a phase: no motion (docs/scene-format.md, "Walls"; the engine's
  // schedule_wall and wall_offset), the wall on its line. The verifier models what the
  // engine simulates: the floor is a static wall, so the run is verified exactly as with
  // A = 0 (the same checks, figure for figure) and no moving-wall check is made.
  kinetic::EngineConfig still = kinetic::testing::lattice_gas(49, 1.0, 0.03, 0.05, 1.0, 7, -9.81);
  still.restitution = 0.8;
  kinetic::EngineConfig idle = still;
  idle.walls[2].normal = {0.02, 0.0, 1.0};
  idle.walls[3].normal = {0.01, 0.0, 0.0};
  for (const kinetic::EngineConfig* c : {&still, &idle}) {
    kinetic::Engine<double> probe(*c);
    for (std::uint32_t k = 0; k < 4; ++k) EXPECT_EQ(probe.wall_offset(k, 0.3), 0.0) << k;
  }
  std::uint64_t hash[2];
  for (int i = 0; i < 2; ++i) {
    kinetic::Engine<double> plain(i ? idle : still);
    plain.run(kForever, 1500);
    hash[i] = plain.event_hash();
  }
  ASSERT_EQ(hash[0], hash[1]) << "the engine does not simulate A != 0, f = 0 as a static wall";
  const VerifyReport a = verify(still, 1500), b = verify(idle, 1500);
  std::string broken;
  for (const std::string& x : b.broken()) broken += " " + x;
  EXPECT_TRUE(b.broken().empty()) << broken;
  EXPECT_GT(b.wall_times.checked, 20u);  // the floor is hit
  EXPECT_FALSE(b.moving_walls.present);
  EXPECT_TRUE(b.wall_note.empty()) << b.wall_note;
  EXPECT_EQ(b.wall_moving_unchecked, 0u);
  EXPECT_EQ(b.moving_walls.claims_checked, 0u);
  EXPECT_EQ(b.moving_walls.overlap_checks, 0u);
  EXPECT_EQ(b.moving_walls.order_compared, 0u);
  EXPECT_EQ(b.events_checked, a.events_checked);
  EXPECT_EQ(b.slots_checked, a.slots_checked);
  EXPECT_EQ(b.predicates.checked, a.predicates.checked);
  EXPECT_EQ(b.wall_times.checked, a.wall_times.checked);
  EXPECT_EQ(b.wall_times.computed, a.wall_times.computed);
  EXPECT_EQ(b.wall_times.max_rel_error, a.wall_times.max_rel_error);
  EXPECT_EQ(b.collision_times.checked, a.collision_times.checked);
  EXPECT_EQ(b.overlaps, a.overlaps);
  EXPECT_EQ(b.energy_balance_error, a.energy_balance_error);
}

}  // namespace
}  // namespace kinetri::verify
