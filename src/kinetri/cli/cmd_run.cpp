// kinetri run: simulate a scene with the kinetic engine on a chosen number type and
// write DIR/summary.json.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>

#include <nlohmann/json.hpp>

#include "kinetri/cli/commands.hpp"
#include "kinetri/cli/number_dispatch.hpp"
#include "kinetri/cli/progress.hpp"
#include "kinetri/geometry/filtered_predicates.hpp"
#include "kinetri/io/atomic_file.hpp"
#include "kinetri/io/snapshot.hpp"
#include "kinetri/io/svg.hpp"
#include "kinetri/kinetic/engine.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri::cli {

namespace {

struct RunOptions {
  std::string scene;
  double until = std::numeric_limits<double>::infinity();
  std::uint64_t max_events = std::numeric_limits<std::uint64_t>::max();
  std::string number = "double";
  std::optional<std::uint64_t> seed;
  std::string out = "out";
  bool quiet = false;
  std::uint32_t snapshots = 0;  // --snapshots K (0: none)
  bool snapshot_triangulation = false;
  double fps = 25;
};

const char* stop_name(kinetic::StopReason r) {
  switch (r) {
    case kinetic::StopReason::until_reached: return "until";
    case kinetic::StopReason::max_events: return "max_events";
    case kinetic::StopReason::no_more_events: return "no_more_events";
    case kinetic::StopReason::error: return "error";
  }
  return "?";
}

struct Outcome {
  nlohmann::json summary;
  int exit_code;
  scene::Scene final_state;  // the scene with the discs where the run left them
  io::SvgOptions picture;    // and the triangulation's edges
  std::vector<std::string> notes = {};  // lines from the snapshot writer, printed at the end
};

// The triangulation's finite edges as disc index pairs, hull edges apart.
template <class T>
void triangulation_edges(const kinetic::Engine<T>& engine, std::vector<io::IndexPair>& edges,
                         std::vector<io::IndexPair>& hull_edges) {
  if (!engine.has_triangulation()) return;
  const triangulation::Tds& tds = engine.tds();
  tds.for_each_edge([&](triangulation::HalfEdge h) {
    const auto u = tds.origin(h), w = tds.target(h);
    if (u == triangulation::kInfinite || w == triangulation::kInfinite) return;
    const bool hull = tds.apex(h) == triangulation::kInfinite || tds.apex(tds.twin(h)) == triangulation::kInfinite;
    (hull ? hull_edges : edges).emplace_back(u, w);
  });
}

template <class T>
void final_picture(const kinetic::Engine<T>& engine, const scene::Scene& s, Outcome& out) {
  out.final_state = s;
  const auto discs = engine.discs_as_double();
  for (std::size_t i = 0; i < discs.size(); ++i) {
    out.final_state.discs[i].x = discs[i].x;
    out.final_state.discs[i].y = discs[i].y;
  }
  if (!engine.has_triangulation()) return;
  triangulation_edges(engine, out.picture.edges, out.picture.hull);
  out.picture.title = s.name + " at t = " + std::to_string(number::NumberTraits<T>::to_double(engine.now())) + " s";
}

/// |E(0) - E(T) - dissipated + wall_work| / max(|E(0)|, |E(T)|), in double.
template <class T>
double balance_error(const kinetic::Ledger<T>& l0, const kinetic::Ledger<T>& l1) {
  using Traits = number::NumberTraits<T>;
  const T gap = l0.total() - l1.total() - (l1.dissipated - l0.dissipated) + (l1.wall_work - l0.wall_work);
  const double scale = std::max(std::fabs(Traits::to_double(l0.total())), std::fabs(Traits::to_double(l1.total())));
  const double g = std::fabs(Traits::to_double(gap));
  return scale > 0 ? g / scale : g;
}

/// DIR/energy.csv: the ledger over time, one row per `dt` of simulated time (or per
/// 10,000 events when the run has no end time), plus the first and the last state. Rows
/// go to energy.csv.partial as they come; the file is renamed when the run ends, so a
/// killed run leaves a file that says it is partial, every complete line valid.
class EnergyLog {
 public:
  EnergyLog(const std::string& dir, double dt) : dt_(dt) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    path_ = std::filesystem::path(dir) / "energy.csv";
    out_.open(path_.string() + ".partial", std::ios::trunc);
    out_ << "time,events,kinetic,rotational,potential,total,dissipated,wall_work,balance_error\n";
    out_.precision(17);
  }
  bool due(double t, std::uint64_t events) const {
    return dt_ > 0 ? t >= next_t_ : events >= next_events_;
  }
  template <class T>
  void row(const kinetic::Engine<T>& e, const kinetic::Ledger<T>& l0) {
    using Traits = number::NumberTraits<T>;
    const kinetic::Ledger<T> l = e.ledger();
    const double t = Traits::to_double(e.now());
    out_ << t << ',' << e.counts().total << ',' << Traits::to_double(l.kinetic) << ','
         << Traits::to_double(l.rotational) << ',' << Traits::to_double(l.potential) << ','
         << Traits::to_double(l.total()) << ',' << Traits::to_double(l.dissipated) << ','
         << Traits::to_double(l.wall_work) << ',' << balance_error(l0, l) << '\n';
    while (dt_ > 0 && next_t_ <= t) next_t_ += dt_;
    next_events_ = e.counts().total + 10000;
  }
  void close() {
    out_.close();
    std::error_code ec;
    std::filesystem::rename(path_.string() + ".partial", path_, ec);
  }

 private:
  double dt_, next_t_ = 0;
  std::uint64_t next_events_ = 0;
  std::filesystem::path path_;
  std::ofstream out_;
};

// The engine's state at now as a frame (doubles), the walls where they are then.
template <class T>
io::Frame snapshot_frame(const kinetic::Engine<T>& engine, const scene::Scene& s, const kinetic::EngineConfig& config) {
  using Traits = number::NumberTraits<T>;
  io::Frame f;
  f.t = Traits::to_double(engine.now());
  f.walls = io::wall_positions(config, f.t);
  const auto discs = engine.discs_as_double();
  f.discs.reserve(discs.size());
  for (std::uint32_t i = 0; i < discs.size(); ++i) {
    const auto v = engine.velocity(i);
    const double w = Traits::to_double(engine.angular_velocity(i));
    f.discs.push_back({discs[i].x, discs[i].y, Traits::to_double(v.x), Traits::to_double(v.y), w, discs[i].r,
                       Traits::to_double(engine.mass(i)), s.discs[i].colour});
  }
  return f;
}

// engine.run in stretches that end at the snapshot times, a snapshot at each; stops
// early (with the snapshots so far) when the run does. The event sequence is the same
// as one run to `until`: run() only moves the clock, and motions are lazy.
template <class T>
kinetic::StopReason run_with_snapshots(kinetic::Engine<T>& engine, const RunOptions& opt, const scene::Scene& s,
                                       const kinetic::EngineConfig& config, const kinetic::EventObserver<T>& observer,
                                       std::vector<std::string>& notes) {
  io::SnapshotOptions so;
  so.dir = opt.out;
  so.count = opt.snapshots;
  so.until = opt.until;
  so.triangulation = opt.snapshot_triangulation;
  so.fps = opt.fps;
  io::SnapshotWriter writer(so, config, s.name);
  writer.open();
  kinetic::StopReason stop = kinetic::StopReason::until_reached;
  std::uint64_t left = opt.max_events;
  for (std::uint32_t k = 0; k < writer.count(); ++k) {
    const std::uint64_t before = engine.counts().total;
    stop = engine.run(writer.time(k), left, observer);
    left -= engine.counts().total - before;
    if (stop == kinetic::StopReason::max_events || stop == kinetic::StopReason::error) break;
    std::vector<io::IndexPair> edges, hull;
    if (opt.snapshot_triangulation) triangulation_edges(engine, edges, hull);
    writer.write(snapshot_frame(engine, s, config), edges, hull);
  }
  writer.finish();
  notes = writer.notes();
  return stop;
}

template <class T>
Outcome simulate(const RunOptions& opt, const scene::Scene& s) {
  using Traits = number::NumberTraits<T>;
  const auto t0 = std::chrono::steady_clock::now();
  kinetic::EngineConfig config = kinetic::engine_config(s);
  config.certified = is_certified_number(opt.number);
  kinetic::Engine<T> engine(config);
  const kinetic::Ledger<T> ledger0 = engine.ledger();
  const double e0 = Traits::to_double(ledger0.total());
  EnergyLog energy_log(opt.out, std::isfinite(opt.until) ? opt.until / 1000 : 0);
  energy_log.row(engine, ledger0);
  Progress progress(std::isfinite(opt.until) ? opt.until : 0, !opt.quiet);
  const auto t_start = std::chrono::steady_clock::now();
  const kinetic::EventObserver<T> observer = [&](const kinetic::Engine<T>& e, const kinetic::Event<T>&) {
    if ((e.counts().total & 1023) == 0) progress.update(Traits::to_double(e.now()), e.counts().total);
    if (energy_log.due(Traits::to_double(e.now()), e.counts().total)) energy_log.row(e, ledger0);
  };
  std::vector<std::string> snapshot_notes;
  const kinetic::StopReason stop = opt.snapshots ? run_with_snapshots(engine, opt, s, config, observer, snapshot_notes)
                                                 : engine.run(opt.until, opt.max_events, observer);
  energy_log.row(engine, ledger0);
  energy_log.close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  progress.finish();
  const double setup = std::chrono::duration<double>(t_start - t0).count();
  const kinetic::Ledger<T> ledger1 = engine.ledger();
  const double e1 = Traits::to_double(ledger1.total());
  const double balance = balance_error(ledger0, ledger1);
  const kinetic::Model& model = engine.model();
  const auto violations = engine.contact_edge_violations(1e-9);
  const kinetic::EventCounts& c = engine.counts();
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(engine.event_hash()));
  nlohmann::json j;
  j["scene"] = opt.scene;
  j["number"] = config.certified ? opt.number : Traits::name();
  if (opt.seed) j["seed"] = *opt.seed;
  j["discs"] = engine.size();
  j["sim_time"] = Traits::to_double(engine.now());
  j["wall_seconds"] = wall;
  j["setup_seconds"] = setup;
  j["stop_reason"] = stop_name(stop);
  j["events"] = {{"total", c.total}, {"flip", c.flip}, {"hull", c.hull}, {"disc_disc", c.disc_disc}, {"disc_wall", c.disc_wall}};
  j["collisions_per_second"] = wall > 0 ? c.disc_disc / wall : 0.0;
  j["events_per_second"] = wall > 0 ? c.total / wall : 0.0;
  j["energy"] = {{"initial", e0},
                 {"final", e1},
                 {"relative_change", e0 != 0 ? std::fabs(e1 - e0) / std::fabs(e0) : std::fabs(e1 - e0)},
                 {"kinetic", Traits::to_double(ledger1.kinetic)},
                 {"rotational", Traits::to_double(ledger1.rotational)},
                 {"potential", Traits::to_double(ledger1.potential)},
                 {"dissipated", Traits::to_double(ledger1.dissipated)},
                 {"wall_work", Traits::to_double(ledger1.wall_work)},
                 {"balance_error", balance}};
  j["model"] = {{"gravity", model.gravity},           {"friction", model.friction},
                {"rotation", model.friction},         {"inelastic", model.inelastic},
                {"moving_walls", model.moving_walls}, {"sliding_walls", model.sliding_walls},
                {"tc", model.tc}};
  j["impacts"] = {{"tc_elastic", engine.tc_impacts()},
                  {"sticking", engine.sticking_impacts()},
                  {"sliding", engine.sliding_impacts()},
                  {"rechecks", engine.rechecks()}};
  j["max_overlap"] = engine.max_overlap();
  j["contact_edge_violations"] = violations.size();
  j["event_hash"] = hash;
  j["triangulated"] = engine.has_triangulation();
  const geometry::FilterStats& fs = geometry::filter_stats();
  j["filter"] = {{"power_calls", fs.power_calls}, {"power_exact", fs.power_exact},
                 {"orient_calls", fs.orient_calls}, {"orient_exact", fs.orient_exact}};
  if (config.certified) {
    const kinetic::CertifiedStats& cs = engine.certified_stats();
    j["certified"] = {{"filtered", cs.filtered}, {"exact_slots", cs.exact_slots}, {"close_calls", cs.close_calls},
                      {"exact_orders", cs.exact_orders}, {"known_ties", cs.known_ties},
                      {"tightened", cs.tightened}, {"uncertified_walls", cs.uncertified_walls}};
  }
  if (!engine.error().empty()) j["error"] = engine.error();
  if (!opt.quiet) {
    std::cout << "kinetri run " << opt.scene << " (" << j["number"].get<std::string>() << ", " << engine.size() << " discs)\n"
              << "  simulated " << j["sim_time"].get<double>() << " s in " << wall << " s wall ("
              << stop_name(stop) << ")\n"
              << "  events " << c.total << ": flip " << c.flip << ", hull " << c.hull << ", disc-disc "
              << c.disc_disc << ", disc-wall " << c.disc_wall << "\n"
              << "  " << j["events_per_second"].get<double>() << " events/s, "
              << j["collisions_per_second"].get<double>() << " collisions/s\n"
              << "  energy " << e0 << " -> " << e1 << " J (dissipated " << j["energy"]["dissipated"].get<double>()
              << ", wall work " << j["energy"]["wall_work"].get<double>() << ", balance error " << balance << ")\n"
              << "  max overlap " << engine.max_overlap()
              << ", contact-edge violations " << violations.size() << ", event hash " << hash << "\n";
    if (!engine.error().empty()) std::cerr << "kinetri run: " << engine.error() << "\n";
  }
  Outcome out{j, engine.error().empty() ? kExitOk : kExitInvariant, {}, {}};
  final_picture(engine, s, out);
  out.notes = std::move(snapshot_notes);
  return out;
}

}  // namespace

void add_run(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run", "Simulate a scene; write DIR/summary.json and DIR/final.svg");
  cmd->add_option("scene", opt->scene, "Scene file (JSON)")->required();
  // Unsigned options: CLI11 would wrap "-5" to 2^64 - 5; refuse a sign instead.
  const CLI::Validator unsigned_integer(
      [](std::string& s) { return s.find_first_not_of("0123456789") == std::string::npos && !s.empty()
                                      ? std::string() : "must be a non-negative integer (got '" + s + "')"; },
      "UINT");
  auto* until = cmd->add_option("--until", opt->until, "Simulated time to stop at, in seconds (default: no limit)");
  cmd->add_option("--max-events", opt->max_events, "Stop after this many events")->check(unsigned_integer);
  cmd->add_option("--number", opt->number, std::string("Number type: ") + kNumberNames);
  cmd->add_option("--seed", opt->seed, "Seed for the scene's generators (overrides the scene's)")->check(unsigned_integer);
  cmd->add_option("--out", opt->out, "Output directory (default: out)");
  cmd->add_flag("--quiet", opt->quiet, "No progress bar and no summary on stdout");
  auto* snaps = cmd->add_option("--snapshots", opt->snapshots,
                                "Write K >= 2 snapshots evenly spaced over [0, until]: DIR/snapshots/frame-NNNNN.svg, "
                                "DIR/frames.jsonl, and DIR/animation.mp4 when ffmpeg is on PATH");
  cmd->add_flag("--snapshot-triangulation", opt->snapshot_triangulation,
                "Draw the triangulation's edges in the snapshots")->needs(snaps);
  cmd->add_option("--fps", opt->fps, "Frames per second of DIR/animation.mp4 (default 25)")->needs(snaps);
  cmd->callback([opt, until, &exit_code] {
    if (until->count() > 0 && !(std::isfinite(opt->until) && opt->until >= 0)) {
      std::cerr << "kinetri run: --until must be a finite time >= 0 in seconds (got " << opt->until << ")\n";
      exit_code = kExitBadInput;
      return;
    }
    if (!std::isfinite(opt->until) && opt->max_events == std::numeric_limits<std::uint64_t>::max()) {
      std::cerr << "kinetri run: give --until T or --max-events N (a run needs an end)\n";
      exit_code = kExitBadInput;
      return;
    }
    if (!(opt->until >= 0)) {
      std::cerr << "kinetri run: --until must be >= 0 (got " << opt->until << ")\n";
      exit_code = kExitBadInput;
      return;
    }
    if (opt->snapshots && (opt->snapshots < 2 || !std::isfinite(opt->until) || !(opt->fps > 0))) {
      std::cerr << "kinetri run: --snapshots K needs K >= 2, --until T (they are spaced over [0, T]) and --fps > 0 "
                   "(got K = " << opt->snapshots << ", until " << opt->until << ", fps " << opt->fps << ")\n";
      exit_code = kExitBadInput;
      return;
    }
    auto scene = scene::read_scene(opt->scene, opt->seed);
    if (!scene) {
      std::cerr << scene.error().format() << "\n";
      exit_code = kExitBadInput;
      return;
    }
    if (!with_number_type(opt->number, []<class T>() { return 0; })) {
      std::cerr << "kinetri run: --number: unknown number type '" << opt->number << "' (known: " << kNumberNames << ")\n";
      exit_code = kExitBadInput;
      return;
    }
    {
      // The output directory must be usable before hours of simulation go into it.
      std::error_code ec;
      std::filesystem::create_directories(opt->out, ec);
      if (ec || !std::filesystem::is_directory(opt->out)) {
        std::cerr << "kinetri run: --out " << opt->out << ": not a directory that can be created or written"
                  << (ec ? " (" + ec.message() + ")" : std::string()) << "\n";
        exit_code = kExitBadInput;
        return;
      }
    }
    std::optional<Outcome> outcome;
    try {
      outcome = with_number_type(opt->number, [&]<class T>() { return simulate<T>(*opt, scene.value()); });
    } catch (const kinetic::UnsupportedScene& e) {
      std::cerr << opt->scene << ": " << e.what() << "\n";
      exit_code = kExitBadInput;
      return;
    } catch (const io::SnapshotError& e) {
      std::cerr << "kinetri run: snapshots: " << e.what() << "\n";
      exit_code = kExitBadInput;
      return;
    }
    if (!outcome) {
      std::cerr << "kinetri run: --number: unknown number type '" << opt->number << "' (known: " << kNumberNames << ")\n";
      exit_code = kExitBadInput;
      return;
    }
    std::error_code ec;
    std::filesystem::create_directories(opt->out, ec);
    const std::filesystem::path file = std::filesystem::path(opt->out) / "summary.json";
    const std::string write_error = ec ? "cannot create directory " + opt->out + ": " + ec.message()
                                       : io::atomic_write(file, outcome->summary.dump(2) + "\n");
    if (!write_error.empty()) {
      std::cerr << "kinetri run: " << write_error << "\n";
      exit_code = kExitBadInput;
      return;
    }
    const std::string svg = (std::filesystem::path(opt->out) / "final.svg").string();
    if (const std::string e = io::write_svg(svg, outcome->final_state, outcome->picture); !e.empty()) {
      std::cerr << "kinetri run: " << e << "\n";
      exit_code = kExitBadInput;
      return;
    }
    if (!opt->quiet) std::cout << "  wrote " << file.string() << " and " << svg << "\n";
    if (!opt->quiet)
      for (const std::string& n : outcome->notes) std::cout << "  " << n << "\n";
    exit_code = outcome->exit_code;
  });
}

}  // namespace kinetri::cli
