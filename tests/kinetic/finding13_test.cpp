// Fuzzing finding 13 (docs/fuzzing.md): equal discs on a dyadic grid (cocircular cells) and
// a flip that T reads "fails now" at an impact's clock while the exact certificate holds.
// After every event the triangulation must be valid and regular at check_time (exact
// predicates) and every touching pair an edge (tolerance 0), in double, long double and
// mpfr-256.
#include <gtest/gtest.h>

#include "kinetri/kinetic/engine.hpp"
#include "support/strict_run.hpp"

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

// Before the fix, double: the impact 8-12 at t = 0x1.4d843bedc2bfdp-48 rescheduled edge 10-11
// (apices 9, 8), whose quadrilateral is cocircular up to ~1e-44 there; T read its certificate
// "fails now" (exactly it is positive and growing) and flipped it at the impact's clock. The
// new edge 9-11 is exactly illegal from then on, and its certificate, sought after it turns
// valid, never turns valid in double either: no event, "edge 9-11 (apices 10, 8) is illegal"
// at every later check. Now the flip at the clock is decided exactly first and dropped.
// mpfr-256 never flipped there; it must stay clean.
TEST(Finding13, FlipAtTheClockOfACocircularImpactIsDecidedExactly) {
  const EngineConfig c = finding13(0x1p-30);
  testing::expect_strictly_clean<double>(c, 200, "finding 13", {.spurious_flips = 1});
  testing::expect_strictly_clean<long double>(c, 200, "finding 13");
  number::set_mpfr_bits(256);
  testing::expect_strictly_clean<number::Mpfr>(c, 200, "finding 13");
}

// The mutant, before the second part of the fix, double: edge 8-10 (apices 9, 11) failed
// exactly just before the impact 8-12, which T applied first; after it the certificate is
// -1e-44 (failed: the flip at the clock stands) and turns back positive 4.7e-16 s later. T
// read the new diagonal 9-11's certificate as 0 at now with a negative slope and, seeking
// its failure after it turns valid, skipped that root: 9-11 illegal for good. Now the
// diagonal is scheduled at its exact failure and flips back there.
TEST(Finding13, DiagonalOfAFlipAtTheClockTakesItsExactFailure) {
  const EngineConfig c = finding13(-0x1.ep-28);
  testing::expect_strictly_clean<double>(c, 200, "finding 13 mutant");
  testing::expect_strictly_clean<long double>(c, 200, "finding 13 mutant");
  number::set_mpfr_bits(256);
  testing::expect_strictly_clean<number::Mpfr>(c, 200, "finding 13 mutant");
}

}  // namespace
}  // namespace kinetri::kinetic
