// kinetri extremes: every scene of data/extremes (or --dir) verified on each number type:
// per case and type, passed or the invariants that broke. A broken invariant in double
// is a finding the table shows, not an error of the command (exit 0 unless --strict).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <regex>

#include <nlohmann/json.hpp>

#include "kinetri/cli/commands.hpp"
#include "kinetri/cli/number_dispatch.hpp"
#include "kinetri/cli/verify_common.hpp"
#include "kinetri/io/atomic_file.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri::cli {

namespace {

struct ExtremesOptions {
  std::string numbers = "double,certified,long-double,float128,mpfr-256";
  std::string dir = "data/extremes";
  std::string cases;  // regex on the file name
  std::uint64_t max_events = 2000;
  std::uint64_t oracle_every = 500;
  std::string report = "out/extremes.json";
  bool strict = false;
  bool quiet = false;
};

}  // namespace

void add_extremes(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<ExtremesOptions>();
  auto* cmd =
      app.add_subcommand("extremes", "Verify every extreme case (data/extremes/*.json) on each number type");
  cmd->add_option("--numbers", opt->numbers, "Comma-separated number types");
  cmd->add_option("--dir", opt->dir, "Directory of cases (default data/extremes)");
  cmd->add_option("--cases", opt->cases, "Only the cases whose file name matches this regex");
  cmd->add_option("--max-events", opt->max_events, "Events per case and type (default 2000)");
  cmd->add_option("--oracle-every", opt->oracle_every, "State checks every K events (default 500)");
  cmd->add_option("--report", opt->report, "Report file (JSON, default out/extremes.json)");
  cmd->add_flag("--strict", opt->strict, "Exit 1 when an invariant broke in some case");
  cmd->add_flag("--quiet", opt->quiet, "Nothing on stdout");
  cmd->callback([opt, &exit_code] {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_directory(opt->dir, ec)) {
      std::cerr << "kinetri extremes: --dir: " << opt->dir << " is not a directory\n";
      exit_code = kExitBadInput;
      return;
    }
    std::optional<std::regex> only;
    try {
      if (!opt->cases.empty()) only.emplace(opt->cases);
    } catch (const std::regex_error& e) {
      std::cerr << "kinetri extremes: --cases: not a regular expression: " << e.what() << "\n";
      exit_code = kExitBadInput;
      return;
    }
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(opt->dir, ec))
      if (entry.path().extension() == ".json" &&
          (!only || std::regex_search(entry.path().filename().string(), *only)))
        files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) {
      std::cerr << "kinetri extremes: no case (*.json) in " << opt->dir << "\n";
      exit_code = kExitBadInput;
      return;
    }
    const std::vector<std::string> names = split_list(opt->numbers);
    nlohmann::json j;
    j["dir"] = opt->dir;
    j["max_events"] = opt->max_events;
    j["oracle_every"] = opt->oracle_every;
    j["cases"] = nlohmann::json::array();
    bool any_broken = false;
    if (!opt->quiet)
      std::printf("%-24s %-12s %7s %8s  %s\n", "case", "number", "discs", "events",
                  "passed / invariants broken");
    for (const fs::path& file : files) {
      auto scene = scene::read_scene(file);
      if (!scene) {
        std::cerr << scene.error().format() << "\n";
        exit_code = kExitBadInput;
        return;
      }
      nlohmann::json jc;
      jc["case"] = file.stem().string();
      jc["file"] = file.string();
      jc["discs"] = scene.value().discs.size();
      jc["runs"] = nlohmann::json::array();
      for (const std::string& name : names) {
        VerifyCase c;
        c.number = name;
        c.max_events = opt->max_events;
        c.oracle_every = opt->oracle_every;
        c.baseline = false;
        c.command = verify_command(file.string(), name, std::nullopt, std::numeric_limits<double>::infinity(),
                                   opt->oracle_every);
        const CaseResult res = run_verify_case(scene.value(), c);
        nlohmann::json run;
        run["number"] = name;
        std::string line;
        if (res.status == CaseResult::Status::unknown_number) {
          std::cerr << "kinetri extremes: --numbers: " << res.message << "\n";
          exit_code = kExitBadInput;
          return;
        }
        if (res.status != CaseResult::Status::ok) {
          run["status"] = res.status == CaseResult::Status::unavailable ? "unavailable" : "unsupported";
          run["message"] = res.message;
          line = res.status == CaseResult::Status::unavailable ? "not available yet"
                                                               : "unsupported: " + res.message;
        } else {
          const verify::VerifyReport& r = res.report;
          const auto broken = r.broken();
          any_broken = any_broken || !broken.empty();
          run["status"] = broken.empty() ? "passed" : "broken";
          run["broken"] = broken;
          run["report"] = r.to_json();
          line = broken.empty() ? "passed" : "";
          for (std::size_t i = 0; i < broken.size(); ++i) line += (i ? ", " : "") + broken[i];
          if (!r.engine_error.empty()) line += " (the engine stopped)";
          run["events"] = r.events_checked;
        }
        if (!opt->quiet)
          std::printf(
              "%-24s %-12s %7zu %8s  %s\n", file.stem().string().c_str(), name.c_str(),
              scene.value().discs.size(),
              res.status == CaseResult::Status::ok ? std::to_string(res.report.events_checked).c_str() : "-",
              line.c_str());
        std::fflush(stdout);
        jc["runs"].push_back(run);
      }
      j["cases"].push_back(jc);
    }
    const fs::path out(opt->report);
    if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
    const std::string err = io::atomic_write(out, j.dump(2) + "\n");
    if (!err.empty()) {
      std::cerr << "kinetri extremes: " << err << "\n";
      exit_code = kExitBadInput;
      return;
    }
    if (!opt->quiet) std::printf("  wrote %s\n", out.string().c_str());
    exit_code = opt->strict && any_broken ? kExitInvariant : kExitOk;
  });
}

}  // namespace kinetri::cli
