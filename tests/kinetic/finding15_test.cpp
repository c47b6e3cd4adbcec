// Finding 15 (docs/fuzzing.md): a mutant of finding 12's CI input, 9 discs, no gravity; 2, 5
// and 6 move along one line after wall bounces (velocities equal up to a few ulps, positions
// on the line up to rounding). Certified mode failed strict checks after events 252, 272,
// 293, 302, 307, 326 and 386 (on 6029117): a flip or hull event among 2, 5, 6 was applied at
// the lower end of its enclosure, 1e-10 .. 1.4e-8 s before its exact time F, and the next
// event, which it rescheduled, was decided exactly from F and came within 3e-12 s after F;
// so check_time() lay before F, where the new edge is illegal (or its face clockwise).
// Finding 9 (b)'s clock move (to F rounded down) repairs it. Certified mode promises that every check passes, so after every
// event the triangulation must be valid and regular at check_time (exact predicates on the
// exact motions) and every touching pair an edge, strictly.
//
// double and mpfr-256 fail this scene at events 9 and 10 (finding 14's pattern, an impact
// knocking a line disc off its line); they get no test here until that is fixed.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>

#include "kinetri/kinetic/engine.hpp"

namespace kinetri::kinetic {
namespace {

// Decoded from the 181-byte mutant in docs/fuzzing.md item 15 (2, 5, 6 on y = x + 512 as in
// the CI input; 2, 3, 4, 8 on y = 8192).
EngineConfig finding15_scene() {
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

// Runs `events` events, checking exactly after each one (skipped only when check_time() ==
// now, as the fuzzer does); every check must pass and the run must reach `reach`.
template <class T>
void expect_clean(const EngineConfig& c, std::uint64_t events, double reach, const char* scene) {
  const std::string name =
      std::string(scene) + ", " + number::NumberTraits<T>::name() + (c.certified ? " (certified)" : "");
  Engine<T> engine(c);
  ASSERT_TRUE(engine.has_triangulation()) << name;
  std::uint64_t seen = 0, checked = 0, violations = 0;
  std::string first;
  const auto check = [&](const Engine<T>& e) {
    const T t = e.check_time();
    if (!(t > e.now())) return;
    ++checked;
    std::ostringstream out;
    bool ok = e.tds().is_valid(&out) && e.triangulation_is_valid(&out, t);
    if (ok && !e.contact_edge_violations(0, t).empty()) out << "a touching pair is no edge", ok = false;
    if (!ok && violations++ == 0)
      first = "after event " + std::to_string(seen) + " (t = " +
              std::to_string(number::NumberTraits<T>::to_double(e.now())) + "): " + out.str();
  };
  check(engine);
  engine.run(1e9, events, [&](const Engine<T>& e, const Event<T>&) {
    ++seen;
    check(e);
  });
  EXPECT_EQ(engine.error(), "") << name;
  EXPECT_EQ(seen, events) << name;
  EXPECT_GT(number::NumberTraits<T>::to_double(engine.now()), reach)
      << name << ": the run ends before the finding's instant";
  EXPECT_GT(checked, seen / 2) << name;
  EXPECT_EQ(violations, 0u) << name << ", first " << first;
  std::printf("[finding15] %s: %llu events, %llu checked, %llu violations\n", name.c_str(),
              (unsigned long long)seen, (unsigned long long)checked, (unsigned long long)violations);
}

TEST(Finding15, CertifiedModeStaysRegularAmongThreeCollinearMovingDiscs) {
  // Before finding 9 (b)'s clock move: "edge 2-6 (apices 5, 0) is illegal: not locally
  // regular" after the flip of edge 0-5 at event 252 (t = 431.3), and 6 more failures by
  // event 386 (t = 606).
  EngineConfig c = finding15_scene();
  c.certified = true;
  expect_clean<double>(c, 400, 600.0, "finding 15");
}

}  // namespace
}  // namespace kinetri::kinetic
