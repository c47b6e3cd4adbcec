// Helpers of the shadow verifier's tests (tests/verify/*): a verified run of a
// configuration, the broken invariants listed for a failure message, the earliest queued
// event of some kinds (where faults are planted), and the interval shadow at 53 and 113 bits.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>

#include "kinetri/kinetic/engine_inspector.hpp"
#include "verify/interval_shadow.hpp"
#include "verify/shadow_verifier.hpp"

namespace kinetri::verify::testing {

/// The tests' options: state checks every `oracle_every` events, a placeholder command.
inline VerifyOptions options(std::uint64_t oracle_every) {
  VerifyOptions o;
  o.oracle_every = oracle_every;
  o.command = "kinetri verify test";
  return o;
}

/// `events` events of a fresh engine under the verifier (faults planted by `hook`).
template <class T = double>
VerifyReport verify(const kinetic::EngineConfig& c, std::uint64_t events, std::uint64_t oracle_every,
                    const FaultHook<T>& hook = {}) {
  kinetic::Engine<T> engine(c);
  ShadowVerifier<T> v(engine, options(oracle_every));
  if (hook) v.set_fault_hook(hook);
  v.run(std::numeric_limits<double>::infinity(), events);
  return v.report();
}

/// What certified mode promises of every verified run (docs/certified.md): the report is
/// certified mode's, the engine stopped on no error, and no wrong sign, order inversion,
/// oracle mismatch, contact-edge violation, overlap, pop mismatch or unplaced state check.
inline void expect_certified_clean(const VerifyReport& r, const std::string& name) {
  EXPECT_EQ(r.number, "certified") << name;
  EXPECT_TRUE(r.engine_error.empty()) << name << ": " << r.engine_error;
  EXPECT_EQ(r.predicates.wrong_sign, 0u) << name;
  EXPECT_EQ(r.order_inversions, 0u) << name;
  EXPECT_EQ(r.oracle_mismatches, 0u) << name;
  EXPECT_EQ(r.contact_edge_violations, 0u) << name;
  EXPECT_EQ(r.overlaps, 0u) << name;
  EXPECT_EQ(r.pop_mismatches, 0u) << name;
  EXPECT_EQ(r.oracle_unplaced, 0u) << name;
}

/// The invariants that broke and every violation in `worst`, for a failure message.
inline std::string broken_list(const VerifyReport& r) {
  std::string s;
  for (const auto& b : r.broken()) s += b + " ";
  for (const auto& f : r.worst)
    if (f.violation) s += "\n  event " + std::to_string(f.event) + " " + f.kind + ": " + f.what;
  return s;
}

/// The earliest queued event that is not a recheck, of one of the kinds (any if empty).
inline std::optional<kinetic::Event<double>> earliest_real(
    const kinetic::Engine<double>& e, std::initializer_list<kinetic::EventKind> kinds = {}) {
  using Insp = kinetic::EngineInspector<double>;
  const auto& q = Insp::queue(e);
  std::optional<kinetic::Event<double>> best;
  for (std::uint32_t s = 0; s < q.slots(); ++s) {
    if (!q.contains(s)) continue;
    const kinetic::Event<double>& ev = q.at(s);
    if (Insp::is_recheck(ev)) continue;
    if (kinds.size() && std::find(kinds.begin(), kinds.end(), ev.kind) == kinds.end()) continue;
    if (!best || kinetic::EventQueue<double>::less(ev, *best)) best = ev;
  }
  return best;
}
inline std::optional<kinetic::Event<double>> earliest_real(const kinetic::Engine<double>& e,
                                                           kinetic::EventKind kind) {
  return earliest_real(e, {kind});
}

/// The interval shadow of a chaotic gas at 53 and at 113 bits (400000 events at most):
/// both reach a horizon, and 113 bits go further (later, more impacts); printed under
/// `label`. Call it through ASSERT_NO_FATAL_FAILURE.
inline void horizons_53_and_113(const kinetic::EngineConfig& c, const char* label, HorizonReport& r53,
                                HorizonReport& r113) {
  HorizonRunSpec spec;
  spec.max_events = 400000;
  spec.bits = 53;
  r53 = horizon_run(c, spec);
  spec.bits = 113;
  r113 = horizon_run(c, spec);
  ASSERT_TRUE(r53.reached) << "no horizon in " << r53.events << " events";
  ASSERT_TRUE(r113.reached) << "no horizon in " << r113.events << " events";
  std::printf("%s: 53 bits t = %g s after %llu impacts (%s); 113 bits t = %g s after %llu impacts\n", label,
              r53.horizon_time, static_cast<unsigned long long>(r53.impacts), r53.horizon_reason.c_str(),
              r113.horizon_time, static_cast<unsigned long long>(r113.impacts));
  EXPECT_GT(r113.horizon_time, r53.horizon_time);
  EXPECT_GT(r113.impacts, r53.impacts);
}

}  // namespace kinetri::verify::testing
