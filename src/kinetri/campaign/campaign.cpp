#include "kinetri/campaign/campaign.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "kinetri/campaign/journal.hpp"
#include "kinetri/campaign/report.hpp"
#include "kinetri/campaign/runner.hpp"

namespace kinetri::campaign {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The command's exit codes (src/kinetri/cli/commands.hpp), which this library cannot include.
constexpr int kOk = 0, kNotOk = 1, kBadInput = 2;

std::string describe(const Spec& spec, const Case& c) {
  return spec.scenes[c.scene].path + " " + c.number + " seed " + (c.seed ? std::to_string(*c.seed) : "(scene's)") +
         " " + mode_name(c.mode) + " #" + std::to_string(c.repeat);
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "?";
  return buf;
}

}  // namespace

int run_campaign(const Options& opt, Comm& comm, std::ostream& out, std::ostream& err) {
  const int rank = comm.rank(), size = comm.size();
  const std::string who = size > 1 ? "kinetri campaign (rank " + std::to_string(rank) + "): " : "kinetri campaign: ";
  // Every rank decides the same things from the same files, but a file one machine cannot
  // see must not leave the others waiting: each step agrees, and only the lowest failing
  // rank speaks, so a mistake in the spec is reported once.
  auto agree = [&](bool ok, const std::string& msg) {
    const int first = comm.min_over_ranks(ok ? size : rank);
    if (!ok && first == rank) err << msg << std::endl;
    return first == size;
  };

  auto read = read_spec(opt.spec, opt.known_number, opt.number_names);
  if (!agree(read.ok(), read.ok() ? "" : read.error().format())) return kBadInput;
  Spec spec = std::move(read).value();
  if (opt.timeout) spec.timeout = opt.timeout;
  const std::vector<Case> cases = expand(spec);
  const fs::path dir = opt.out;

  if (opt.dry_run) {
    if (rank != 0) return kOk;
    std::error_code ec;
    const JournalContents journals = fs::is_directory(dir, ec) ? read_journals(dir) : JournalContents{};
    std::map<std::string, std::vector<const json*>> by_id;
    for (const json& r : journals.records) by_id[r["id"].get<std::string>()].push_back(&r);
    for (const Case& c : cases) {
      std::string what = "run";
      if (auto it = by_id.find(c.id); it != by_id.end()) {
        const std::string st = (*pick_record(it->second))["status"];
        what = is_complete(st) ? "skip (" + st + ")" : "run again (" + st + ")";
      }
      char idx[16];
      std::snprintf(idx, sizeof idx, "%4zu", c.index);
      out << idx << "  " << c.id << "  " << what << "  " << describe(spec, c) << "\n";
    }
    return kOk;
  }

  std::string error;
  std::optional<Journal> journal = Journal::open(dir, rank, error);
  if (!agree(journal.has_value(), who + error)) return kBadInput;

  // Rank 0 plans (every journal has been opened, so none still has a torn last line) and
  // tells the others which cases are left; rank r takes every size-th of them.
  std::string plan;
  if (rank == 0) {
    const JournalContents journals = read_journals(dir);
    for (const std::string& w : journals.warnings) err << "kinetri campaign: warning: " << w << "\n";
    std::set<std::string> complete, tried;
    for (const json& r : journals.records) {
      (is_complete(r["status"].get<std::string>()) ? complete : tried).insert(r["id"].get<std::string>());
    }
    std::size_t todo = 0, again = 0;
    for (const Case& c : cases) {
      if (complete.count(c.id)) continue;
      plan += std::to_string(c.index) + " ";
      ++todo;
      if (tried.count(c.id)) ++again;
    }
    for (const Mode m : spec.modes)
      if (opt.has_subcommand && !opt.has_subcommand(mode_name(m)))
        err << "kinetri campaign: warning: this kinetri build has no '" << mode_name(m)
            << "' subcommand: the spec's " << mode_name(m) << " cases will end in error\n";
    if (!opt.quiet) {
      out << "campaign " << spec.name << ": " << cases.size() << " cases, " << cases.size() - todo
          << " already complete in " << dir.string() << ", " << todo << " to run";
      if (again) out << " (" << again << " again after an error or timeout)";
      out << " on " << size << (size > 1 ? " ranks" : " process") << std::endl;
    }
  }
  comm.broadcast(plan);
  std::vector<const Case*> mine;
  {
    std::istringstream in(plan);
    std::size_t k = 0;
    for (std::size_t index; in >> index; ++k)
      if (k % static_cast<std::size_t>(size) == static_cast<std::size_t>(rank)) mine.push_back(&cases.at(index));
  }

  RunnerOptions ro;
  ro.dir = dir;
  ro.executable = opt.executable;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  ro.jobs = opt.jobs.value_or(std::max(1u, cores / static_cast<unsigned>(std::max(1, comm.local_size()))));
  ro.timeout = spec.timeout;
  ro.rank = rank;
  ro.host = host_name();
  std::size_t finished = 0;
  const std::string prefix = size > 1 ? "rank " + std::to_string(rank) + " " : "";
  error = run_cases(spec, mine, ro, [&](const Case& c, json rec) -> std::string {
    // kinetri's own words for a missing subcommand ("A subcommand is required") do not
    // name it; the record should, for whoever reads it later.
    if (rec["status"] == "error" && opt.has_subcommand && !opt.has_subcommand(mode_name(c.mode)))
      rec["message"] = rec["message"].get<std::string>() + " (this kinetri build has no '" + mode_name(c.mode) +
                       "' subcommand)";
    if (std::string e = journal->append(rec); !e.empty()) return e;
    ++finished;
    if (!opt.quiet) {
      std::string st = rec["status"];
      st.resize(std::max<std::size_t>(st.size(), 7), ' ');
      out << prefix << "[" << finished << "/" << mine.size() << "] " << st << " " << describe(spec, c) << ": ";
      if (rec.contains("message")) out << rec["message"].get<std::string>();
      else if (rec.contains("events") && rec["events"].contains("total"))
        out << rec["events"]["total"] << " events, hash " << rec.value("event_hash", std::string("?"));
      char secs[32];
      std::snprintf(secs, sizeof secs, " (%.2f s)", rec["exec"]["seconds"].get<double>());
      out << secs << std::endl;
    }
    return {};
  });
  const bool ran = agree(error.empty(), who + error);
  journal.reset();

  // Rank 0 merges every journal (all ranks have passed the agreement above, so all
  // records are on disk) and tells the others the exit code.
  std::string code = std::to_string(kNotOk);
  if (rank == 0) {
    const Merged m = merge(spec, cases, read_journals(dir).records);
    out << m.table;
    if (const std::string e = write_merged(dir, m); !e.empty()) {
      err << "kinetri campaign: " << e << std::endl;
    } else {
      if (!opt.quiet) out << "wrote " << (dir / "results.jsonl").string() << " and " << (dir / "summary.json").string() << "\n";
      code = std::to_string(ran && m.all_ok ? kOk : kNotOk);
    }
    out.flush();
  }
  comm.broadcast(code);
  return std::stoi(code);
}

}  // namespace kinetri::campaign
