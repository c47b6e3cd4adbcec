// kinetri horizon: run a scene in double with an MPFI interval shadow
// (verify/interval_shadow.hpp) and report how wide each disc's position enclosure grows
// and the horizon after which the arithmetic no longer determines the trajectory.
// Writes a JSON report (default out/horizon.json) and an SVG plot of the widths.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>

#include "kinetri/cli/commands.hpp"
#include "kinetri/io/atomic_file.hpp"
#include "kinetri/io/svg.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/scene/reader.hpp"
#include "verify/interval_shadow.hpp"

namespace kinetri::cli {

namespace {

struct HorizonOptions {
  std::string scene;
  unsigned bits = 53;
  double until = std::numeric_limits<double>::infinity();
  std::uint64_t max_events = 1'000'000;
  std::size_t samples = 100;
  std::optional<std::uint64_t> seed;
  std::string report = "out/horizon.json";
  std::string svg;
  bool keep_going = false;
  bool quiet = false;
};

std::string g6(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// log10 of the widths against the double run's time; the horizon as a red line.
std::string plot(const verify::HorizonReport& r, const std::string& title) {
  const double W = 640, H = 400, left = 70, right = 20, top = 40, bottom = 56;
  double tmax = r.reached ? r.horizon_time : r.sim_time, wmin = 1e300, wmax = 0;
  for (const verify::WidthSample& s : r.samples) {
    tmax = std::max(tmax, s.time);
    for (double w : {s.max_width, s.median_width})
      if (w > 0) wmin = std::min(wmin, w), wmax = std::max(wmax, w);
  }
  if (!(tmax > 0)) tmax = 1;
  if (wmax == 0) wmin = wmax = 1e-16;
  const double y0 = std::floor(std::log10(wmin)), y1 = std::max(y0 + 1, std::ceil(std::log10(wmax)));
  const auto X = [&](double t) { return left + t / tmax * (W - left - right); };
  const auto Y = [&](double w) {
    return H - bottom - (std::log10(std::max(w, std::pow(10.0, y0))) - y0) / (y1 - y0) * (H - top - bottom);
  };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">" << io::svg_escape(title)
    << "</text>\n<line x1=\"" << left << "\" y1=\"" << H - bottom << "\" x2=\"" << W - right << "\" y2=\""
    << H - bottom << "\" stroke=\"black\"/>\n<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left
    << "\" y2=\"" << H - bottom << "\" stroke=\"black\"/>\n";
  const int ystep = std::max(1, static_cast<int>((y1 - y0) / 8));
  for (int d = static_cast<int>(y0); d <= static_cast<int>(y1); d += ystep)
    o << "<line x1=\"" << left - 5 << "\" y1=\"" << Y(std::pow(10.0, d)) << "\" x2=\"" << left << "\" y2=\""
      << Y(std::pow(10.0, d)) << "\" stroke=\"black\"/><text x=\"" << left - 8 << "\" y=\""
      << Y(std::pow(10.0, d)) + 4 << "\" text-anchor=\"end\">1e" << d << "</text>\n";
  for (int k = 0; k <= 4; ++k)
    o << "<text x=\"" << X(tmax * k / 4) << "\" y=\"" << H - bottom + 18 << "\" text-anchor=\"middle\">"
      << g6(tmax * k / 4) << "</text>\n";
  o << "<text x=\"" << (left + W - right) / 2 << "\" y=\"" << H - 14
    << "\" text-anchor=\"middle\">simulated time (s)</text>\n<text x=\"16\" y=\"" << (top + H - bottom) / 2
    << "\" text-anchor=\"middle\" transform=\"rotate(-90 16 " << (top + H - bottom) / 2
    << ")\">width of a position enclosure (m)</text>\n";
  for (const auto& [field, colour, name] :
       {std::tuple{&verify::WidthSample::max_width, "#c03030", "widest disc"},
        std::tuple{&verify::WidthSample::median_width, "#3060c0", "median disc"}}) {
    o << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\" points=\"";
    for (const verify::WidthSample& s : r.samples) o << X(s.time) << "," << Y(s.*field) << " ";
    o << "\"/>\n<text x=\"" << left + 8 << "\" y=\"" << top + (colour[1] == 'c' ? 0 : 14) << "\" fill=\"" << colour
      << "\">" << name << "</text>\n";
  }
  if (r.reached)
    o << "<line x1=\"" << X(r.horizon_time) << "\" y1=\"" << top << "\" x2=\"" << X(r.horizon_time) << "\" y2=\""
      << H - bottom << "\" stroke=\"#c03030\" stroke-dasharray=\"4 3\"/><text x=\"" << X(r.horizon_time) - 4
      << "\" y=\"" << top + 28 << "\" text-anchor=\"end\" fill=\"#c03030\">horizon " << g6(r.horizon_time)
      << " s</text>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace

void add_horizon(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<HorizonOptions>();
  auto* cmd = app.add_subcommand(
      "horizon", "Follow a double run with MPFI intervals: position widths over time and the determinacy horizon");
  cmd->add_option("scene", opt->scene, "Scene file (JSON)")->required();
  cmd->add_option("--bits", opt->bits, "Interval precision in bits (>= 53, default 53: double's own)");
  cmd->add_option("--until", opt->until, "Simulated time to stop at, in seconds");
  cmd->add_option("--max-events", opt->max_events, "Stop after this many events (default 1000000)");
  cmd->add_option("--samples", opt->samples, "Width samples kept, at least (default 100)");
  cmd->add_option("--seed", opt->seed, "Seed for the scene's generators (overrides the scene's)");
  cmd->add_option("--report", opt->report, "Report file (JSON, default out/horizon.json)");
  cmd->add_option("--svg", opt->svg, "Plot file (default: the report's name with .svg)");
  cmd->add_flag("--keep-going", opt->keep_going, "Run the double run on past the horizon (to --until/--max-events)");
  cmd->add_flag("--quiet", opt->quiet, "Nothing on stdout");
  cmd->callback([opt, &exit_code] {
    const auto bad = [&](const std::string& msg) {
      std::cerr << "kinetri horizon: " << msg << "\n";
      exit_code = kExitBadInput;
    };
    if (opt->bits < 53 || opt->bits > 100000) return bad("--bits must be in [53, 100000] (got " + std::to_string(opt->bits) + ")");
    if (!(opt->until >= 0)) return bad("--until must be >= 0");
    if (opt->samples < 1 || opt->samples > 100000) return bad("--samples must be in [1, 100000]");
    auto scene = scene::read_scene(opt->scene, opt->seed);
    if (!scene) {
      std::cerr << scene.error().format() << "\n";
      exit_code = kExitBadInput;
      return;
    }
    verify::HorizonRunSpec spec;
    spec.bits = opt->bits;
    spec.until = std::isfinite(opt->until) ? opt->until : 1e300;
    spec.max_events = opt->max_events;
    spec.samples = opt->samples;
    spec.stop_at_horizon = !opt->keep_going;
    verify::HorizonReport r;
    try {
      r = verify::horizon_run(kinetic::engine_config(scene.value()), spec);
    } catch (const std::exception& e) {  // UnsupportedScene, or a scene the shadow cannot follow
      std::cerr << opt->scene << ": " << e.what() << "\n";
      exit_code = kExitBadInput;
      return;
    }
    nlohmann::json j = r.to_json();
    j["scene"] = opt->scene;
    if (opt->seed) j["seed"] = *opt->seed;
    const std::filesystem::path file(opt->report);
    const std::filesystem::path svg =
        opt->svg.empty() ? std::filesystem::path(file).replace_extension(".svg") : std::filesystem::path(opt->svg);
    std::error_code ec;
    for (const auto& f : {file, svg})
      if (f.has_parent_path()) std::filesystem::create_directories(f.parent_path(), ec);
    std::string err = ec ? "cannot create the output directory: " + ec.message() : io::atomic_write(file, j.dump(2) + "\n");
    if (err.empty()) err = io::atomic_write(svg, plot(r, "kinetri horizon " + opt->scene + " (" + std::to_string(r.bits) + " bits)"));
    if (!err.empty()) return bad(err);
    if (opt->quiet) return;
    std::cout << "kinetri horizon " << opt->scene << " (" << r.discs << " discs, intervals of " << r.bits << " bits)\n"
              << "  followed        " << r.impacts << " impacts in " << r.events << " events, to t = " << r.sim_time
              << " s\n";
    if (r.reached)
      std::cout << "  horizon         t = " << r.horizon_time << " s (event " << r.horizon_event << ", " << r.horizon_kind
                << "): " << r.horizon_reason << "\n";
    else
      std::cout << "  horizon         not reached: the trajectory is determined throughout\n";
    const verify::WidthSample last = r.samples.empty() ? verify::WidthSample{} : r.samples.back();
    std::cout << "  widths          at t = " << last.time << " s: widest " << g6(last.max_width) << " m (disc "
              << last.widest << "), median " << g6(last.median_width) << " m; widest time enclosure "
              << g6(r.max_time_width) << " s\n"
              << "  double outside  " << r.double_outside << " impact times of the double run outside the enclosure"
              << (r.double_outside ? " (worst by " + g6(r.worst_outside) + " s)" : std::string()) << "\n"
              << "  wrote " << file.string() << " and " << svg.string() << "\n";
  });
}

}  // namespace kinetri::cli
