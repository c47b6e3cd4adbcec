// Fuzzing finding 15 (docs/fuzzing.md), the plain engine's part: discs 2, 5, 6 on the line
// y = x + 512, 2, 3, 4, 8 on y = 8192; a flip among them at t = 2.69 left a new edge whose
// certificate had failed exactly already (double, mpfr-256 alike: finding 14's pattern).
// After every event the triangulation must be valid and regular at check_time (exact
// predicates) and every touching pair an edge (tolerance 0), in double, long double and
// mpfr-256. (Certified mode's part of finding 15 is another matter.)
#include <gtest/gtest.h>

#include "kinetri/kinetic/engine.hpp"
#include "support/strict_run.hpp"

namespace kinetri::kinetic {
namespace {

// Before the fix: the flip of slot 16 at t = 0x1.57d05f417d029p+1 (double) made edge 5-3,
// whose exact certificate (5, 3, 0, 6) had failed already, with no T event for it; the
// check after it saw face (6, 3, 5) clockwise (double) or edge 5-3 illegal (mpfr-256), and
// the hull events that repair it came 53 and 113 ulps later (double).
TEST(Finding15Plain, FlipAmongLineDiscsTakesItsNewFacesExactFailures) {
  const EngineConfig c = testing::finding15_scene();  // the corpus file finding15_flip_on_two_lines_before_its_hull_events
  testing::expect_strictly_clean<double>(c, 200, "finding 15");
  testing::expect_strictly_clean<long double>(c, 200, "finding 15");
  number::set_mpfr_bits(256);
  testing::expect_strictly_clean<number::Mpfr>(c, 200, "finding 15");
}

}  // namespace
}  // namespace kinetri::kinetic
