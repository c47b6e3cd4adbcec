// Fuzzing finding 14 (docs/fuzzing.md): five discs exactly on the line y = x + 512; an
// impact knocks disc 5 off the line and, a few picoseconds later, a flip among the line
// discs made a face clockwise before the hull events that share its orientation zero. After
// every event the triangulation must be valid and regular at check_time (exact predicates)
// and every touching pair an edge (tolerance 0), in double, long double and mpfr-256.
#include <gtest/gtest.h>

#include "kinetri/kinetic/engine.hpp"
#include "support/strict_run.hpp"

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

// Before the fix, double: the impact 3-5 at t = 0x1.434132f38a606p+2 knocks 5 off the line;
// the flip of edge 0-4 (apex 5) came 2.9e-12 s later and made face (4, 5, 0), clockwise
// until the hull events of 5-0 and 5-inf 5.7e-12 s after the flip. mpfr-256 failed the same
// way (face (2, 5, 0)), 1e-74 s after the impact.
TEST(Finding14, FlipAfterAnImpactOnALineWaitsForItsHullEvents) {
  testing::expect_strictly_clean<double>(finding14(), 200, "finding 14");
  testing::expect_strictly_clean<long double>(finding14(), 200, "finding 14");
  number::set_mpfr_bits(256);
  testing::expect_strictly_clean<number::Mpfr>(finding14(), 200, "finding 14");
}

}  // namespace
}  // namespace kinetri::kinetic
