// Fuzzing finding 13 (docs/fuzzing.md): equal discs on a dyadic grid (cocircular cells) and
// a flip that T reads "fails now" at an impact's clock while the exact certificate holds.
// After every event the triangulation must be valid and regular at check_time (exact
// predicates) and every touching pair an edge (tolerance 0), in double, long double and
// mpfr-256.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>

#include "kinetri/kinetic/engine.hpp"

namespace kinetri::kinetic {
namespace {

// The reproducer, decoded (KINETRI_FUZZ_VERBOSE=1): 14 kept discs, no gravity, e = 1. A
// mutant (data/fuzz/.../finding13_diagonal_fails_again_after_an_impact) differs only in the
// x velocity of disc 10, vx10.
EngineConfig finding13(double vx10 = 0x1p-30) {
  EngineConfig c;
  c.width = 0x1.24ep-21;
  c.height = 0x1.2cep-21;
  c.discs = {{0x1.bcp-26, 0x1.bcp-26, 0x1.4p-27, 1, -0x1.2p-29, 0x1.ecp-27},
             {0x1.bcp-26, 0x1.dep-25, 0x1.4p-27, 2, 0x1p-33, 0x1.08p-27},
             {0x1.bcp-26, 0x1.6fp-24, 0x1.4p-27, 3, -0x1.6p-27, -0x1.48p-27},
             {0x1.bcp-26, 0x1.efp-24, 0x1.4p-27, 1, 0x1.28p-28, -0x1.3p-27},
             {0x1.dep-25, 0x1.bcp-26, 0x1.4p-27, 2, -0x1.cp-31, 0x1.88p-28},
             {0x1.dep-25, 0x1.dep-25, 0x1.4p-27, 3, -0x1.58p-27, -0x1.64p-27},
             {0x1.44p-26, 0x1.17p-24, 0x1.4p-29, 1, -0x1.6cp-27, 0x1p-33},
             {0x1.efp-24, 0x1.5bcp-22, 0x1.4p-27, 2, 0x1.6p-30, 0x1p-33},
             {0x1.a7cp-22, 0x1.05ep-21, 0x1p-29, 3, -0x1.4cp-27, 0x1p-33},
             {0x1.abcp-22, 0x1.13ep-21, 0x1p-29, 1, -0x1.34p-27, 0x1p-33},
             {0x1.bbcp-22, 0x1.23ep-21, 0x1p-29, 2, vx10, 0x1p-33},
             {0x1.23ep-21, 0x1.bbcp-22, 0x1p-29, 3, 0x1.6p-28, 0x1p-33},
             {0x1.a4bfffffffffep-22, 0x1.07p-21, 0x1.cp-30, 2, 0x1.88p-28, -0x1.54p-27},
             {0x1.efp-24, 0x1.efp-24, 0x1.4p-27, 3, 0x1.78p-28, 0x1.88p-28}};
  return c;
}

template <class T>
void expect_finding13_clean(double vx10, std::uint64_t max_events, bool spurious) {
  const std::string name = number::NumberTraits<T>::name();
  Engine<T> engine(finding13(vx10));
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
  if (spurious) EXPECT_GE(engine.spurious_flips(), 1u) << name << ": no flip at the clock was refuted";
  EXPECT_GT(checked, events / 2) << name;
  EXPECT_EQ(violations, 0u) << name << ", first " << first;
  std::printf("[finding13] %s: %llu events, %llu checked, %llu spurious flips, %llu rebuilds\n", name.c_str(),
              (unsigned long long)events, (unsigned long long)checked,
              (unsigned long long)engine.spurious_flips(), (unsigned long long)engine.degenerate_rebuilds());
}

// Before the fix, double: the impact 8-12 at t = 0x1.4d843bedc2bfdp-48 rescheduled edge 10-11
// (apices 9, 8), whose quadrilateral is cocircular up to ~1e-44 there; T read its certificate
// "fails now" (exactly it is positive and growing) and flipped it at the impact's clock. The
// new edge 9-11 is exactly illegal from then on, and its certificate, sought after it turns
// valid, never turns valid in double either: no event, "edge 9-11 (apices 10, 8) is illegal"
// at every later check. Now the flip at the clock is decided exactly first and dropped.
// mpfr-256 never flipped there; it must stay clean.
TEST(Finding13, FlipAtTheClockOfACocircularImpactIsDecidedExactly) {
  expect_finding13_clean<double>(0x1p-30, 200, true);
  expect_finding13_clean<long double>(0x1p-30, 200, false);
  number::set_mpfr_bits(256);
  expect_finding13_clean<number::Mpfr>(0x1p-30, 200, false);
}

// The mutant, before the second part of the fix, double: edge 8-10 (apices 9, 11) failed
// exactly just before the impact 8-12, which T applied first; after it the certificate is
// -1e-44 (failed: the flip at the clock stands) and turns back positive 4.7e-16 s later. T
// read the new diagonal 9-11's certificate as 0 at now with a negative slope and, seeking
// its failure after it turns valid, skipped that root: 9-11 illegal for good. Now the
// diagonal is scheduled at its exact failure and flips back there.
TEST(Finding13, DiagonalOfAFlipAtTheClockTakesItsExactFailure) {
  expect_finding13_clean<double>(-0x1.ep-28, 200, false);
  expect_finding13_clean<long double>(-0x1.ep-28, 200, false);
  number::set_mpfr_bits(256);
  expect_finding13_clean<number::Mpfr>(-0x1.ep-28, 200, false);
}

}  // namespace
}  // namespace kinetri::kinetic
