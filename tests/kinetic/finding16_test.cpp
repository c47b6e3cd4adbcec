// Fuzzing finding 16 (docs/fuzzing.md): discs 2, 3, 4, 5 start on the line y = x under
// gravity, 3 at rest and 4, 5 moving along it (so 3, 4, 5 stay exactly collinear); 2, off
// the line after a wall bounce at t = 1.379, crosses their line at t = 3.3044, where its
// spoke, the hull edge 4-2 and the flip of 4-2 vanish at one exact instant. After every event the
// triangulation must be valid and regular at check_time (exact predicates) and every
// touching pair an edge (tolerance 0), in double, long double, mpfr-256 and certified mode.
#include <gtest/gtest.h>

#include "kinetri/kinetic/engine.hpp"
#include "support/strict_run.hpp"

namespace kinetri::kinetic {
namespace {

// The reproducer data/fuzz/fuzz_triangulation_updates/finding16_spoke_event_before_its_simultaneous_flip,
// decoded (a mutant of finding12_hull_event_before_its_exact_failure): 6 kept discs,
// gy = -2^-5, e = 1; 0, 2, 3, 4 and 5 start exactly on y = x.
EngineConfig finding16() {
  EngineConfig c;
  c.width = 0x1.43d1d22997cfap+0;
  c.height = 0x1.47d1d22997cfap+0;
  c.gy = -0x1p-5;
  c.discs = {{0x1.32p+0, 0x1.32p+0, 0x1.92p-6, 1, -0x1.8p-7, 0x1.04p-5},
             {0x1.36ep+0, 0x1.388p+0, 0x1.d8p-8, 2, 0, -0x1.2p-8},
             {0x1.39d5454530ep+0, 0x1.39d5454530ep+0, 0x1.aad30ep-9, 1, -0x1.88p-6, -0x1.88p-6},
             {0x1.42265f0c728fap+0, 0x1.42265f0c728fap+0, 0x1.ab731d254p-8, 2, 0, 0},
             {0x1.5p-2, 0x1.5p-2, 0x1p-9, 3, -0x1.88p-6, -0x1.88p-6},
             {0x1.08p-1, 0x1.08p-1, 0x1p-9, 2, 0x1.08p-6, 0x1.08p-6}};
  return c;
}

// Before the fix (double): the spoke event of 2 (slot 12, orient(4, 2, 3)) at
// t = 0x1.a6f5a4f4e5e4bp+1, 3.3e-16 s before its exact failure F (within the first T after
// it, so it stands), turned hull edge 4-2 into an interior edge whose flip certificate
// (4, 2, 5, 3) fails exactly at F, 2.5e-16 s after the event; T had that flip 8.9e-16 s
// (two ulps) after it, and the check in between saw face (5, 4, 2) clockwise. mpfr-256: the
// same, the flip's certificate failed already at the event, T's flip 1.9e-76 s later.
TEST(Finding16, SpokeEventOnACollinearChainTakesItsNewFacesExactFailures) {
  testing::expect_strictly_clean<double>(finding16(), 200, "finding 16", {.reach = 3.31});
  testing::expect_strictly_clean<long double>(finding16(), 200, "finding 16", {.reach = 3.31});
  number::set_mpfr_bits(256);
  testing::expect_strictly_clean<number::Mpfr>(finding16(), 200, "finding 16", {.reach = 3.31});
  EngineConfig c = finding16();
  c.certified = true;
  testing::expect_strictly_clean<double>(c, 200, "finding 16", {.reach = 3.31});
}

}  // namespace
}  // namespace kinetri::kinetic
