// `kinetri campaign`: expands a spec into cases, skips those already complete in DIR's
// journals, runs the rest (its share of them when it is one of several MPI ranks) and
// merges every record into DIR/results.jsonl and DIR/summary.json (docs/campaigns.md).
// The MPI layer stays in the command (src/kinetri/cli/cmd_campaign.cpp): this code sees
// only the small Comm interface, so the library does not depend on MPI.
#pragma once

#include <functional>
#include <optional>
#include <ostream>
#include <string>

#include "kinetri/campaign/spec.hpp"

namespace kinetri::campaign {

/// The collective operations a campaign needs. Every rank calls them in the same order.
class Comm {
 public:
  virtual ~Comm() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// Ranks on this machine (to share its cores between them).
  virtual int local_size() const = 0;
  /// The minimum of `v` over all ranks (and a barrier).
  virtual int min_over_ranks(int v) = 0;
  /// Rank 0's `s`, on every rank.
  virtual void broadcast(std::string& s) = 0;
};

/// One process: rank 0 of 1.
class SingleProcess final : public Comm {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  int local_size() const override { return 1; }
  int min_over_ranks(int v) override { return v; }
  void broadcast(std::string&) override {}
};

struct Options {
  std::string spec;
  std::string out;
  std::optional<unsigned> jobs;     // default: the machine's cores / ranks on it
  std::optional<double> timeout;    // overrides the spec's
  bool quiet = false;               // no line per case
  bool dry_run = false;             // list the cases and what a run would do; run nothing
  NumberCheck known_number;
  std::string number_names;
  /// Whether this build has the subcommand of a mode (a spec may name `verify` before the
  /// build has it: its cases still run, end in error, and the plan says why up front).
  std::function<bool(const std::string&)> has_subcommand;
  std::string executable = "/proc/self/exe";
};

/// Runs the campaign; returns the exit code (the same on every rank): 0 every case ok
/// and repeats agree, 1 some case is not ok or repeats disagree, 2 bad input (spec,
/// options, an unusable DIR).
int run_campaign(const Options& opt, Comm& comm, std::ostream& out, std::ostream& err);

}  // namespace kinetri::campaign
