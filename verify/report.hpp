// The shadow verifier's report (`kinetri verify`, out/verify.json): counts of every
// check, the invariants that broke, and the worst cases with a command reproducing each.
// Field meanings: docs/verifier.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace kinetri::verify {

/// Roots of one class of certificates (flip and hull, contacts, walls).
struct RootStats {
  /// Event times the run used (popped events): |t - exact| / |exact|, an upper bound.
  std::uint64_t checked = 0;
  double max_rel_error = 0;
  /// Every root computed, also those replaced before their time (often far off, where a
  /// certificate's leading coefficient is rounding noise: not an error that matters).
  std::uint64_t computed = 0;
  double max_rel_error_computed = 0;
  std::uint64_t missed = 0;    // a root (of this class) before the time the engine claimed
  std::uint64_t spurious = 0;  // an event the engine processed that exactly never happens
  /// Schedules that differed from the exact one when computed (a root not found, or found
  /// where there is none); harmless unless the run reaches them (then missed/spurious).
  std::uint64_t disagreements = 0;
};

/// One case for the `worst` list.
struct Finding {
  std::uint64_t event = 0;  // 1-based index of the event being processed (or the next one)
  double time = 0;          // the engine's clock
  std::string kind;         // flip, hull, disc_disc, disc_wall, oracle, ...
  std::vector<std::uint32_t> discs;
  std::string what;        // which check, in words
  double value = 0;        // the error, or the count
  bool violation = false;  // an invariant broke (else: a root error, for the ranking)
  std::string command;     // reproduces the run up to this event
};

struct VerifyReport {
  std::string scene, number;
  std::uint64_t discs = 0;
  std::uint64_t events_checked = 0, rechecks_checked = 0, slots_checked = 0;
  struct {
    std::uint64_t checked = 0, wrong_sign = 0;
  } predicates;
  RootStats flip_roots, collision_times, wall_times;
  std::uint64_t wall_moving_unchecked = 0;  // moving-wall contacts not checked (see note)
  std::string wall_note;
  /// Moving walls (docs/verifier.md, "Moving walls"): what the certified enclosures decided
  /// beyond the contact times, and what they could not decide (counted, never passed).
  struct {
    // Whether the scene has a moving wall (an active normal oscillation of a wall that
    // exists): the figures below are then printed by `kinetri verify` (not in the JSON).
    bool present = false;
    // Whole-state checks: disc-wall gaps decided, discs certainly past a moving wall by more
    // than the tolerance (also counted in `overlaps`), gaps whose enclosure straddles the
    // tolerance, and the largest certified depth inside a moving wall (tolerated or not).
    std::uint64_t overlap_checks = 0, overlaps = 0, overlaps_undecided = 0;
    double max_depth = 0;
    // Claims: wall slots whose moving walls were checked against what the queue holds (no
    // moving-wall contact before the queued event or recheck, none ever when it holds
    // nothing), and those no certified search could decide (a graze, the piece budget).
    std::uint64_t claims_checked = 0, claims_undecided = 0;
    // Order at each popped event: comparisons that involved a moving-wall enclosure (the
    // popped event's or another candidate's), those the enclosures could not separate
    // (neither an inversion nor fine), and moving-wall pops without an enclosure of their
    // own time (their order is not checked).
    std::uint64_t order_compared = 0, order_undecided = 0, order_unchecked = 0;
    // Time spent in the claim and overlap checks above (the new certified searches), s.
    double seconds = 0;
  } moving_walls;
  std::uint64_t order_inversions = 0;  // exact events the engine let pass (processed a later one first)
  std::uint64_t exact_ties = 0;        // events exactly simultaneous with the popped one
  std::uint64_t unscheduled = 0;       // certificates whose discs changed, not rescheduled
  std::uint64_t oracle_checks = 0, oracle_mismatches = 0;
  // Certified mode: state checks moved to a later event because halfway to the next event
  // came before the exact time of an event applied, and a final check that could not be
  // placed at all (counted, not made).
  std::uint64_t oracle_deferred = 0, oracle_unplaced = 0;
  // Of the deferred checks, those that still decided the triangulation and the contact edges
  // at their own time (exact; every deferred check of a triangulated run), and the failures
  // found there (also counted in oracle_mismatches or contact_edge_violations).
  std::uint64_t oracle_deferred_checked = 0, oracle_deferred_mismatches = 0;
  std::uint64_t pop_mismatches = 0;  // step applied another event than the one checked as the pop
  std::uint64_t contact_edge_violations = 0, overlaps = 0;
  // A cylinder (one periodic direction, docs/periodic.md): pairs within the contact
  // tolerance across the padded seam, over the state checks (an invariant: the walls keep
  // them 2 r_max apart). Written only for a cylinder.
  bool cylinder = false;
  std::uint64_t padded_seam_contacts = 0;
  double energy_balance_error = 0;   // max over the checks, exact ledger
  std::uint64_t kernel_solves = 0;   // slots the algebraic kernel decided (cheap proofs failed)
  std::uint64_t filter_decided = 0;  // slots the double filter settled (plus an exact bracket)
  double seconds = 0, baseline_seconds = -1, baseline_events = 0;
  double sim_time = 0;
  double max_overlap_engine = 0;  // the engine's own max_overlap (at its collisions)
  std::string stop_reason, engine_error;
  std::vector<Finding> worst;

  /// Names of the invariants that broke (empty: none).
  std::vector<std::string> broken() const;
  nlohmann::json to_json() const;
};

/// Keeps the first `limit` violations and the `limit` largest root errors.
class WorstList {
 public:
  explicit WorstList(std::size_t limit = 10) : limit_(limit) {}
  void add(Finding f);
  /// Violations in order of occurrence, then errors from the largest.
  std::vector<Finding> list() const;
  /// The smallest error that would still enter the list (0 while it is not full).
  double error_threshold() const;

 private:
  std::size_t limit_;
  std::vector<Finding> violations_, errors_;
};

}  // namespace kinetri::verify
