// kinetri verify: run a scene under the shadow verifier (verify/shadow_verifier.hpp),
// print what it found and write the report (default out/verify.json). Exit 0 when no
// invariant broke, 1 when one did, 2 on bad input.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>

#include <nlohmann/json.hpp>

#include "kinetri/cli/commands.hpp"
#include "kinetri/cli/number_dispatch.hpp"
#include "kinetri/cli/verify_common.hpp"
#include "kinetri/io/atomic_file.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri::cli {

namespace {

struct VerifyCommandOptions {
  std::string scene;
  double until = std::numeric_limits<double>::infinity();
  std::uint64_t max_events = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t oracle_every = 10000;
  std::string report = "out/verify.json";
  std::string number = "double";
  std::optional<std::uint64_t> seed;
  std::size_t worst = 10;
  bool no_baseline = false;
  bool quiet = false;
};

constexpr std::uint64_t kDefaultEvents = 10000;

void print_report(const verify::VerifyReport& r, const std::string& scene) {
  const auto roots = [](const char* name, const verify::RootStats& s) {
    std::cout << "  " << name << s.checked << " checked, max relative error " << short_number(s.max_rel_error)
              << ", missed " << s.missed << ", spurious " << s.spurious;
  };
  std::cout << "kinetri verify " << scene << " (" << r.number << ", " << r.discs << " discs)\n"
            << "  events          " << r.events_checked << " (and " << r.rechecks_checked << " rechecks), "
            << r.slots_checked << " certificate slots checked, simulated " << r.sim_time
            << " s, stop: " << r.stop_reason << "\n"
            << "  predicates      " << r.predicates.checked << " checked, " << r.predicates.wrong_sign
            << " wrong signs\n";
  roots("flip/hull roots ", r.flip_roots);
  std::cout << "\n";
  roots("contact times   ", r.collision_times);
  std::cout << "\n";
  roots("wall times      ", r.wall_times);
  std::cout << (r.wall_moving_unchecked
                    ? ", moving walls unchecked " + std::to_string(r.wall_moving_unchecked)
                    : "")
            << "\n"
            << "  order           " << r.order_inversions << " inversions, " << r.exact_ties
            << " exact ties, " << r.unscheduled << " unscheduled certificates\n"
            << "  state checks    " << r.oracle_checks << ": oracle mismatches " << r.oracle_mismatches
            << ", contact-edge violations " << r.contact_edge_violations << ", overlaps " << r.overlaps
            << "\n";
  if (r.moving_walls.present) {
    // The certified enclosures' checks beyond the contact times (report "moving_walls").
    const auto& m = r.moving_walls;
    std::cout << "  moving walls    overlaps " << m.overlaps << " in " << m.overlap_checks << " gap checks ("
              << m.overlaps_undecided << " undecided, max depth " << short_number(m.max_depth) << "), claims "
              << m.claims_checked << " checked (" << m.claims_undecided << " undecided)\n"
              << "                  order " << m.order_compared << " comparisons with an enclosure ("
              << m.order_undecided << " undecided), " << m.order_unchecked << " pops unchecked\n";
  }
  std::cout << "  energy balance  " << short_number(r.energy_balance_error) << " (exact ledger)\n"
            << "  kernel solves   " << r.kernel_solves << "\n"
            << "  time            verify " << r.seconds << " s";
  if (r.baseline_seconds >= 0) {
    std::cout << ", plain " << r.number << " run " << r.baseline_seconds << " s ("
              << static_cast<std::uint64_t>(r.baseline_events) << " events): slowdown "
              << (r.baseline_seconds > 0 ? r.seconds / r.baseline_seconds : 0.0) << "x";
  }
  std::cout << "\n";
  const auto broken = r.broken();
  if (broken.empty()) {
    std::cout << "  invariants      all held\n";
  } else {
    std::cout << "  BROKEN          ";
    for (std::size_t i = 0; i < broken.size(); ++i) std::cout << (i ? ", " : "") << broken[i];
    std::cout << "\n";
  }
  std::size_t shown = 0;
  for (const verify::Finding& f : r.worst) {
    if (shown++ == 5) break;
    std::cout << "  worst: event " << f.event << " t = " << f.time << " " << f.kind << " discs";
    for (auto d : f.discs) std::cout << " " << d;
    std::cout << ": " << f.what << " (" << f.value << ")\n         " << f.command << "\n";
  }
}

}  // namespace

void add_verify(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<VerifyCommandOptions>();
  auto* cmd =
      app.add_subcommand("verify", "Run a scene under the shadow verifier: every decision checked exactly");
  cmd->add_option("scene", opt->scene, "Scene file (JSON)")->required();
  cmd->add_option("--max-events", opt->max_events,
                  "Stop after this many events (default 10000 without --until)");
  cmd->add_option("--until", opt->until, "Simulated time to stop at, in seconds");
  cmd->add_option(
      "--oracle-every", opt->oracle_every,
      "Compare with CGAL, check contacts, overlaps and energy every K events (0: only at the end)");
  cmd->add_option("--report", opt->report, "Report file (JSON, default out/verify.json)");
  cmd->add_option("--number", opt->number, std::string("Number type: ") + kNumberNames);
  cmd->add_option("--seed", opt->seed, "Seed for the scene's generators (overrides the scene's)");
  cmd->add_option("--worst", opt->worst,
                  "Violations and largest root errors kept in the report (default 10)");
  cmd->add_flag("--no-baseline", opt->no_baseline, "Skip the plain run that measures the slowdown");
  cmd->add_flag("--quiet", opt->quiet, "Nothing on stdout");
  cmd->callback([opt, &exit_code] {
    if (!(opt->until >= 0)) {
      std::cerr << "kinetri verify: --until must be >= 0 (got " << opt->until << ")\n";
      exit_code = kExitBadInput;
      return;
    }
    if (!std::isfinite(opt->until) && opt->max_events == std::numeric_limits<std::uint64_t>::max())
      opt->max_events = kDefaultEvents;
    auto scene = scene::read_scene(opt->scene, opt->seed);
    if (!scene) {
      std::cerr << scene.error().format() << "\n";
      exit_code = kExitBadInput;
      return;
    }
    VerifyCase c;
    c.number = opt->number;
    c.until = opt->until;
    c.max_events = opt->max_events;
    c.oracle_every = opt->oracle_every;
    c.worst = opt->worst;
    c.baseline = !opt->no_baseline;
    c.command = verify_command(opt->scene, opt->number, opt->seed, opt->until, opt->oracle_every);
    const CaseResult res = run_verify_case(scene.value(), c);
    if (res.status != CaseResult::Status::ok) {
      std::cerr << (res.status == CaseResult::Status::unsupported ? opt->scene
                                                                  : std::string("kinetri verify"))
                << ": " << (res.status == CaseResult::Status::unsupported ? "" : "--number: ") << res.message
                << "\n";
      exit_code = kExitBadInput;
      return;
    }
    nlohmann::json j = res.report.to_json();
    j["scene"] = opt->scene;
    if (opt->seed) j["seed"] = *opt->seed;
    j["oracle_every"] = opt->oracle_every;
    const std::filesystem::path file(opt->report);
    std::error_code ec;
    if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
    const std::string err =
        ec ? "cannot create directory " + file.parent_path().string() + ": " + ec.message()
           : io::atomic_write(file, j.dump(2) + "\n");
    if (!err.empty()) {
      std::cerr << "kinetri verify: " << err << "\n";
      exit_code = kExitBadInput;
      return;
    }
    if (!opt->quiet) {
      print_report(res.report, opt->scene);
      std::cout << "  wrote " << file.string() << "\n";
    }
    exit_code = res.report.broken().empty() ? kExitOk : kExitInvariant;
  });
}

}  // namespace kinetri::cli
