// Runs campaign cases as subprocesses of the kinetri executable, at most `jobs` at a time.
// A subprocess isolates the campaign from a case's crash, runaway memory or endless run
// (the per-case timeout kills it); it dies with the campaign (PR_SET_PDEATHSIG), so a
// killed campaign leaves no case running into a directory a resume will use.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinetri/campaign/spec.hpp"

namespace kinetri::campaign {

struct RunnerOptions {
  std::filesystem::path dir;       // the campaign directory; case c runs in dir/cases/<id>
  std::string executable = "/proc/self/exe";
  unsigned jobs = 1;
  std::optional<double> timeout;   // seconds per case
  int rank = 0;
  std::string host;
};

/// The summary fields a record copies from the case's summary.json (a failed run's
/// "error" becomes the record's "message").
inline constexpr const char* kSummaryFields[] = {
    "discs", "sim_time", "stop_reason", "events", "event_hash", "collisions_per_second", "events_per_second",
    "energy", "max_overlap", "contact_edge_violations", "wall_seconds",
    // kinetri verify's report
    "events_checked", "predicates", "flip_roots", "collision_times", "wall_times", "order_inversions",
    "oracle_mismatches", "overlaps", "energy_balance_error"};

/// Called as each case finishes with its record (case_fields + exit_code, signal, status,
/// message, summary fields, exec {rank, host, seconds, finished_at}). A non-empty return
/// (the record could not be stored) stops the runner: running cases are killed.
using OnFinished = std::function<std::string(const Case&, nlohmann::json record)>;

/// Runs `cases` in order, in parallel up to opt.jobs. A case directory left by an earlier,
/// unrecorded attempt is moved to dir/attic/<id>.<k> first (nothing is deleted), so a
/// record is always built from this attempt's files. Returns "" or the message that
/// stopped it.
std::string run_cases(const Spec& spec, const std::vector<const Case*>& cases, const RunnerOptions& opt,
                      const OnFinished& on_finished);

}  // namespace kinetri::campaign
