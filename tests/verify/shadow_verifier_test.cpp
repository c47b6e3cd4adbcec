// The shadow verifier: clean runs report no broken invariant and leave the simulation
// unchanged; faults planted through EngineInspector (a perturbed root, a predicate
// decision turned around, two events swapped, a skipped flip) are found and named.
#include "verify/shadow_verifier.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <limits>

#include "kinetic/engine_scenes.hpp"
#include "kinetri/kinetic/engine_inspector.hpp"
#include "support/verify_support.hpp"

namespace kinetri::verify {
namespace {

using kinetic::Engine;
using kinetic::EngineConfig;
using kinetic::Event;
using kinetic::EventKind;
using Insp = kinetic::EngineInspector<double>;
constexpr double kForever = std::numeric_limits<double>::infinity();

using testing::broken_list;
using testing::earliest_real;

VerifyOptions options(std::uint64_t oracle_every = 250) { return testing::options(oracle_every); }

template <class T = double>
VerifyReport verify(const EngineConfig& c, std::uint64_t events, const FaultHook<T>& hook = {},
                    std::uint64_t oracle_every = 250) {
  return testing::verify<T>(c, events, oracle_every, hook);
}

/// A verified run and a plain run of the same events, with both event hashes (the
/// verifier is an observer: they must agree).
struct VerifiedAndPlain {
  VerifyReport report;
  std::uint64_t hash = 0, plain_hash = 0;
};
VerifiedAndPlain verified_and_plain(const EngineConfig& c, std::uint64_t events) {
  Engine<double> plain(c);
  plain.run(kForever, events);
  Engine<double> engine(c);
  ShadowVerifier<double> v(engine, options());
  v.run(kForever, events);
  return {v.report(), engine.event_hash(), plain.event_hash()};
}

TEST(ShadowVerifier, CleanGasHoldsEveryInvariantAndChangesNothing) {
  const EngineConfig c = kinetic::testing::lattice_gas(80, 1.0, 0.01, 0.04, 1.0, 7);
  const VerifiedAndPlain run = verified_and_plain(c, 3000);
  const VerifyReport& r = run.report;
  EXPECT_TRUE(r.broken().empty()) << broken_list(r);
  EXPECT_EQ(run.hash, run.plain_hash) << "the verifier changed the simulation";
  EXPECT_EQ(r.events_checked, 3000u);
  EXPECT_GT(r.rechecks_checked, 0u);
  EXPECT_GT(r.predicates.checked, 10000u);
  EXPECT_GT(r.flip_roots.checked, 100u);
  EXPECT_GT(r.collision_times.checked, 100u);
  EXPECT_GT(r.wall_times.checked, 10u);
  EXPECT_GE(r.oracle_checks, 12u);
  // Double roots are good to far better than a part in a million.
  EXPECT_LT(r.flip_roots.max_rel_error, 1e-8);
  EXPECT_LT(r.collision_times.max_rel_error, 1e-10);
  EXPECT_LT(r.energy_balance_error, 1e-12);
}

TEST(ShadowVerifier, CleanGasUnderGravityHoldsEveryInvariant) {
  // Bounces on the floor: the wall gap turns valid after a contact (after_turning_valid).
  const EngineConfig c = kinetic::testing::lattice_gas(50, 1.0, 0.01, 0.03, 1.0, 11, -9.81);
  const VerifiedAndPlain run = verified_and_plain(c, 3000);
  const VerifyReport& r = run.report;
  EXPECT_TRUE(r.broken().empty()) << broken_list(r);
  EXPECT_EQ(run.hash, run.plain_hash);
  EXPECT_GT(r.wall_times.checked, 100u);
  EXPECT_LT(r.energy_balance_error, 1e-12);
}

TEST(ShadowVerifier, AllPairsModeIsVerifiedToo) {
  EngineConfig c;
  c.discs.push_back({0.2, 0.5, 0.05, 1.0, 1.0, 0.3});
  c.discs.push_back({0.8, 0.5, 0.07, 2.0, -0.5, 0.1});
  c.discs.push_back({0.5, 0.2, 0.04, 1.0, 0.2, 0.9});
  const VerifyReport r = verify(c, 300);
  EXPECT_TRUE(r.broken().empty()) << broken_list(r);
  EXPECT_GT(r.collision_times.checked, 20u);
  EXPECT_EQ(r.flip_roots.checked, 0u);
}

TEST(ShadowVerifier, LongDoubleAndMpfrRunsAreVerified) {
  const EngineConfig c = kinetic::testing::lattice_gas(30, 1.0, 0.01, 0.04, 1.0, 3);
  const VerifyReport rl = verify<long double>(c, 500);
  EXPECT_TRUE(rl.broken().empty()) << broken_list(rl);
  number::set_mpfr_bits(200);
  const VerifyReport rm = verify<number::Mpfr>(c, 300);
  EXPECT_TRUE(rm.broken().empty()) << broken_list(rm);
  // More bits, smaller errors: each type's roots are good to about its own precision.
  const VerifyReport rd = verify<double>(c, 300);
  EXPECT_LT(rm.collision_times.max_rel_error, 1e-40);
  EXPECT_LT(rm.collision_times.max_rel_error, rd.collision_times.max_rel_error);
  EXPECT_LT(rl.collision_times.max_rel_error, 1e-15);
}

/// The finding for event k, if the report lists one.
const Finding* finding_at(const VerifyReport& r, std::uint64_t k, bool violation) {
  for (const Finding& f : r.worst)
    if (f.event == k && f.violation == violation) return &f;
  return nullptr;
}

TEST(ShadowVerifierFaults, PerturbedRootIsMeasuredAndNamed) {
  const EngineConfig c = kinetic::testing::lattice_gas(60, 1.0, 0.01, 0.04, 1.0, 5);
  const std::uint64_t k = 400;
  std::uint32_t slot = 0;
  FaultHook<double> hook = [&](Engine<double>& e, FaultPhase phase, std::uint64_t event) {
    if (phase != FaultPhase::after_step || event != k) return;
    // The next real event moves later by a part in 10^4 of its distance from now.
    const auto ev = earliest_real(e);
    ASSERT_TRUE(ev);
    slot = ev->slot;
    ASSERT_TRUE(Insp::set_event_time(e, ev->slot, e.now() + (ev->time - e.now()) * (1 + 1e-4)));
  };
  const VerifyReport r = verify(c, 1000, hook);
  const double worst_error =
      std::max({r.flip_roots.max_rel_error, r.collision_times.max_rel_error, r.wall_times.max_rel_error});
  EXPECT_GT(worst_error, 1e-9);
  // Named at the event that uses it, the next one.
  const Finding* f = finding_at(r, k + 1, false);
  ASSERT_NE(f, nullptr) << "the perturbed root is not among the worst";
  EXPECT_GT(f->value, 1e-9);
  EXPECT_NE(f->command.find("--max-events 401"), std::string::npos);
  (void)slot;
}

TEST(ShadowVerifierFaults, PredicateDecisionTurnedAroundIsAWrongSign) {
  const EngineConfig c = kinetic::testing::lattice_gas(60, 1.0, 0.01, 0.04, 1.0, 9);
  const std::uint64_t k = 300;
  bool planted = false;
  FaultHook<double> hook = [&](Engine<double>& e, FaultPhase phase, std::uint64_t event) {
    if (phase != FaultPhase::after_step || event != k) return;
    // A valid interior edge (a recheck pending: its certificate is positive) is made to
    // fail now, as if the power test's sign had come out negative.
    const auto& q = Insp::queue(e);
    for (std::uint32_t s = 0; s < q.slots() && !planted; ++s)
      if (q.contains(s) && q.at(s).kind == EventKind::flip && q.at(s).data != 0) {
        Insp::set_event(e, {e.now(), EventKind::flip, s, 0});
        planted = true;
      }
  };
  const VerifyReport r = verify(c, 600, hook);
  ASSERT_TRUE(planted);
  EXPECT_GE(r.predicates.wrong_sign, 1u);
  EXPECT_NE(finding_at(r, k, true), nullptr) << broken_list(r);
  EXPECT_FALSE(r.broken().empty());
}

TEST(ShadowVerifierFaults, SwappedEventsAreAnOrderInversion) {
  const EngineConfig c = kinetic::testing::lattice_gas(60, 1.0, 0.01, 0.04, 1.0, 13);
  const std::uint64_t k = 500;
  bool planted = false;
  FaultHook<double> hook = [&](Engine<double>& e, FaultPhase phase, std::uint64_t event) {
    if (phase != FaultPhase::before_step || event != k) return;
    // The next collision trades times with the next flip after it.
    const auto first = earliest_real(e, {EventKind::disc_disc});
    ASSERT_TRUE(first);
    const auto& q = Insp::queue(e);
    std::optional<Event<double>> later;
    for (std::uint32_t s = 0; s < q.slots(); ++s) {
      if (!q.contains(s) || Insp::is_recheck(q.at(s)) || q.at(s).kind != EventKind::flip) continue;
      if (!(first->time < q.at(s).time)) continue;
      if (!later || q.at(s).time < later->time) later = q.at(s);
    }
    ASSERT_TRUE(later);
    planted = Insp::swap_event_times(e, first->slot, later->slot);
  };
  const VerifyReport r = verify(c, 800, hook);
  ASSERT_TRUE(planted);
  EXPECT_GE(r.order_inversions, 1u) << broken_list(r);
  bool named = false;
  for (const Finding& f : r.worst)
    named = named || (f.violation && f.what.find("order inversion") != std::string::npos);
  EXPECT_TRUE(named);
}

TEST(ShadowVerifierFaults, SkippedFlipIsFound) {
  const EngineConfig c = kinetic::testing::lattice_gas(60, 1.0, 0.01, 0.04, 1.0, 17);
  const std::uint64_t k = 200;
  bool planted = false;
  FaultHook<double> hook = [&](Engine<double>& e, FaultPhase phase, std::uint64_t event) {
    if (phase != FaultPhase::before_step || event < k || planted) return;
    const auto flip = earliest_real(e, {EventKind::flip});
    if (flip) planted = Insp::erase_event(e, flip->slot);
  };
  const VerifyReport r = verify(c, 800, hook, 50);
  ASSERT_TRUE(planted);
  // The flip's exact time passes while the engine goes on: a missed flip; the edge stays
  // illegal: the state check finds the triangulation wrong.
  EXPECT_GE(r.flip_roots.missed, 1u) << broken_list(r);
  EXPECT_GE(r.oracle_mismatches, 1u) << broken_list(r);
  bool named = false;
  for (const Finding& f : r.worst)
    named = named || (f.violation && f.what.find("missed") != std::string::npos);
  EXPECT_TRUE(named);
}

}  // namespace
}  // namespace kinetri::verify

namespace kinetri::verify {
namespace {

/// Every count of two reports (times and solver counts aside).
void expect_same_counts(const VerifyReport& a, const VerifyReport& b) {
  EXPECT_EQ(a.events_checked, b.events_checked);
  EXPECT_EQ(a.rechecks_checked, b.rechecks_checked);
  EXPECT_EQ(a.slots_checked, b.slots_checked);
  EXPECT_EQ(a.predicates.checked, b.predicates.checked);
  EXPECT_EQ(a.predicates.wrong_sign, b.predicates.wrong_sign);
  for (auto [x, y] :
       {std::pair{&a.flip_roots, &b.flip_roots}, std::pair{&a.collision_times, &b.collision_times},
        std::pair{&a.wall_times, &b.wall_times}}) {
    EXPECT_EQ(x->checked, y->checked);
    EXPECT_EQ(x->computed, y->computed);
    EXPECT_EQ(x->missed, y->missed);
    EXPECT_EQ(x->spurious, y->spurious);
    EXPECT_EQ(x->disagreements, y->disagreements);
    EXPECT_EQ(x->max_rel_error, y->max_rel_error);
    EXPECT_EQ(x->max_rel_error_computed, y->max_rel_error_computed);
  }
  EXPECT_EQ(a.order_inversions, b.order_inversions);
  EXPECT_EQ(a.exact_ties, b.exact_ties);
  EXPECT_EQ(a.unscheduled, b.unscheduled);
  EXPECT_EQ(a.oracle_mismatches, b.oracle_mismatches);
  EXPECT_EQ(a.contact_edge_violations, b.contact_edge_violations);
  EXPECT_EQ(a.overlaps, b.overlaps);
}

TEST(ShadowVerifier, FilterChangesNoAnswer) {
  // The double filter only decides what it can prove; the exact path alone must give the
  // same report, on a clean gas under gravity and on one with a planted fault.
  const EngineConfig c = kinetic::testing::lattice_gas(40, 1.0, 0.01, 0.04, 1.0, 23, -9.81);
  for (const bool fault : {false, true}) {
    struct Report {
      VerifyReport r;
    } pair[2];
    for (const bool filter : {true, false}) {
      Engine<double> engine(c);
      VerifyOptions o = options();
      o.filter = filter;
      ShadowVerifier<double> v(engine, o);
      if (fault)
        v.set_fault_hook([](Engine<double>& e, FaultPhase phase, std::uint64_t event) {
          if (phase == FaultPhase::after_step && event == 150) {
            const auto ev = earliest_real(e);
            if (ev) Insp::set_event_time(e, ev->slot, e.now() + (ev->time - e.now()) * (1 + 1e-3));
          }
        });
      v.run(kForever, 1500);
      pair[filter ? 0 : 1].r = v.report();
    }
    expect_same_counts(pair[0].r, pair[1].r);
    EXPECT_GT(pair[0].r.filter_decided, pair[0].r.slots_checked / 2);
    EXPECT_EQ(pair[1].r.filter_decided, 0u);
  }
}

}  // namespace
}  // namespace kinetri::verify

namespace kinetri::verify {
namespace {

TEST(ShadowVerifier, MovingWallContactsAreCheckedAgainstCertifiedEnclosures) {
  // A shaken floor: its contact times are not algebraic; each one the run uses is checked
  // against an MPFI enclosure of the first contact (verify/wall_roots_certified), and
  // moving_unchecked counts only those no enclosure could decide.
  EngineConfig c = kinetic::testing::lattice_gas(30, 1.0, 0.01, 0.03, 1.0, 29, -9.81);
  c.walls[2].normal = {0.002, 20.0, 0.0};
  c.restitution = 1;
  const VerifyReport r = verify(c, 1500);
  std::cout << "[moving floor] moving-wall times computed " << r.wall_times.computed << ", popped "
            << r.wall_times.checked << ", max error " << r.wall_times.max_rel_error_computed << ", unchecked "
            << r.wall_moving_unchecked << "\n";
  EXPECT_GT(r.wall_times.computed, r.wall_moving_unchecked);
  EXPECT_LT(r.wall_times.max_rel_error_computed, 1e-9);
  EXPECT_NE(r.wall_note.find("MPFI"), std::string::npos);
  EXPECT_GT(r.wall_times.checked, 0u);
  EXPECT_TRUE(r.broken().empty()) << broken_list(r);
}

}  // namespace
}  // namespace kinetri::verify
