// Finding 12 (docs/fuzzing.md, degenerate_event.hpp repair_faces_after_impact): a face or
// hull turn the double filter cannot prove is exactly right just after an impact but fails
// exactly a few ulps later, before T's event for it, so a state query in between saw a
// clockwise face or a reflex hull, in mpfr-256 as in double. The scenes are decoded from
// the fuzz reproducers (data/fuzz/fuzz_triangulation_updates/finding12_*);
// after every event the triangulation must be valid and regular at check_time (exact
// predicates) and every touching pair an edge, strictly, in double and mpfr-256.
#include <gtest/gtest.h>

#include <cstdint>

#include "kinetri/kinetic/engine.hpp"
#include "support/strict_run.hpp"

namespace kinetri::kinetic {
namespace {

// Finding 5 (d)'s scene mutated: discs 0, 1, 3 on y = x under gravity, 1 the flat hull
// vertex between 0 and 3; the impact 0-4 at t = 2.72253 gives 0 a velocity off the line
// from a position rounded 2 ulps off it on the convex side: the turn at 1 crosses zero
// less than 7e-15 later, T's hull event for it came 32 ulps after the impact.
EngineConfig knocked_to_the_convex_side() {
  EngineConfig c;
  c.width = c.height = 0x1.b06d990f49006p-4;
  c.gy = -0x1p-7;
  c.discs = {{0x1.1dcp-4, 0x1.1dcp-4, 0x1.6ep-8, 1, -0x1p-13, -0x1p-13},
             {0x1.4b7fffffa48p-4, 0x1.4b7fffffa48p-4, 0x1.c97e92p-8, 2, -0x1p-13, -0x1p-13},
             {0x1.4b7fffffa48p-4, 0x1.eab8ffff49p-5, 0x1.c97e92p-8, 3, -0x1p-13, -0x1p-13},
             {0x1.84afd23f32206p-4, 0x1.84afd23f32206p-4, 0x1.1dee3680b7p-7, 2, -0x1p-13, -0x1p-13},
             {0x1.ffee256849p-5, 0x1.ff0801fb66p-5, 0x1.743186p-9, 3, 0x1.cp-11, 0x0p+0},
             {0x1.d95a27b89b082p-5, 0x1.d2ea0bf7cec15p-5, 0x1.452136df46p-9, 1, 0x1.cp-11, 0x0p+0}};
  return c;
}

// Finding 10's scene under gravity gy = -2^15: impacts along the chain 5, 0, 1, 2 leave
// it collinear only up to T's rounding.
EngineConfig chain_impacts_under_gravity() {
  EngineConfig c;
  c.width = 0x1.00a6p+13;
  c.height = 0x1.fbeffb7ff8p+12;
  c.gy = -0x1p+15;
  c.discs = {{0x1.c9p+11, 0x1.f5ep+12, 0x1p+4, 1, -0x1p+9, -0x1p+9},
             {0x1.ccfffffff8p+11, 0x1.f7dffffffcp+12, 0x1.3fffp+4, 2, -0x1p+9, -0x1p+9},
             {0x1.d1fffbffeep+11, 0x1.fa5ffdfff7p+12, 0x1.8ffd8001p+4, 3, -0x1p+9, -0x1p+9},
             {0x1.fbap+12, 0x1.8bep+12, 0x1.6bp+6, 3, 0x1.a4p+15, 0x1.d8p+15},
             {0x1.9bp+8, 0x1.1bp+8, 0x1.7p+5, 1, 0x1.7cp+15, 0x1.7cp+15},
             {0x1.ae03cc0035f88p+11, 0x1.e861e6001afc4p+12, 0x1.9p+4, 2, 0x1.ccp+15, 0x1.ccp+15}};
  return c;
}

// Finding 7's scene mutated: 7 discs under gravity, 3, 4, 5 collinear up to the rounding
// of earlier impacts. At t = 0x1.1126a128bc08ap+1 the spoke event of 5 (new face (5, 4, 3))
// came at T's root, 7 ulps of the clock before the exact failure, with the flip of slot 4
// at the same exact instant 9 ulps later; the check between them saw the face clockwise.
EngineConfig finding7_mutant() {
  EngineConfig c;
  c.width = 0x1.1281d22997cfap+0;
  c.height = 0x1.1681d22997cfap+0;
  c.gy = -0x1p-5;
  c.discs = {{0x1.00bp+0, 0x1.00bp+0, 0x1.92p-6, 1, -0x1.8p-7, 0x1.04p-5},
             {0x1.04ap+0, 0x1.05fp+0, 0x1.2p-10, 2, -0x1.2p-8, -0x1.ap-8},
             {0x1.026p+0, 0x1.07ap+0, 0x1.44p-9, 3, -0x1.88p-6, -0x1.88p-6},
             {0x1.0885454530ep+0, 0x1.0885454530ep+0, 0x1.aad30ep-7, 1, -0x1.88p-6, -0x1.88p-6},
             {0x1.10d65f0c728fap+0, 0x1.10d65f0c728fap+0, 0x1.ab731d254p-8, 2, 0x0p+0, 0x0p+0},
             {0x1.158p-3, 0x1.158p-3, 0x1p-9, 3, -0x1.88p-6, -0x1.88p-6},
             {0x1.4acp-2, 0x1.4acp-2, 0x1p-9, 2, 0x1.08p-6, 0x1.08p-6}};
  return c;
}

// The CI input (`.ci/fuzz`, FUZZ_SEED=1): 8 discs, no gravity; the impacts 3-5 and 4-2 leave
// 2, 4, 5 collinear up to rounding. At t = 0x1.5dc4b057afa7ap+4 the hull event of slot 10
// came at T's root before its exact failure, with the flip of slot 2 at the same clock (it
// rebuilt); the check after it saw "edge 4-inf (apices 2, 5) is illegal".
EngineConfig ci_input() {
  EngineConfig c;
  c.width = 0x1.418p+19;
  c.height = 0x1.0f8p+19;
  c.discs = {{0x1.178p+18, 0x1.178p+18, 0x1p+11, 1, 0, 0},
             {0x1.35cp+19, 0x1.03cp+19, 0x1.ep+12, 2, 0, 0},
             {0x1.ep+12, 0x1.ep+12, 0x1p+8, 3, 0, 0},
             {0x1.08p+13, 0x1.ep+12, 0x1p+8, 3, 0, 0},
             {0x1.ffffffffcp+12, 0x1.ffffffffcp+12, 0x1.3fffp+7, 2, -0x1p+9, -0x1p+9},
             {0x1.13ffefffb8002p+13, 0x1.13ffefffb8002p+13, 0x1.8ffd8001p+8, 3, -0x1p+9, -0x1p+9},
             {0x1.17ffffffep+13, 0x1.ed00417fcp+12, 0x1.00ap+6, 2, 0, 0x1.8p+10},
             {0x1.1ep+16, 0x1.ep+12, 0x1p+8, 3, 0, 0}};
  return c;
}

// The strict run (tests/support/strict_run.hpp) in double and mpfr-256; the run must pass
// `reach` (past the instant of the finding).
void expect_clean_double_and_mpfr(const EngineConfig& c, std::uint64_t events, double reach, const char* scene) {
  testing::expect_strictly_clean<double>(c, events, scene, {.reach = reach});
  number::set_mpfr_bits(256);
  testing::expect_strictly_clean<number::Mpfr>(c, events, scene, {.reach = reach});
}

TEST(Finding12, ImpactKnocksAChainDiscOffItsLineToTheConvexSide) {
  // Before the fix, double and mpfr-256: "edge 1-inf ... the hull is not convex there" after
  // the impact 0-4. Now the impact repair takes the turn's exact failure, before T's event.
  expect_clean_double_and_mpfr(knocked_to_the_convex_side(), 300, 2.73, "knocked to the convex side");
}

TEST(Finding12, ImpactsAlongAChainUnderGravity) {
  // Before the fix, double and mpfr-256: "face (0, 1, 2) is not counterclockwise" (mpfr-256)
  // and "edge 0-inf (apices 5, 1) ... not convex" (double). Now three impacts take an exact
  // failure before T's event.
  expect_clean_double_and_mpfr(chain_impacts_under_gravity(), 300, 0.006, "chain impacts under gravity");
}

TEST(Finding12, HullEventBeforeItsExactFailureWithASimultaneousFlipNext) {
  // Before the fix, double and mpfr-256: "face (5, 4, 3) is not counterclockwise" between the
  // spoke event of 5 and the flip of slot 4 a few ulps later. Now the hull event, with the
  // next event within its root's error, is re-queued at its exact failure.
  expect_clean_double_and_mpfr(finding7_mutant(), 300, 2.2, "finding 7 mutant");
}

TEST(Finding12, HullEventAmongNoiseCertificatesOfTheCiInput) {
  // Before the fix, double and mpfr-256: "edge 4-inf (apices 2, 5) is illegal" after the
  // flip that shares the hull event's clock. Now the hull event waits for its exact failure.
  expect_clean_double_and_mpfr(ci_input(), 300, 22.0, "CI input");
}

}  // namespace
}  // namespace kinetri::kinetic
