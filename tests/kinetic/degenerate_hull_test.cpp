// Degenerate events (fuzzing finding 4, degenerate_event.hpp): discs exactly collinear
// for all time (the same velocity along their line) and discs crossing that line. At a
// crossing every centre is collinear and the triangulation turns over, which no single
// flip does. After every event the triangulation must be valid and regular (exact
// predicates at check_time, halfway to the next event) and every touching pair an edge
// (tolerance 0), for every number type and in certified mode.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "kinetri/kinetic/engine.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/scene/reader.hpp"
#include "support/strict_run.hpp"

namespace kinetri::kinetic {
namespace {

// The reproducer of finding 4 (docs/fuzzing.md): discs 0, 1, 2 on y = x with the same
// velocity, disc 3 crossing their line at t ~ 6.13.
EngineConfig finding4() {
  EngineConfig c;
  c.width = c.height = 0x1.eaa776bf0c008p-4;
  c.discs = {{0x1.29cp-4, 0x1.29cp-4, 0x1.e8p-8, 1, -0x1p-13, -0x1p-13},
             {0x1.66bfffff86p-4, 0x1.66bfffff86p-4, 0x1.30ff0cp-7, 2, -0x1p-13, -0x1p-13},
             {0x1.b2ffc2feed808p-4, 0x1.b2ffc2feed808p-4, 0x1.7d3d9e00f4p-7, 3, -0x1p-13, -0x1p-13},
             {0x1.1178cb2376p-4, 0x1.428177b56cp-4, 0x1.f49d3p-11, 1, -0x1.7cp-7, -0x1.84p-7}};
  return c;
}

// A chain of `chain` discs on y = x moving along it with velocity (v, v), and crossing
// discs (x, y, vx, vy); radius 0.02 in a unit box.
struct Crossing {
  double x, y, vx, vy;
};
EngineConfig chain_scene(int chain, double v, std::initializer_list<Crossing> crossing) {
  EngineConfig c;
  for (int k = 0; k < chain; ++k) {
    const double p = 0.25 + 0.125 * k;
    c.discs.push_back({p, p, 0.02, 1.0, v, v});
  }
  for (const Crossing& d : crossing) c.discs.push_back({d.x, d.y, 0.02, 1.0, d.vx, d.vy});
  return c;
}

// A run to the end of its events (no run reaches this clock): it must make all of them.
constexpr double kAllEvents = 1e9;

// A strict run (support/strict_run.hpp) of up to `events` events to `until` (kAllEvents, or
// the chain scenes' t = 20, where the run ends with fewer) in which the degenerate path must
// be taken (a rebuild). `strict`: every check must pass. Otherwise the fuzzer's rounding
// policy (docs/fuzzing.md): a floating type may order events that are simultaneous exactly
// (two discs crossing the chain's line at the same instant) a few ulps apart, so a check
// between them can fail; such a violation must be repaired within 16 checks, and the run must
// end valid (the exact types, mpfr-256 and certified mode, run strict).
template <class T>
void expect_clean(const EngineConfig& c, const std::string& scene, std::uint64_t events, double until, bool strict) {
  testing::expect_strictly_clean<T>(c, events, scene,
                                    {.until = until,
                                     .all_events = until == kAllEvents,
                                     .degenerate_rebuilds = 1,
                                     .repair_window = strict ? 0u : 16u});
}

// Which runs a test makes: the floating types (double, long double, float128; strict or
// under the rounding policy), mpfr-256 (always strict) and certified mode (strict).
struct Runs {
  bool floating = true, strict_floating = true, mpfr = true, certified = true;
};
void expect_clean_on(const EngineConfig& c, const std::string& scene, std::uint64_t events, double until, Runs runs) {
  if (runs.floating) {
    expect_clean<double>(c, scene, events, until, runs.strict_floating);
    expect_clean<long double>(c, scene, events, until, runs.strict_floating);
    expect_clean<number::Float128>(c, scene, events, until, runs.strict_floating);
  }
  if (runs.mpfr) {
    number::set_mpfr_bits(256);
    expect_clean<number::Mpfr>(c, scene, events, until, true);
  }
  if (runs.certified) {
    EngineConfig certified = c;
    certified.certified = true;
    expect_clean<double>(certified, scene, events, until, true);
  }
}

TEST(DegenerateHull, Finding4FourthDiscCrossesACollinearTriple) {
  // Before the fix: double stopped with "inconsistent flip of edge 0-inf", long double,
  // float128 and mpfr-256 left the flat face (2, 0, 1).
  expect_clean_on(finding4(), "finding 4", 300, kAllEvents, {true, true, true, false});
}

// Finding 5 (a): certified mode passes the crossing but, at t = 11.8, a collision that
// moves disc 0 off the chain's line left the flat hull vertex 1 reflex until a later event
// (fixed with 5 (d): the hull turns at the impacted discs are tested after an impact).
TEST(DegenerateHull, Finding4InCertifiedMode) {
  expect_clean_on(finding4(), "finding 4", 300, kAllEvents, {false, true, false, true});
}

TEST(DegenerateHull, DiscCrossesFourCollinearDiscsBetweenTwo) {
  // Disc 4 crosses y = x at t = 1.5, at (0.45, 0.45), between chain discs 1 and 2 (then
  // at 0.39 and 0.515).
  expect_clean_on(chain_scene(4, 0.01, {{0.3, 0.6, 0.1, -0.1}}), "crossing between", 300, 20, {});
}

TEST(DegenerateHull, DiscCrossesTheLineBeyondTheChainsEnd) {
  // Disc 3 crosses y = x at t = 2, at (0.8, 0.8), beyond chain disc 2 (then at 0.45).
  expect_clean_on(chain_scene(3, -0.025, {{0.7, 0.9, 0.05, -0.05}}), "crossing beyond", 300, 20, {});
}

TEST(DegenerateHull, DiscCrossesTheLineBeforeTheChainsStart) {
  // Disc 3 crosses y = x at t = 1, at (0.15, 0.15), before chain disc 0 (then at 0.3); later
  // disc 2 bounces out of the top-right corner back along the line (two wall events at one
  // instant, the first giving a transient velocity off the line).
  expect_clean_on(chain_scene(3, 0.05, {{0.25, 0.05, -0.1, 0.1}}), "crossing before", 300, 20, {});
}

// Mirror images in y = x, shifted along it: y - x of one is minus the other's, so both
// cross at t = 1.5, at (0.34, 0.34) between chain discs 0 and 1 (then at 0.28 and 0.405)
// and at (0.7, 0.7) beyond disc 2; five centres are collinear then. The floating types
// compute the two crossings a few ulps apart: the rounding policy.
EngineConfig opposite_sides() {
  return chain_scene(3, 0.02, {{0.19, 0.49, 0.1, -0.1}, {0.85, 0.55, -0.1, 0.1}});
}
TEST(DegenerateHull, TwoDiscsCrossFromOppositeSidesAtTheSameInstant) {
  expect_clean_on(opposite_sides(), "opposite sides", 300, 20, {true, false, true, false});
}
// Finding 5 (b): certified mode showed face (3, 2, 4) clockwise right after t = 1.5. The
// rebuild's triangulation is that of just after the exact time F, the clock the event's
// lower end 3e-10 before it, and the next event of the instant has a lower end just below
// F: check_time() fell between the clock and F. A rebuild now moves the clock to F rounded
// down (degenerate_event.hpp).
TEST(DegenerateHull, TwoDiscsCrossFromOppositeSidesInCertifiedMode) {
  expect_clean_on(opposite_sides(), "opposite sides", 300, 20, {false, true, false, true});
}

// Both start above y = x with the same y - x and the same closing speed, and cross at
// t = 1.5, at (0.2825, 0.2825) between chain discs 0 and 1 (then at 0.22 and 0.345) and at
// (0.6, 0.6) beyond disc 2.
EngineConfig same_side() {
  return chain_scene(3, -0.02, {{0.1325, 0.4325, 0.1, -0.1}, {0.45, 0.75, 0.1, -0.1}});
}
TEST(DegenerateHull, TwoDiscsCrossFromTheSameSideAtTheSameInstant) {
  expect_clean_on(same_side(), "same side", 300, 20, {false, true, true, false});
}
// Finding 5 (e) (docs/fuzzing.md): certified mode showed face (0, 1, 3) clockwise after
// event 12, at t = 11.1, when every disc is on the chain's line again: the cause of 5 (b)
// (a rebuild 2.7e-9 before its exact time, the instant's next event just below it).
TEST(DegenerateHull, TwoDiscsCrossFromTheSameSideInCertifiedMode) {
  expect_clean_on(same_side(), "same side", 300, 20, {false, true, false, true});
}
// Finding 5 (c): double and float128 rebuilt over and over at t = 11.1 (every disc on the
// line again, the instant's exact events less than an ulp apart) until the run's 300 events
// were spent at one instant. A certificate of the rebuilt triangulation failing less than
// half an ulp after now was rescheduled at now itself; after its flip, a certificate
// decided exactly from now had "failed already", and the triangulation of just after now
// was rebuilt, undoing the first. Such a failure now goes to the first T after now. The
// rounding policy applies (double: one transient violation at the instant).
TEST(DegenerateHull, TwoDiscsCrossFromTheSameSideInFloatingTypes) {
  expect_clean_on(same_side(), "same side", 300, 20, {true, false, false, false});
}

// The loop of finding 5 (c) on a shipped extreme case: before the fix plain double stopped
// on data/extremes/collinear-moment.json at t = 2.875 with "event cycle: more than 1601
// events at the same time" after 401 rebuilds (certified mode and the verifier's 150
// events never got there).
TEST(DegenerateHull, CollinearMomentPassesItsDegenerateInstant) {
  auto scene = scene::read_scene(std::string(KINETRI_SOURCE_DIR) + "/data/extremes/collinear-moment.json");
  ASSERT_TRUE(scene) << scene.error().format();
  Engine<double> engine(engine_config(scene.value()));
  const StopReason stop = engine.run(3.0, 5000, {});
  EXPECT_EQ(engine.error(), "");
  EXPECT_EQ(stop, StopReason::until_reached);
  EXPECT_GE(engine.degenerate_rebuilds(), 1u);
  std::printf("[degenerate] collinear-moment, double: %llu events to t = 3, %llu rebuilds\n",
              (unsigned long long)engine.counts().total, (unsigned long long)engine.degenerate_rebuilds());
}

// The rebuild rounds of finding 9 stop after 8 and the run goes on (degenerate_event.hpp):
// data/scenes/grid.json (equal discs on a grid: cocircular cells) in double reaches that
// limit at t = 0.9636. A stop there (tried: an error after 8 rounds) failed the shipped
// campaign example; going on, the run passes its checks: the triangulation is valid again
// within the rounding policy's transients, and at the end.
TEST(DegenerateHull, RoundLimitOnTheGridSceneIsCountedAndTheRunGoesOn) {
  auto scene = scene::read_scene(std::string(KINETRI_SOURCE_DIR) + "/data/scenes/grid.json");
  ASSERT_TRUE(scene) << scene.error().format();
  const EngineConfig config = engine_config(scene.value());
  // Double's transients on this exactly cocircular start (15 events from event 3, long before
  // the round limit: data/extremes' cocircular-grid reports the same class) stay within
  // the 16-event repair window fuzz_triangulation_updates allows.
  testing::expect_strictly_clean<double>(config, 1000, "grid", {.repair_window = 16});
  Engine<double> engine(config);
  engine.run(kAllEvents, 1000, {});
  EXPECT_GE(engine.degenerate_round_limits(), 1u);
  std::printf("[degenerate] grid, double: %llu round limits\n", (unsigned long long)engine.degenerate_round_limits());
}

// Finding 5 (d) (docs/fuzzing.md), decoded from its fuzz reproducer: discs 0, 1, 2 on one
// line with the same velocity under gravity (the line falls; their orientation stays
// identically zero), discs 3 and 4 near them.
EngineConfig finding5d() {
  EngineConfig c;
  c.width = c.height = 0x1.b06d990f49006p-4;
  c.gy = -0x1p-7;
  c.discs = {{0x1.1dcp-4, 0x1.1dcp-4, 0x1.6ep-8, 1, -0x1p-13, -0x1p-13},
             {0x1.4b7fffffa48p-4, 0x1.4b7fffffa48p-4, 0x1.c97e92p-8, 2, -0x1p-13, -0x1p-13},
             {0x1.84afd23f32206p-4, 0x1.84afd23f32206p-4, 0x1.1dee3680b7p-7, 3, -0x1p-13, -0x1p-13},
             {0x1.ffee256849p-5, 0x1.ff0801fb66p-5, 0x1.743186p-9, 3, 0x1.cp-11, 0x0p+0},
             {0x1.d95a274f3301bp-5, 0x1.d2ea0bf7cec15p-5, 0x1.452136df46p-9, 1, 0x1.cp-11, 0x0p+0}};
  return c;
}
TEST(DegenerateHull, Finding5dImpactMovesAChainDiscOffItsLine) {
  // Before the fix, double and mpfr-256 alike: a disc-disc impact at t = 2.72253 moves
  // chain disc 0 off the line; the spoke certificate of the flat hull vertex 1 read a
  // rounding-sized positive value at the impact and failed about 1e-14 later (mpfr-256:
  // much closer, still after the exact failure), the hull reflex at 1 in between.
  // long double takes no rebuild here (its rounding avoids the degenerate path); it must
  // stay clean all the same.
  testing::expect_strictly_clean<long double>(finding5d(), 300, "finding 5d");
  expect_clean<double>(finding5d(), "finding 5d", 300, kAllEvents, true);
  expect_clean<number::Float128>(finding5d(), "finding 5d", 300, kAllEvents, true);
  expect_clean_on(finding5d(), "finding 5d", 300, kAllEvents, {false, true, true, true});
}

// Finding 7 (docs/fuzzing.md), decoded from its fuzz reproducer: discs 3, 4 and 7 on
// y = x, moving along it relative to each other (4 at rest, 3 and 7 with velocity along
// the line) under gravity, so their orientation is identically zero; disc 0 starts on the
// line and leaves it, the other discs are near it.
EngineConfig finding7() {
  EngineConfig c;
  c.width = 0x1.1281d22997cfap+0;
  c.height = 0x1.1681d22997cfap+0;
  c.gy = -0x1p-5;
  c.discs = {{0x1.00bp+0, 0x1.00bp+0, 0x1.92p-6, 1, -0x1.8p-7, 0x1.04p-5},
             {0x1.04ap+0, 0x1.05fp+0, 0x1.2p-10, 2, 0x1.ap-7, -0x1.ap-8},
             {0x1.026p+0, 0x1.07ap+0, 0x1.44p-9, 3, -0x1.88p-6, -0x1.88p-6},
             {0x1.0885454530ep+0, 0x1.0885454530ep+0, 0x1.aad30ep-7, 1, -0x1.88p-6, -0x1.88p-6},
             {0x1.10d65f0c728fap+0, 0x1.10d65f0c728fap+0, 0x1.ab731d254p-8, 2, 0x0p+0, 0x0p+0},
             {0x1.058818180fep+0, 0x1.0ac818180fep+0, 0x1.5801fcp-10, 3, -0x1.88p-6, -0x1.88p-6},
             {0x1.2bp-4, 0x1.4acp-2, 0x1p-9, 1, 0x1.08p-6, 0x1.08p-6},
             {0x1.4acp-2, 0x1.4acp-2, 0x1p-9, 2, 0x1.08p-6, 0x1.08p-6}};
  return c;
}
TEST(DegenerateHull, Finding7ImpactLeavesAChainDiscJustOffItsLine) {
  // Before the fix, double and mpfr-256 alike: at t = 0.0824 an impact sends chain disc 3
  // off the line, outwards, from a position rounded just inside it; the rebuild after the
  // impact makes 7-4 a hull edge over 3, whose certificate fails ~1e-15 later, a root the
  // rebuilt edges' "just flipped" search skipped: face (7, 4, 3) clockwise until t = 0.97.
  // long double, float128 and certified mode round the impact differently and take no
  // rebuild here; they must stay clean all the same.
  testing::expect_strictly_clean<long double>(finding7(), 300, "finding 7");
  testing::expect_strictly_clean<number::Float128>(finding7(), 300, "finding 7");
  EngineConfig certified = finding7();
  certified.certified = true;
  testing::expect_strictly_clean<double>(certified, 300, "finding 7");
  expect_clean<double>(finding7(), "finding 7", 300, kAllEvents, true);
  number::set_mpfr_bits(256);
  expect_clean<number::Mpfr>(finding7(), "finding 7", 300, kAllEvents, true);
}

// Finding 8 (docs/fuzzing.md), decoded from its fuzz reproducer: discs 0, 1 and 2 on y = x
// moving together along it, e = 0.5, no gravity; hull vertex 6, next to the chain's first
// disc 0, crosses the chain's line at t ~ 142.3, beyond the chain's end.
EngineConfig finding8() {
  EngineConfig c;
  c.width = c.height = 0x1.1b87fdbffcp-2;
  c.restitution = 0.5;
  c.discs = {{0x1.168p-2, 0x1.168p-2, 0x1p-11, 1, -0x1p-22, -0x1p-22},
             {0x1.177ffffffep-2, 0x1.177ffffffep-2, 0x1.3fffp-11, 2, -0x1p-22, -0x1p-22},
             {0x1.18bffefffb8p-2, 0x1.18bffefffb8p-2, 0x1.8ffd8001p-11, 3, -0x1p-22, -0x1p-22},
             {0x1.15920ffffep-2, 0x1.17200fap-2, 0x1.f01cp-13, 1, 0x0p+0, 0x1.8p-21},
             {0x1.3e8p-4, 0x1.bd1p-3, 0x1.56p-9, 2, 0x1.7p-17, -0x1.ecp-16},
             {0x1.579p-3, 0x1.d34p-3, 0x1.688p-6, 1, -0x1p-20, -0x1.28p-16},
             {0x1.0c084300058p-2, 0x1.124041800d8p-2, 0x1.4p-14, 2, 0x1.8cp-16, -0x1.4p-16}};
  return c;
}
TEST(DegenerateHull, Finding8HullVertexCrossesTheLineOfTheChainNextToIt) {
  // Before the fix, double and mpfr-256 alike: at the crossing the hull turns at 0 and at
  // 1 vanish together; the spoke flip at 0 left the turn at 1 reflex just after, and T
  // scheduled the spoke flip at 1 a rounding later (double: 1.3e-12), a check in between
  // saw "face (1, 0, 6) is not counterclockwise" or "the hull is not convex" at 1. Now the
  // first hull event rebuilds: 0 and 1 leave the hull together.
  expect_clean<double>(finding8(), "finding 8", 300, kAllEvents, true);
  number::set_mpfr_bits(256);
  expect_clean<number::Mpfr>(finding8(), "finding 8", 300, kAllEvents, true);
}


// Finding 9 (docs/fuzzing.md), decoded from its fuzz reproducer: five discs at rest under
// weak gravity; discs 1, 2, 0, 4 on one horizontal line in that order along x (they fall
// together: their orientations stay identically zero), disc 3 right above disc 1.
EngineConfig finding9() {
  EngineConfig c;
  c.width = 0x1.10a8p-11;
  c.height = 0x1.e15p-12;
  c.gy = -0x1p-24;
  c.discs = {{0x1.84ap-13, 0x1.5a8p-13, 0x1p-24, 1, 0x0p+0, 0x0p+0},
             {0x1.5a8p-13, 0x1.5a8p-13, 0x1.5p-18, 2, 0x0p+0, 0x0p+0},
             {0x1.796p-13, 0x1.5a8p-13, 0x1p-24, 3, 0x0p+0, 0x0p+0},
             {0x1.5a8p-13, 0x1.dd4p-12, 0x1p-24, 3, 0x0p+0, 0x0p+0},
             {0x1.0eap-11, 0x1.5a8p-13, 0x1p-24, 1, 0x0p+0, 0x0p+0}};
  return c;
}
TEST(DegenerateHull, Finding9ChainEndBouncesOffTheFloorAndBackAcrossTheLine) {
  // Before the fix, double and mpfr-256 alike: disc 1 (the chain's end, the larger disc)
  // reaches the floor first, at t = 73.3; its new motion starts from its position rounded
  // just below the chain's line, moving up, so it crosses the line again 1.8e-15 later, less
  // than one ulp of the clock (1.4e-14). The impact repair rebuilt the triangulation of just
  // after the impact (2 and 0 off the hull, under the hull edge 1-4), which no time of T
  // sees valid: the next event was the crossing at the next double, and check_time() there
  // saw "face (1, 0, 2) is not counterclockwise". Now the rebuild moves on to the crossing.
  expect_clean_on(finding9(), "finding 9", 300, kAllEvents, {true, true, true, false});
}
// Certified mode on the same scene (not what the fuzzer runs; docs/fuzzing.md, finding 9
// (b)). Before the fix: face (2, 1, 4) clockwise after event 8, t = 106.44, 52 violations in
// 300 events, each a query before the exact time F of the flip or hull event just applied.
// Disc 1 crosses the line of the co-moving discs 2 and 4 (0 off it by the rounding of an
// earlier impact): the spoke event of 2 is applied at its enclosure's lower end, 2.4e-10 s
// before F, and the flip of 4-2 that follows 1.2e-13 s after F has a quarter-ulp enclosure,
// so check_time(), halfway between the two lower ends, lay before F. Now such an event moves
// the clock on to F rounded down.
TEST(DegenerateHull, Finding9InCertifiedMode) {
  expect_clean_on(finding9(), "finding 9", 300, kAllEvents, {false, true, false, true});
}

// The same cause on a shipped scene: data/scenes/grid.json in certified mode (400 equal discs
// on a grid, every cell cocircular) had 7 checks in its first 300 events (45 in 3000) before
// the exact time of the flip just applied: a flip with a wide enclosure, applied at its lower
// end, then a flip of a neighbouring cell within a rounding-sized time after it, decided
// exactly with a tight lower end. Strict: certified mode must pass every check.
TEST(DegenerateHull, GridSceneInCertifiedModeIsCheckedAfterEachFlipsExactTime) {
  auto scene = scene::read_scene(std::string(KINETRI_SOURCE_DIR) + "/data/scenes/grid.json");
  ASSERT_TRUE(scene) << scene.error().format();
  EngineConfig config = engine_config(scene.value());
  config.certified = true;
  testing::expect_strictly_clean<double>(config, 300, "grid");
}

// Finding 10 (docs/fuzzing.md), decoded from its fuzz reproducer: discs 5, 0, 1, 2 (nearly)
// on y = x + 4374, all moving along it; 5 runs fast into the chain, and the impacts 1-0,
// 0-5, 2-1 along the line leave the chain collinear only up to T's rounding.
EngineConfig finding10() {
  EngineConfig c;
  c.width = 0x1.00a6p+13;
  c.height = 0x1.fbeffb7ff8p+12;
  c.discs = {{0x1.c9p+11, 0x1.f5ep+12, 0x1p+4, 1, -0x1p+9, -0x1p+9},
             {0x1.ccfffffff8p+11, 0x1.f7dffffffcp+12, 0x1.3fffp+4, 2, -0x1p+9, -0x1p+9},
             {0x1.d1fffbffeep+11, 0x1.fa5ffdfff7p+12, 0x1.8ffd8001p+4, 3, -0x1p+9, -0x1p+9},
             {0x1.fbap+12, 0x1.8bep+12, 0x1.6bp+6, 3, 0x1.a4p+15, 0x1.d8p+15},
             {0x1.9bp+8, 0x1.1bp+8, 0x1.7p+5, 1, 0x1.7cp+15, 0x1.7cp+15},
             {0x1.ae0c000035e8p+11, 0x1.e86600001af4p+12, 0x1.9p+4, 2, 0x1.ccp+15, 0x1.ccp+15}};
  return c;
}
TEST(DegenerateHull, Finding10ImpactsAlongAChainLeaveItCollinearUpToRounding) {
  // Before the fix, double and mpfr-256 alike, "edge 1-inf ... the hull is not convex".
  // Double: after the impact 0-5, T's certificate of hull edge 5-2 (face (5, 1, 2)) read
  // "failed" at the impact's clock while the exact orient(5, 1, 2) was +1.6e-11 and growing:
  // the hull event put 1 on the hull, reflex. Now the event's own turn is decided exactly
  // (spurious: rebuild just after now). mpfr-256: the rebuild after the impact 2-1 made 1 a
  // hull vertex whose turn crosses zero 2e-5 s later, a failure T's certificate (noise at
  // 1e-72) did not see, beyond the 2^-20 window in which a rebuild took exact failures.
  // Now every rebuilt edge is scheduled from its exact certificate.
  expect_clean<double>(finding10(), "finding 10", 300, kAllEvents, true);
  number::set_mpfr_bits(256);
  expect_clean<number::Mpfr>(finding10(), "finding 10", 300, kAllEvents, true);
}

// Finding 11 (docs/fuzzing.md), decoded from its fuzz reproducer: discs 8 and 9 at rest, 9
// right above 8 on the line x = 0x1.148p-3, which is disc 0's radius: when disc 0 reaches
// the left wall (t = 498.72) its centre is exactly on their line, and the bounce turns the
// spoke certificate of hull vertex 9 back at the instant it touches zero.
EngineConfig finding11() {
  EngineConfig c;
  c.width = 0x1.100fffffffffep+1;
  c.height = 0x1.1178p+1;
  c.restitution = 0.5;
  c.discs = {{0x1.fc6p+0, 0x1.fc6p+0, 0x1.148p-3, 1, -0x1.8cp-9, -0x1.8cp-9},
             {0x1.0cbp+1, 0x1.091p+1, 0x1.bp-8, 2, -0x1.8cp-9, -0x1.8cp-9},
             {0x1.0e1p+1, 0x1.0a18p+1, 0x1.cp-8, 3, -0x1.8cp-9, -0x1.8cp-9},
             {0x1.0f8fffffffffep+1, 0x1.0b38p+1, 0x1p-8, 2, 0x0p+0, -0x1.2p-11},
             {0x1.752p-1, 0x1.532p-1, 0x1.cp-9, 3, 0x1p-15, 0x1p-15},
             {0x1.748p-3, 0x1.348p-3, 0x1p-6, 3, 0x1p-14, 0x1p-13},
             {0x1.948p-3, 0x1.0a8p-2, 0x1.a6p-5, 1, 0x1p-15, 0x1.8p-14},
             {0x1.772p-1, 0x1.452p-1, 0x1.cp-9, 2, 0x0p+0, 0x0p+0},
             {0x1.148p-3, 0x1.148p-3, 0x1p-12, 3, 0x0p+0, 0x0p+0},
             {0x1.148p-3, 0x1.168p-3, 0x1p-12, 2, 0x0p+0, 0x0p+0},
             {0x1.a52p-1, 0x1.0a8p-2, 0x1p-13, 1, 0x1.cp-13, -0x1.4cp-9}};
  return c;
}
// Strict runs to t = 520, past disc 0's wall impact at t = 498.72, in fewer than 2000 events.
constexpr testing::StrictRunExpects finding11_to_the_wall{.reach = 498.8, .until = 520, .all_events = false};
TEST(DegenerateHull, Finding11DiscReachesTheWallOnTheLineOfTwoOthers) {
  // Before the fix, double and mpfr-256 alike: T put the spoke event of hull vertex 9 before
  // disc 0's wall impact (mpfr-256: at the same clock, flips sorting first; double: 5.1e-12
  // earlier), although its root under the pre-bounce motion is the impact's exact instant
  // and the bounce turns it back: face (8, 9, 0) was clockwise until the impact. Now the
  // spoke event is deferred past the impact, which reschedules it (no failure).
  // long double rounds disc 0's earlier impacts differently and meets no tie; it must stay
  // clean all the same.
  testing::StrictRunExpects deferring = finding11_to_the_wall;
  deferring.deferred_events = 1;  // the spoke event deferred past the tied impact
  testing::expect_strictly_clean<double>(finding11(), 2000, "finding 11", deferring);
  testing::expect_strictly_clean<long double>(finding11(), 2000, "finding 11", finding11_to_the_wall);
  number::set_mpfr_bits(256);
  testing::expect_strictly_clean<number::Mpfr>(finding11(), 2000, "finding 11", deferring);
}

}  // namespace
}  // namespace kinetri::kinetic
