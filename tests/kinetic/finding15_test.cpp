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
// double, long double and mpfr-256 are checked on this scene in finding15_plain_test.cpp
#include <gtest/gtest.h>

#include "kinetri/kinetic/engine.hpp"
#include "support/strict_run.hpp"

namespace kinetri::kinetic {
namespace {

TEST(Finding15, CertifiedModeStaysRegularAmongThreeCollinearMovingDiscs) {
  // Before finding 9 (b)'s clock move: "edge 2-6 (apices 5, 0) is illegal: not locally
  // regular" after the flip of edge 0-5 at event 252 (t = 431.3), and 6 more failures by
  // event 386 (t = 606).
  EngineConfig c = testing::finding15_scene();
  c.certified = true;
  testing::expect_strictly_clean<double>(c, 400, "finding 15", {.reach = 600.0});
}

}  // namespace
}  // namespace kinetri::kinetic
