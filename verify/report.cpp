#include "verify/report.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

namespace kinetri::verify {

std::vector<std::string> VerifyReport::broken() const {
  std::vector<std::string> out;
  const auto check = [&](bool bad, const char* name) {
    if (bad) out.emplace_back(name);
  };
  check(predicates.wrong_sign > 0, "wrong_sign");
  check(order_inversions > 0, "order_inversions");
  check(flip_roots.missed > 0, "flip_roots.missed");
  check(flip_roots.spurious > 0, "flip_roots.spurious");
  check(collision_times.missed > 0, "collision_times.missed");
  check(collision_times.spurious > 0, "collision_times.spurious");
  check(wall_times.missed > 0, "wall_times.missed");
  check(wall_times.spurious > 0, "wall_times.spurious");
  check(unscheduled > 0, "unscheduled");
  check(oracle_mismatches > 0, "oracle_mismatches");
  check(pop_mismatches > 0, "pop_mismatches");
  check(contact_edge_violations > 0, "contact_edge_violations");
  check(overlaps > 0, "overlaps");
  check(padded_seam_contacts > 0, "padded_seam_contacts");
  check(!engine_error.empty(), "engine_error");
  return out;
}

namespace {
nlohmann::json roots(const RootStats& s) {
  return {{"checked", s.checked},
          {"max_rel_error", s.max_rel_error},
          {"computed", s.computed},
          {"max_rel_error_computed", s.max_rel_error_computed},
          {"missed", s.missed},
          {"spurious", s.spurious},
          {"disagreements", s.disagreements}};
}
double finite_or(double x, double fallback) { return std::isfinite(x) ? x : fallback; }
}  // namespace

nlohmann::json VerifyReport::to_json() const {
  nlohmann::json j;
  j["scene"] = scene;
  j["number"] = number;
  j["discs"] = discs;
  j["events_checked"] = events_checked;
  j["rechecks_checked"] = rechecks_checked;
  j["slots_checked"] = slots_checked;
  j["sim_time"] = sim_time;
  j["predicates"] = {{"checked", predicates.checked}, {"wrong_sign", predicates.wrong_sign}};
  j["flip_roots"] = roots(flip_roots);
  j["collision_times"] = roots(collision_times);
  j["wall_times"] = roots(wall_times);
  j["wall_times"]["moving_unchecked"] = wall_moving_unchecked;
  if (!wall_note.empty()) j["wall_times"]["note"] = wall_note;
  j["moving_walls"] = {{"overlap_checks", moving_walls.overlap_checks},
                       {"overlaps", moving_walls.overlaps},
                       {"overlaps_undecided", moving_walls.overlaps_undecided},
                       {"max_depth", moving_walls.max_depth},
                       {"claims_checked", moving_walls.claims_checked},
                       {"claims_undecided", moving_walls.claims_undecided},
                       {"order_compared", moving_walls.order_compared},
                       {"order_undecided", moving_walls.order_undecided},
                       {"order_unchecked", moving_walls.order_unchecked},
                       {"seconds", moving_walls.seconds}};
  j["order_inversions"] = order_inversions;
  j["exact_ties"] = exact_ties;
  j["unscheduled"] = unscheduled;
  j["oracle_checks"] = oracle_checks;
  j["oracle_deferred"] = oracle_deferred;
  j["oracle_unplaced"] = oracle_unplaced;
  j["oracle_deferred_checked"] = oracle_deferred_checked;
  j["oracle_deferred_mismatches"] = oracle_deferred_mismatches;
  j["pop_mismatches"] = pop_mismatches;
  j["oracle_mismatches"] = oracle_mismatches;
  j["contact_edge_violations"] = contact_edge_violations;
  j["overlaps"] = overlaps;
  if (cylinder) j["padded_seam_contacts"] = padded_seam_contacts;
  j["energy_balance_error"] = energy_balance_error;
  j["max_overlap_engine"] = max_overlap_engine;
  j["kernel_solves"] = kernel_solves;
  j["filter_decided"] = filter_decided;
  j["seconds"] = seconds;
  if (baseline_seconds >= 0) {
    j["baseline"] = {{"seconds", baseline_seconds},
                     {"events", baseline_events},
                     {"slowdown", baseline_seconds > 0 ? seconds / baseline_seconds : 0.0}};
  }
  j["stop_reason"] = stop_reason;
  if (!engine_error.empty()) j["engine_error"] = engine_error;
  j["broken"] = broken();
  nlohmann::json w = nlohmann::json::array();
  for (const Finding& f : worst) {
    w.push_back({{"event", f.event},
                 {"time", f.time},
                 {"kind", f.kind},
                 {"discs", f.discs},
                 {"what", f.what},
                 {"value", finite_or(f.value, 1e308)},
                 {"violation", f.violation},
                 {"command", f.command}});
  }
  j["worst"] = w;
  return j;
}

void WorstList::add(Finding f) {
  if (f.violation) {
    if (violations_.size() < limit_) violations_.push_back(std::move(f));
    return;
  }
  if (errors_.size() == limit_ && !(f.value > errors_.back().value)) return;
  const auto at = std::upper_bound(errors_.begin(), errors_.end(), f.value,
                                   [](double v, const Finding& g) { return v > g.value; });
  errors_.insert(at, std::move(f));
  if (errors_.size() > limit_) errors_.pop_back();
}

std::vector<Finding> WorstList::list() const {
  std::vector<Finding> out = violations_;
  out.insert(out.end(), errors_.begin(), errors_.end());
  return out;
}

double WorstList::error_threshold() const { return errors_.size() < limit_ ? 0 : errors_.back().value; }

}  // namespace kinetri::verify
