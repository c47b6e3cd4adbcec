// Fuzzing finding 15 (docs/fuzzing.md), the plain engine's part: discs 2, 5, 6 on the line
// y = x + 512, 2, 3, 4, 8 on y = 8192; a flip among them at t = 2.69 left a new edge whose
// certificate had failed exactly already (double, mpfr-256 alike: finding 14's pattern).
// After every event the triangulation must be valid and regular at check_time (exact
// predicates) and every touching pair an edge (tolerance 0), in double, long double and
// mpfr-256. (Certified mode's part of finding 15 is another matter.)
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>

#include "kinetri/kinetic/engine.hpp"

namespace kinetri::kinetic {
namespace {

// The reproducer data/fuzz/fuzz_triangulation_updates/finding15_flip_on_two_lines_before_its_hull_events,
// decoded: 9 kept discs, no gravity, e = 1.
EngineConfig finding15() {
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

template <class T>
void expect_finding15_clean(std::uint64_t max_events) {
  const std::string name = number::NumberTraits<T>::name();
  Engine<T> engine(finding15());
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
  std::printf("[finding15] %s: %llu events, %llu checked, %llu spurious flips, %llu rebuilds\n", name.c_str(),
              (unsigned long long)events, (unsigned long long)checked,
              (unsigned long long)engine.spurious_flips(), (unsigned long long)engine.degenerate_rebuilds());
}

// Before the fix: the flip of slot 16 at t = 0x1.57d05f417d029p+1 (double) made edge 5-3,
// whose exact certificate (5, 3, 0, 6) had failed already, with no T event for it; the
// check after it saw face (6, 3, 5) clockwise (double) or edge 5-3 illegal (mpfr-256), and
// the hull events that repair it came 53 and 113 ulps later (double).
TEST(Finding15Plain, FlipAmongLineDiscsTakesItsNewFacesExactFailures) {
  expect_finding15_clean<double>(200);
  expect_finding15_clean<long double>(200);
  number::set_mpfr_bits(256);
  expect_finding15_clean<number::Mpfr>(200);
}

}  // namespace
}  // namespace kinetri::kinetic
