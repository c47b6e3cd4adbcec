// Strict runs for the fuzz findings' regression tests: a scene stepped event by event and
// checked exactly after each one at check_time() (valid, regular by exact predicates on the
// exact motions, every touching pair an edge, tolerance 0); a check is skipped only when
// check_time() == now (a cluster of events at one clock is checked after it), as the fuzzer
// does; every check must pass, or, where a run asks for the fuzzer's rounding policy
// (StrictRunExpects::repair_window), a failure must be repaired within a few checks. And
// the finding scenes that more than one test reads.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>

#include "kinetri/kinetic/engine.hpp"

namespace kinetri::kinetic::testing {

/// Finding 15 (docs/fuzzing.md item 15), decoded from its 181-byte mutant (the corpus file
/// finding15_flip_on_two_lines_before_its_hull_events): 9 discs, no gravity, e = 1; 2, 5, 6
/// on y = x + 512 as in finding 12's CI input, 2, 3, 4, 8 on y = 8192.
inline EngineConfig finding15_scene() {
  EngineConfig c;
  c.width = 0x1.418p+19;
  c.height = 0x1.0fcp+19;
  c.discs = {{0x1.178p+18, 0x1.18p+18, 0x1p+11, 1, 0, 0},
             {0x1.35cp+19, 0x1.04p+19, 0x1.ep+12, 2, 0, 0},
             {0x1.ep+12, 0x1p+13, 0x1p+8, 3, 0, 0},
             {0x1.05p+16, 0x1p+13, 0x1p+8, 2, 0x1p+9, 0x1.6p+14},
             {0x1.8fp+17, 0x1p+13, 0x1p+8, 3, 0, 0},
             {0x1.ffffffffcp+12, 0x1.0fffffffep+13, 0x1.3fffp+8, 2, -0x1p+9, -0x1p+9},
             {0x1.13ffefffb8002p+13, 0x1.23ffefffb8002p+13, 0x1.8ffd8001p+8, 3, -0x1p+9, -0x1p+9},
             {0x1.8ffffffffep+17, 0x1.e0417fffcp+12, 0x1.a2dp+6, 2, 0, 0},
             {0x1.c78p+18, 0x1p+13, 0x1p+8, 1, 0, 0}};
  return c;
}

/// What a strict run expects beyond its checks; the defaults expect nothing more.
struct StrictRunExpects {
  /// When finite, the run's clock must pass it (the finding's instant).
  double reach = -std::numeric_limits<double>::infinity();
  /// When > 0, at least this many flips at the clock must have been refuted exactly
  /// (Engine::spurious_flips): the finding's repair must have acted in the run.
  std::uint64_t spurious_flips = 0;
  /// The run's end time (Engine::run's `until`); by default none: the run ends after its events.
  double until = 1e30;
  /// Whether the run must make all its `events` events; false for a run to `until` that ends
  /// there with fewer.
  bool all_events = true;
  /// When > 0, at least this many events must have been deferred (Engine::deferred_events):
  /// the finding's repair must have acted in the run.
  std::uint64_t deferred_events = 0;
  /// When > 0, at least this many degenerate rebuilds (Engine::degenerate_rebuilds): the
  /// degenerate path must have been taken in the run.
  std::uint64_t degenerate_rebuilds = 0;
  /// When > 0, the fuzzer's rounding policy (docs/fuzzing.md) instead of "every check
  /// passes": a floating type may order events that are simultaneous exactly a few ulps
  /// apart, so a check between them can fail; no more than this many checks in a row may
  /// fail, and the run's last check must pass. 0: strict.
  std::uint64_t repair_window = 0;
};

/// Runs `events` events of c in T (up to `expects.until`), checking strictly after each: every
/// check must pass (or, with `expects.repair_window`, the rounding policy must hold), the run
/// must end without an error, make all its events (unless `expects.all_events` is false) and
/// check more than half of them, and what `expects` names must hold.
template <class T>
void expect_strictly_clean(const EngineConfig& c, std::uint64_t events, const std::string& scene,
                           const StrictRunExpects& expects = {}) {
  const std::string name = scene + ", " + number::NumberTraits<T>::name() + (c.certified ? " (certified)" : "");
  Engine<T> engine(c);
  ASSERT_TRUE(engine.has_triangulation()) << name;
  std::uint64_t seen = 0, checked = 0, violations = 0, failing = 0, longest = 0;
  std::string first;
  const auto check = [&](const Engine<T>& e) {
    const T t = e.check_time();
    if (!(t > e.now())) return;
    ++checked;
    std::ostringstream out;
    bool ok = e.tds().is_valid(&out) && e.triangulation_is_valid(&out, t);
    const auto bad = e.contact_edge_violations(0, t);
    if (ok && !bad.empty()) {
      out << "touching discs " << bad[0].first << ", " << bad[0].second << " are not an edge";
      ok = false;
    }
    if (ok) {
      failing = 0;
      return;
    }
    longest = std::max(longest, ++failing);
    if (violations++ == 0)
      first = "after event " + std::to_string(seen) + " (t = " +
              std::to_string(number::NumberTraits<T>::to_double(e.now())) + "): " + out.str();
  };
  check(engine);
  engine.run(expects.until, events, [&](const Engine<T>& e, const Event<T>&) {
    ++seen;
    check(e);
  });
  EXPECT_EQ(engine.error(), "") << name;
  if (expects.all_events) {
    EXPECT_EQ(seen, events) << name;
  }
  if (expects.reach > -std::numeric_limits<double>::infinity()) {
    EXPECT_GT(number::NumberTraits<T>::to_double(engine.now()), expects.reach)
        << name << ": the run ends before the finding's instant";
  }
  if (expects.spurious_flips > 0) {
    EXPECT_GE(engine.spurious_flips(), expects.spurious_flips) << name << ": no flip at the clock was refuted";
  }
  if (expects.deferred_events > 0) {
    EXPECT_GE(engine.deferred_events(), expects.deferred_events) << name << ": no event was deferred";
  }
  if (expects.degenerate_rebuilds > 0) {
    EXPECT_GE(engine.degenerate_rebuilds(), expects.degenerate_rebuilds)
        << name << ": the degenerate path was not taken";
  }
  EXPECT_GT(checked, seen / 2) << name;
  if (expects.repair_window > 0) {
    EXPECT_LE(longest, expects.repair_window) << name << ", first " << first;
    EXPECT_EQ(failing, 0u) << name << ": the run ends with an invalid triangulation, first " << first;
  } else {
    EXPECT_EQ(violations, 0u) << name << ", first " << first;
  }
  std::printf("[strict run] %s: %llu events, %llu checked, %llu violations (longest run %llu), %llu spurious flips, "
              "%llu deferred, %llu rebuilds\n",
              name.c_str(), (unsigned long long)seen, (unsigned long long)checked,
              (unsigned long long)violations, (unsigned long long)longest,
              (unsigned long long)engine.spurious_flips(), (unsigned long long)engine.deferred_events(),
              (unsigned long long)engine.degenerate_rebuilds());
}

}  // namespace kinetri::kinetic::testing
