// Merging a campaign's records into its outputs: DIR/results.jsonl (one line per case of
// the spec, in the spec's case order) and DIR/summary.json + a printed table (per scene x
// number x mode: cases by status, median throughput, whether repeats agree on the event
// hash). Both depend only on the records, never on which process ran what or in which
// order, so a campaign split over MPI ranks merges to the same outputs as one process.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinetri/campaign/spec.hpp"

namespace kinetri::campaign {

/// Of a case's records the first complete one (ok/failed: a complete case never runs
/// again, so there is at most one unless two campaigns raced), else the latest by
/// exec.finished_at.
const nlohmann::json* pick_record(const std::vector<const nlohmann::json*>& records_of_case);

struct Merged {
  std::vector<nlohmann::json> lines;  // one per case that has a record, with "index" added
  nlohmann::json summary;
  std::string table;
  bool all_ok = false;           // every case ok and every repeat set agrees
  std::size_t foreign = 0;       // records of cases not in this spec (the spec changed)
};

Merged merge(const Spec& spec, const std::vector<Case>& cases, const std::vector<nlohmann::json>& records);

/// Writes DIR/results.jsonl and DIR/summary.json (atomically); returns "" or a message.
std::string write_merged(const std::filesystem::path& dir, const Merged& m);

}  // namespace kinetri::campaign
