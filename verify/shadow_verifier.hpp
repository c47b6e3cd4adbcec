// ShadowVerifier<T>: runs an Engine<T> event by event and checks every decision it makes
// exactly, as an observer that never changes the simulation (a run under verification
// has the event hash of a plain run). For each event:
//  * every certificate the event rescheduled (the queue's change log, plus the slots
//    that must be rescheduled because their discs moved or their quadrilateral changed:
//    one missing is `unscheduled`) is rebuilt exactly from the engine's state converted
//    exactly (dyadic) and compared with what the engine queued (verify/slot_check.hpp):
//    the "fails now" decisions (predicates), the root of the queued component (flip,
//    hull, contact or wall time, error bound), no component firing earlier (missed),
//    the queued one firing at all (spurious); a recheck's "no root before B" likewise;
//  * the exact times are kept per slot (the shadow schedule); when the engine pops an
//    event, any slot whose exact event is earlier by exact comparison is an order
//    inversion (each counted once), and exactly equal times are ties;
//  * every K events (and at the end), halfway to the next event: the triangulation
//    against CGAL's regular triangulation on the exact positions, the contact-edge
//    property, exact overlaps, and the energy balance from the exact state.
// Rechecks are processed one at a time through EngineInspector::process_recheck, so each
// is checked at its own time. Certified mode (EngineConfig::certified) chooses the exact
// earliest event, not the queue's top: EngineInspector::certified_choose processes its
// rechecks one at a time and names the event step() applies next, which is checked as the
// pop; a queued time is the lower end of the engine's enclosure, and an edge keeps the
// "after turning valid" semantics the engine records for it (certified_just_flipped). Moving walls: their contact times are not algebraic; they
// are not checked (wall_times.moving_unchecked; a certified enclosure is the walls
// branch's verify/wall_roots_certified, not yet available).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "kinetri/kinetic/engine.hpp"
#include "verify/report.hpp"

namespace kinetri::verify {

struct VerifyOptions {
  std::uint64_t oracle_every = 10000;  // K: state checks every K events (0: only at the end)
  double contact_tolerance = 1e-9;     // the contact-edge property: gap <= tol (r1 + r2)
  std::size_t worst = 10;              // violations and root errors kept in `worst`
  bool filter = true;                  // the certified double filter first (verify/filter.hpp)
  /// Reproduction commands are this prefix plus " --max-events N".
  std::string command = "kinetri verify SCENE";
};

/// Tests inject faults through this hook: before_step runs before an event is popped
/// (edits there are invisible to the verifier's log, like a corrupted queue), after_step
/// right after the engine processed it while the log still records (edits there look
/// like decisions the engine's arithmetic took). `event` is the 1-based event index.
enum class FaultPhase { before_step, after_step };
template <class T>
using FaultHook = std::function<void(kinetic::Engine<T>&, FaultPhase, std::uint64_t event)>;

template <class T>
class ShadowVerifier {
 public:
  /// Checks the engine's initial schedule; the engine must be freshly constructed.
  ShadowVerifier(kinetic::Engine<T>& engine, const VerifyOptions& options);
  ~ShadowVerifier();
  ShadowVerifier(const ShadowVerifier&) = delete;
  ShadowVerifier& operator=(const ShadowVerifier&) = delete;

  void set_fault_hook(FaultHook<T> hook);
  /// Runs like Engine::run (events with time <= until, at most max_events), checking.
  kinetic::StopReason run(double until, std::uint64_t max_events);
  /// The report so far (a final state check is part of run()).
  VerifyReport report() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// A whole verification: a plain run first for the baseline time (unless `baseline` is
/// false), then the same run under the verifier. Throws kinetic::UnsupportedScene.
struct RunSpec {
  double until = std::numeric_limits<double>::infinity();
  std::uint64_t max_events = std::numeric_limits<std::uint64_t>::max();
  VerifyOptions options;
  bool baseline = true;
};
template <class T>
VerifyReport verify_run(const kinetic::EngineConfig& config, const RunSpec& spec);

extern template class ShadowVerifier<double>;
extern template class ShadowVerifier<long double>;
extern template class ShadowVerifier<number::Float128>;
extern template class ShadowVerifier<number::Mpfr>;
extern template VerifyReport verify_run<double>(const kinetic::EngineConfig&, const RunSpec&);
extern template VerifyReport verify_run<long double>(const kinetic::EngineConfig&, const RunSpec&);
extern template VerifyReport verify_run<number::Float128>(const kinetic::EngineConfig&, const RunSpec&);
extern template VerifyReport verify_run<number::Mpfr>(const kinetic::EngineConfig&, const RunSpec&);

}  // namespace kinetri::verify
