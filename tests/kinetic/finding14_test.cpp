// Fuzzing finding 14 (docs/fuzzing.md): five discs exactly on the line y = x + 512; an
// impact knocks disc 5 off the line and, a few picoseconds later, a flip among the line
// discs made a face clockwise before the hull events that share its orientation zero. After
// every event the triangulation must be valid and regular at check_time (exact predicates)
// and every touching pair an edge (tolerance 0), in double, long double and mpfr-256.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>

#include "kinetri/kinetic/engine.hpp"

namespace kinetri::kinetic {
namespace {

// The reproducer data/fuzz/fuzz_triangulation_updates/finding14_line_disc_knocked_off_before_its_hull_events,
// decoded: 8 kept discs, no gravity, e = 1. Discs 0, 2, 4, 5 and 7 lie exactly on y = x + 512,
// 4 and 5 moving along it; 3 (off the line) hits 5 at t = 5.0508.
EngineConfig finding14() {
  EngineConfig c;
  c.width = 0x1.418p+19;
  c.height = 0x1.0fcp+19;
  c.discs = {{0x1.178p+18, 0x1.18p+18, 0x1p+11, 1, 0, 0},
             {0x1.35cp+19, 0x1.04p+19, 0x1.ep+12, 2, 0, 0},
             {0x1.ep+12, 0x1p+13, 0x1p+8, 3, 0, 0},
             {0x1.08p+13, 0x1p+13, 0x1p+8, 3, 0, 0},
             {0x1.ffffffffcp+12, 0x1.0fffffffep+13, 0x1.3fffp+7, 2, -0x1p+9, -0x1p+9},
             {0x1.13ffefffb8002p+13, 0x1.23ffefffb8002p+13, 0x1.8ffd8001p+8, 3, -0x1p+9, -0x1p+9},
             {0x1.17ffffffep+13, 0x1.e00a2d014p+12, 0x1.0cp+6, 2, 0, 0},
             {0x1.78p+14, 0x1.8p+14, 0x1p+11, 3, 0, 0}};
  return c;
}

template <class T>
void expect_finding14_clean(std::uint64_t max_events) {
  const std::string name = number::NumberTraits<T>::name();
  Engine<T> engine(finding14());
  std::uint64_t events = 0, checked = 0, violations = 0;
  std::string first;
  const auto check = [&](const Engine<T>& e) {
    const T t = e.check_time();
    if (!(t > e.now())) return;  // a cluster of events at one clock: checked after it
    ++checked;
    std::ostringstream out;
    if (e.tds().is_valid(&out) && e.triangulation_is_valid(&out, t) &&
        e.contact_edge_violations(0, t).empty())
      return;
    if (violations++ == 0)
      first = "after event " + std::to_string(events) + " (t = " +
              std::to_string(number::NumberTraits<T>::to_double(e.now())) + "): " + out.str();
  };
  check(engine);
  engine.run(1e30, max_events, [&](const Engine<T>& e, const Event<T>&) {
    ++events;
    check(e);
  });
  EXPECT_EQ(engine.error(), "") << name;
  EXPECT_EQ(events, max_events) << name;
  EXPECT_GT(checked, events / 2) << name;
  EXPECT_EQ(violations, 0u) << name << ", first " << first;
  std::printf("[finding14] %s: %llu events, %llu checked, %llu spurious flips, %llu rebuilds\n", name.c_str(),
              (unsigned long long)events, (unsigned long long)checked,
              (unsigned long long)engine.spurious_flips(), (unsigned long long)engine.degenerate_rebuilds());
}

// Before the fix, double: the impact 3-5 at t = 0x1.434132f38a606p+2 knocks 5 off the line;
// the flip of edge 0-4 (apex 5) came 2.9e-12 s later and made face (4, 5, 0), clockwise
// until the hull events of 5-0 and 5-inf 5.7e-12 s after the flip. mpfr-256 failed the same
// way (face (2, 5, 0)), 1e-74 s after the impact.
TEST(Finding14, FlipAfterAnImpactOnALineWaitsForItsHullEvents) {
  expect_finding14_clean<double>(200);
  expect_finding14_clean<long double>(200);
  number::set_mpfr_bits(256);
  expect_finding14_clean<number::Mpfr>(200);
}

}  // namespace
}  // namespace kinetri::kinetic
