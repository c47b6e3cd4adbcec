// kinetri trade: the speed/accuracy trade of the number types on one scene. Each type runs
// the same events twice: plainly (events per second) and under the shadow verifier (its
// errors, exactly). A table on the terminal, the JSON report and an SVG plot of cost
// (slowdown against double) against error (the largest relative error of an event time).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kinetri/cli/commands.hpp"
#include "kinetri/cli/number_dispatch.hpp"
#include "kinetri/cli/verify_common.hpp"
#include "kinetri/io/atomic_file.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri::cli {

namespace {

struct TradeOptions {
  std::string scene;
  std::string numbers = "double,certified,long-double,float128,mpfr-128,mpfr-256";
  std::uint64_t max_events = 5000;
  double until = std::numeric_limits<double>::infinity();
  std::uint64_t oracle_every = 1000;
  std::string report = "out/trade.json";
  std::string svg;
  std::optional<std::uint64_t> seed;
  bool quiet = false;
};

struct Row {
  std::string number;
  CaseResult result;
  double events_per_second = -1, slowdown = -1, root_error = -1;
  bool ok() const { return result.status == CaseResult::Status::ok; }
};

double max_root_error(const verify::VerifyReport& r) {
  return std::max({r.flip_roots.max_rel_error, r.collision_times.max_rel_error, r.wall_times.max_rel_error});
}

nlohmann::json row_json(const Row& row) {
  nlohmann::json j;
  j["number"] = row.number;
  if (!row.ok()) {
    j["status"] = row.result.status == CaseResult::Status::unavailable ? "unavailable" : "unsupported";
    j["message"] = row.result.message;
    return j;
  }
  const verify::VerifyReport& r = row.result.report;
  j["status"] = "ok";
  j["number_name"] = r.number;
  j["events"] = r.baseline_events;
  j["events_per_second"] = row.events_per_second;
  j["slowdown_vs_double"] = row.slowdown;
  j["wrong_signs"] = r.predicates.wrong_sign;
  j["order_inversions"] = r.order_inversions;
  j["missed"] = r.flip_roots.missed + r.collision_times.missed + r.wall_times.missed;
  j["spurious"] = r.flip_roots.spurious + r.collision_times.spurious + r.wall_times.spurious;
  j["max_root_error"] = row.root_error;
  j["energy_balance_error"] = r.energy_balance_error;
  j["max_overlap"] = r.max_overlap_engine;
  j["verify_seconds"] = r.seconds;
  j["plain_seconds"] = r.baseline_seconds;
  j["broken"] = r.broken();
  j["report"] = r.to_json();
  return j;
}

std::string fmt(double x, const char* f = "%.3g") {
  if (x < 0) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

/// Cost (slowdown, log) against error (largest relative event-time error, log).
std::string plot(const std::vector<Row>& rows, const std::string& title) {
  const double W = 640, H = 420, left = 70, right = 20, top = 40, bottom = 60;
  double emin = 1e300, emax = 0, smax = 1;
  for (const Row& r : rows) {
    if (!r.ok()) continue;
    if (r.root_error > 0) {
      emin = std::min(emin, r.root_error);
      emax = std::max(emax, r.root_error);
    }
    smax = std::max(smax, r.slowdown);
  }
  if (emax == 0) emin = emax = 1e-16;
  const double x0 = std::floor(std::log10(emin)) - 1, x1 = std::ceil(std::log10(emax)) + 1;
  const double y0 = -0.5, y1 = std::max(1.0, std::ceil(std::log10(smax) + 0.2));
  const auto X = [&](double e) { return left + (std::log10(e) - x0) / (x1 - x0) * (W - left - right); };
  const auto Y = [&](double s) { return H - bottom - (std::log10(s) - y0) / (y1 - y0) * (H - top - bottom); };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">" << title
    << "</text>\n";
  // Axes with decade ticks.
  o << "<line x1=\"" << left << "\" y1=\"" << H - bottom << "\" x2=\"" << W - right << "\" y2=\""
    << H - bottom << "\" stroke=\"black\"/>\n<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left
    << "\" y2=\"" << H - bottom << "\" stroke=\"black\"/>\n";
  const int xstep = std::max(1, static_cast<int>((x1 - x0) / 10));
  for (int d = static_cast<int>(x0); d <= static_cast<int>(x1); d += xstep) {
    const double x = X(std::pow(10.0, d));
    o << "<line x1=\"" << x << "\" y1=\"" << H - bottom << "\" x2=\"" << x << "\" y2=\"" << H - bottom + 5
      << "\" stroke=\"black\"/><text x=\"" << x << "\" y=\"" << H - bottom + 18
      << "\" text-anchor=\"middle\">1e" << d << "</text>\n";
  }
  for (int d = 0; d <= static_cast<int>(y1); ++d) {
    const double y = Y(std::pow(10.0, d));
    o << "<line x1=\"" << left - 5 << "\" y1=\"" << y << "\" x2=\"" << left << "\" y2=\"" << y
      << "\" stroke=\"black\"/><text x=\"" << left - 8 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">"
      << fmt(std::pow(10.0, d), "%g") << "x</text>\n";
  }
  o << "<text x=\"" << (left + W - right) / 2 << "\" y=\"" << H - 18
    << "\" text-anchor=\"middle\">largest relative error of an event time (exact check)</text>\n"
    << "<text x=\"16\" y=\"" << (top + H - bottom) / 2
    << "\" text-anchor=\"middle\" transform=\"rotate(-90 16 " << (top + H - bottom) / 2
    << ")\">time per event / double's</text>\n";
  std::string missing;
  for (const Row& r : rows) {
    if (!r.ok()) {
      missing += (missing.empty() ? "" : ", ") + r.number;
      continue;
    }
    const double e = r.root_error > 0 ? r.root_error : std::pow(10.0, x0);
    const double x = X(e), y = Y(std::max(r.slowdown, std::pow(10.0, y0)));
    const bool broken = !r.result.report.broken().empty();
    // Labels right of the point, or left of it near the right edge.
    const bool flip = x > 0.75 * W;
    o << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"5\" fill=\"" << (broken ? "#c03030" : "#3060c0")
      << "\"/><text x=\"" << (flip ? x - 8 : x + 8) << "\" y=\"" << y - 6 << "\" text-anchor=\""
      << (flip ? "end" : "start") << "\">" << r.result.report.number << "</text>\n";
  }
  o << "<text x=\"" << left << "\" y=\"" << top - 4 << "\" fill=\"#555\">red: some invariant broke"
    << (missing.empty() ? "" : "; not run: " + missing) << "</text>\n</svg>\n";
  return o.str();
}

}  // namespace

void add_trade(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<TradeOptions>();
  auto* cmd = app.add_subcommand(
      "trade", "Speed against accuracy of the number types on one scene (table, JSON, SVG)");
  cmd->add_option("scene", opt->scene, "Scene file (JSON)")->required();
  cmd->add_option("--numbers", opt->numbers, "Comma-separated number types (double is always included)");
  cmd->add_option("--max-events", opt->max_events, "Events per run (default 5000)");
  cmd->add_option("--until", opt->until, "Simulated time to stop at, in seconds");
  cmd->add_option("--oracle-every", opt->oracle_every, "State checks every K events (default 1000)");
  cmd->add_option("--report", opt->report, "Report file (JSON, default out/trade.json)");
  cmd->add_option("--svg", opt->svg, "Plot file (default: the report's name with .svg)");
  cmd->add_option("--seed", opt->seed, "Seed for the scene's generators");
  cmd->add_flag("--quiet", opt->quiet, "Nothing on stdout");
  cmd->callback([opt, &exit_code] {
    std::vector<std::string> names = split_list(opt->numbers);
    if (std::find(names.begin(), names.end(), "double") == names.end()) names.insert(names.begin(), "double");
    auto scene = scene::read_scene(opt->scene, opt->seed);
    if (!scene) {
      std::cerr << scene.error().format() << "\n";
      exit_code = kExitBadInput;
      return;
    }
    std::vector<Row> rows;
    for (const std::string& name : names) {
      VerifyCase c;
      c.number = name;
      c.until = opt->until;
      c.max_events = opt->max_events;
      c.oracle_every = opt->oracle_every;
      c.command = verify_command(opt->scene, name, opt->seed, opt->until, opt->oracle_every);
      if (!opt->quiet) std::cerr << "kinetri trade: " << name << "...\n";
      Row row{name, run_verify_case(scene.value(), c)};
      if (row.result.status == CaseResult::Status::unknown_number) {
        std::cerr << "kinetri trade: --numbers: " << row.result.message << "\n";
        exit_code = kExitBadInput;
        return;
      }
      if (row.result.status == CaseResult::Status::unsupported) {
        std::cerr << opt->scene << ": " << row.result.message << "\n";
        exit_code = kExitBadInput;
        return;
      }
      rows.push_back(std::move(row));
    }
    const Row* base = nullptr;
    for (Row& r : rows) {
      if (!r.ok()) continue;
      const verify::VerifyReport& v = r.result.report;
      r.events_per_second = v.baseline_seconds > 0 ? v.baseline_events / v.baseline_seconds : -1;
      r.root_error = max_root_error(v);
      if (r.number == "double") base = &r;
    }
    for (Row& r : rows)
      if (r.ok() && base && r.events_per_second > 0)
        r.slowdown = base->events_per_second / r.events_per_second;
    nlohmann::json j;
    j["scene"] = opt->scene;
    j["max_events"] = opt->max_events;
    if (std::isfinite(opt->until)) j["until"] = opt->until;
    j["oracle_every"] = opt->oracle_every;
    j["rows"] = nlohmann::json::array();
    for (const Row& r : rows) j["rows"].push_back(row_json(r));
    const std::filesystem::path file(opt->report);
    const std::filesystem::path svg = opt->svg.empty() ? std::filesystem::path(file).replace_extension(".svg")
                                                       : std::filesystem::path(opt->svg);
    std::error_code ec;
    if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
    if (svg.has_parent_path()) std::filesystem::create_directories(svg.parent_path(), ec);
    std::string err = io::atomic_write(file, j.dump(2) + "\n");
    if (err.empty()) err = io::atomic_write(svg, plot(rows, "kinetri trade " + opt->scene));
    if (!err.empty()) {
      std::cerr << "kinetri trade: " << err << "\n";
      exit_code = kExitBadInput;
      return;
    }
    if (!opt->quiet) {
      std::printf("kinetri trade %s (%llu events per run)\n", opt->scene.c_str(),
                  static_cast<unsigned long long>(opt->max_events));
      std::printf("%-12s %11s %9s %11s %10s %10s %11s %11s %11s  %s\n", "number", "events/s", "slowdown",
                  "wrong sign", "inversions", "missed", "root error", "energy err", "max overlap",
                  "invariants");
      for (const Row& r : rows) {
        if (!r.ok()) {
          std::printf("%-12s %s\n", r.number.c_str(), r.result.message.c_str());
          continue;
        }
        const verify::VerifyReport& v = r.result.report;
        const auto broken = v.broken();
        std::string b = broken.empty() ? "held" : "";
        for (std::size_t i = 0; i < broken.size(); ++i) b += (i ? "," : "") + broken[i];
        std::printf("%-12s %11s %9s %11llu %10llu %10llu %11s %11s %11s  %s\n", v.number.c_str(),
                    fmt(r.events_per_second, "%.4g").c_str(), (fmt(r.slowdown, "%.2f") + "x").c_str(),
                    static_cast<unsigned long long>(v.predicates.wrong_sign),
                    static_cast<unsigned long long>(v.order_inversions),
                    static_cast<unsigned long long>(v.flip_roots.missed + v.collision_times.missed +
                                                    v.wall_times.missed),
                    fmt(r.root_error, "%.2g").c_str(), fmt(v.energy_balance_error, "%.2g").c_str(),
                    fmt(v.max_overlap_engine, "%.2g").c_str(), b.c_str());
      }
      std::printf("  wrote %s and %s\n", file.string().c_str(), svg.string().c_str());
    }
    exit_code = kExitOk;
  });
}

}  // namespace kinetri::cli
