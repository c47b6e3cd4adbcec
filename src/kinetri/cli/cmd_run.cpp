// kinetri run: simulate a scene with the kinetic engine on a chosen number type and
// write DIR/summary.json. With --checkpoint-every (and on SIGINT / SIGTERM) it writes
// DIR/checkpoint, from which `kinetri run --resume DIR` continues bit for bit
// (docs/checkpoints.md).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <numbers>

#include <nlohmann/json.hpp>

#include "kinetri/cli/commands.hpp"
#include "kinetri/cli/number_dispatch.hpp"
#include "kinetri/cli/progress.hpp"
#include "kinetri/geometry/filtered_predicates.hpp"
#include "kinetri/io/atomic_file.hpp"
#include "kinetri/io/snapshot.hpp"
#include "kinetri/io/svg.hpp"
#include "kinetri/kinetic/checkpoint.hpp"
#include "kinetri/kinetic/engine.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/measure/pressure.hpp"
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
  double equilibrate = 0;  // --equilibrate T: the pressure is measured over [T, until]
  std::optional<double> checkpoint_every;  // --checkpoint-every SECONDS of wall time
  std::string resume;                      // --resume DIR
};

/// Exit code of a run stopped by SIGINT or SIGTERM after it wrote its checkpoint.
constexpr int kExitInterrupted = 3;

// --- checkpoints: the run's own state next to the engine's ---

std::string hex_double(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

std::string hex64(std::uint64_t x) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(x));
  return buf;
}

std::optional<std::string> read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return std::nullopt;
  return s;
}

/// What a checkpoint records besides the engine: the settings `--resume` takes instead of
/// flags, and the counters of the run and of its energy log. Doubles as C99 hex floats.
struct RunState {
  std::string scene;       // as given (summary.json's "scene")
  std::string scene_file;  // absolute path
  std::string scene_hash;  // FNV-1a-64 of the scene file's bytes
  std::optional<std::uint64_t> seed;
  double until = 0;
  std::uint64_t max_events = 0;
  std::string number;
  double checkpoint_every = -1;  // < 0: only on SIGINT / SIGTERM
  double wall_seconds = 0, setup_seconds = 0;
  double energy_dt = 0, energy_next_t = 0;
  std::uint64_t energy_next_events = 0, energy_bytes = 0;
  std::uint64_t checkpoints = 0, resumes = 0;
  bool complete = false;

  nlohmann::json to_json() const {
    nlohmann::json j;
    j["kind"] = "kinetri run";
    j["scene"] = scene;
    j["scene_file"] = scene_file;
    j["scene_hash"] = scene_hash;
    if (seed) j["seed"] = *seed;
    j["until"] = hex_double(until);
    j["max_events"] = max_events;
    j["number"] = number;
    j["checkpoint_every"] = hex_double(checkpoint_every);
    j["wall_seconds"] = hex_double(wall_seconds);
    j["setup_seconds"] = hex_double(setup_seconds);
    j["energy"] = {{"dt", hex_double(energy_dt)},
                   {"next_t", hex_double(energy_next_t)},
                   {"next_events", energy_next_events},
                   {"bytes", energy_bytes}};
    j["checkpoints"] = checkpoints;
    j["resumes"] = resumes;
    j["complete"] = complete;
    return j;
  }

  /// Throws CheckpointError naming the JSON path of what is missing or malformed.
  static RunState from_json(const std::string& text) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw kinetic::CheckpointError(std::string("header: not JSON: ") + e.what());
    }
    auto field = [&](const nlohmann::json& obj, const std::string& path,
                     const char* key) -> const nlohmann::json& {
      if (!obj.is_object() || !obj.contains(key))
        throw kinetic::CheckpointError("header: " + path + key + ": missing");
      return obj[key];
    };
    auto str = [&](const nlohmann::json& obj, const std::string& path, const char* key) {
      const nlohmann::json& v = field(obj, path, key);
      if (!v.is_string()) throw kinetic::CheckpointError("header: " + path + key + ": not a string");
      return v.get<std::string>();
    };
    auto u64 = [&](const nlohmann::json& obj, const std::string& path, const char* key) {
      const nlohmann::json& v = field(obj, path, key);
      if (!v.is_number_unsigned())
        throw kinetic::CheckpointError("header: " + path + key + ": not an unsigned integer");
      return v.get<std::uint64_t>();
    };
    auto dbl = [&](const nlohmann::json& obj, const std::string& path, const char* key) {
      const std::string s = str(obj, path, key);
      char* end = nullptr;
      const double d = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0')
        throw kinetic::CheckpointError("header: " + path + key + ": not a number");
      return d;
    };
    if (str(j, "", "kind") != "kinetri run")
      throw kinetic::CheckpointError("header: kind: not a kinetri run checkpoint");
    RunState r;
    r.scene = str(j, "", "scene");
    r.scene_file = str(j, "", "scene_file");
    r.scene_hash = str(j, "", "scene_hash");
    if (j.contains("seed")) r.seed = u64(j, "", "seed");
    r.until = dbl(j, "", "until");
    r.max_events = u64(j, "", "max_events");
    r.number = str(j, "", "number");
    r.checkpoint_every = dbl(j, "", "checkpoint_every");
    r.wall_seconds = dbl(j, "", "wall_seconds");
    r.setup_seconds = dbl(j, "", "setup_seconds");
    const nlohmann::json& e = field(j, "", "energy");
    r.energy_dt = dbl(e, "energy.", "dt");
    r.energy_next_t = dbl(e, "energy.", "next_t");
    r.energy_next_events = u64(e, "energy.", "next_events");
    r.energy_bytes = u64(e, "energy.", "bytes");
    r.checkpoints = u64(j, "", "checkpoints");
    r.resumes = u64(j, "", "resumes");
    const nlohmann::json& c = field(j, "", "complete");
    if (!c.is_boolean()) throw kinetic::CheckpointError("header: complete: not a boolean");
    r.complete = c.get<bool>();
    return r;
  }
};

/// A run to continue: the checkpoint's settings and the engine state.
struct Resume {
  RunState run;
  std::string state;
};

// SIGINT and SIGTERM only raise a flag; the run loop checks it between events, writes
// the checkpoint and the summary, and returns kExitInterrupted.
volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_stop_signal(int sig) { g_signal = sig; }

class StopSignals {
 public:
  StopSignals() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ = {};
  struct sigaction old_term_ = {};
};

// Blocks of the pressure measurement (docs/pressure.md): 20 block means give the
// standard error to about 16%.
constexpr std::uint32_t kPressureBlocks = 20;

// Why the pressure block of summary.json is not measured for this run, or "" if it is.
// Z = P A / (N kT) is an equilibrium property of elastic hard discs in a static box:
// gravity makes the pressure depend on height, dissipation and moving walls keep the gas
// out of equilibrium (and kT drifts).
std::string pressure_not_applicable(const kinetic::Model& m, const RunOptions& opt, std::size_t discs) {
  if (discs == 0) return "no discs";
  if (m.gravity) return "gravity: the pressure varies with height";
  if (m.inelastic) return "dissipative impacts (restitution < 1 or friction): no equilibrium";
  if (m.moving_walls || m.sliding_walls) return "moving walls: no equilibrium";
  if (!std::isfinite(opt.until)) return "needs --until (the blocks divide [equilibrate, until])";
  if (!(opt.until > opt.equilibrate)) return "--until is 0: nothing to measure";
  return "";
}

template <class T>
nlohmann::json pressure_summary(const measure::PressureMeter<T>* meter, const kinetic::Engine<T>& engine,
                                const kinetic::EngineConfig& config, const RunOptions& opt,
                                const std::string& not_applicable) {
  using Traits = number::NumberTraits<T>;
  // Missing estimates (no complete block, one block: no error) are NaN, written as null.
  if (!meter) return {{"not_applicable", not_applicable}, {"equilibrate", opt.equilibrate}};
  double covered = 0;
  for (const kinetic::DiscInit& d : config.discs) covered += std::numbers::pi * d.r * d.r;
  const double eta = covered / (config.width * config.height);
  const measure::PressureResult r =
      meter->result(Traits::to_double(engine.now()), Traits::to_double(measure::translational_kT(engine)));
  nlohmann::json j = {{"method", "collision_virial"},
          {"boundary", measure::boundary_name(engine)},
          {"Z", r.z.mean},
          {"Z_error", r.z.error},
          {"kT", r.kT},
          {"collision_rate_per_disc", r.collision_rate.mean},
          {"collision_rate_error", r.collision_rate.error},
          {"mean_free_time", r.mean_free_time},
          {"mean_free_time_error", r.mean_free_time_error},
          {"blocks", r.blocks},
          {"block_time", r.block_time},
          {"equilibrate", opt.equilibrate},
          {"measured_time", r.measured_time},
          {"collisions", r.collisions},
          {"wall_impacts", r.wall_impacts},
          {"packing_fraction", eta},
          {"henderson_Z", measure::henderson_z(eta)}};
  // The walls' momentum flux, from the walls that exist: there are none on the torus, where
  // Z is the bulk Z itself; a cylinder has two.
  if (r.perimeter > 0) {
    j["Z_wall"] = r.z_wall.mean;
    j["Z_wall_error"] = r.z_wall.error;
  }
  return j;
}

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
  // A checkpointed run that finished: DIR/energy.csv.partial is renamed and this written
  // after summary.json and final.svg, so a kill before leaves a run that resumes.
  std::optional<kinetic::CheckpointContent> complete_checkpoint = {};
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
    // Periodic: the picture shows wrapped positions; an edge whose wrapped ends are not its
    // geometric ends (it crosses the seam) would cross the picture, so it is left out.
    if (engine.periodic()) {
      using Tr = number::NumberTraits<T>;
      const triangulation::Cell o = triangulation::edge_offset(engine.corner_cells(), h);
      const auto pu = engine.position(u), pw = engine.position(w);
      const auto qu = engine.wrapped_position(u), qw = engine.wrapped_position(w);
      const double lx = Tr::to_double(engine.box_width()), ly = Tr::to_double(engine.box_height());
      const double gx = Tr::to_double(pw.x - pu.x) + o.x * lx, gy = Tr::to_double(pw.y - pu.y) + o.y * ly;
      const double dx = Tr::to_double(qw.x - qu.x), dy = Tr::to_double(qw.y - qu.y);
      if (std::fabs(gx - dx) > 0.5 * lx || std::fabs(gy - dy) > 0.5 * ly) return;
    }
    const bool hull = tds.apex(h) == triangulation::kInfinite || tds.apex(tds.twin(h)) == triangulation::kInfinite;
    (hull ? hull_edges : edges).emplace_back(u, w);
  });
}

template <class T>
void final_picture(const kinetic::Engine<T>& engine, const scene::Scene& s, Outcome& out) {
  out.final_state = s;
  const auto discs = engine.discs_as_double();
  for (std::size_t i = 0; i < discs.size(); ++i) {
    // Periodic positions are unwrapped; the picture shows them in the box.
    const auto p = engine.wrapped_position(static_cast<std::uint32_t>(i));
    out.final_state.discs[i].x = number::NumberTraits<T>::to_double(p.x);
    out.final_state.discs[i].y = number::NumberTraits<T>::to_double(p.y);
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
/// max(10,000, 4 N) events when the run has no end time), plus the first and the last state. Rows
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
  /// Continues the log of a checkpointed run: the rows written after the checkpoint (a
  /// killed run may have written some) are cut, the rest is appended to. Call
  /// resume_error first.
  EnergyLog(const std::string& dir, const RunState& r)
      : dt_(r.energy_dt), next_t_(r.energy_next_t), next_events_(r.energy_next_events) {
    path_ = std::filesystem::path(dir) / "energy.csv";
    std::error_code ec;
    if (!std::filesystem::exists(partial(), ec)) std::filesystem::rename(path_, partial(), ec);
    std::filesystem::resize_file(partial(), r.energy_bytes, ec);
    out_.open(partial(), std::ios::app);
    out_.precision(17);
  }
  /// Why the log of a checkpointed run cannot be continued ("" if it can).
  static std::string resume_error(const std::string& dir, const RunState& r) {
    const std::filesystem::path p = std::filesystem::path(dir) / "energy.csv.partial";
    std::error_code ec;
    // A finished run killed between renaming its log and marking its checkpoint complete.
    const std::filesystem::path done = std::filesystem::path(dir) / "energy.csv";
    if (!std::filesystem::exists(p, ec) && std::filesystem::file_size(done, ec) >= r.energy_bytes && !ec)
      return "";
    const std::uintmax_t size = std::filesystem::file_size(p, ec);
    if (ec) return p.string() + ": cannot continue the energy log: " + ec.message();
    if (size < r.energy_bytes)
      return p.string() + ": cannot continue the energy log: " + std::to_string(size) +
              " bytes, the checkpoint records " + std::to_string(r.energy_bytes);
    return "";
  }
  /// Flushes the rows to disk (fsync) and records the log's state in r.
  void sync(RunState& r) {
    out_.flush();
    if (const int fd = ::open(partial().c_str(), O_RDONLY | O_CLOEXEC); fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
    std::error_code ec;
    r.energy_bytes = std::filesystem::file_size(partial(), ec);
    r.energy_dt = dt_;
    r.energy_next_t = next_t_;
    r.energy_next_events = next_events_;
  }
  void flush() { out_.flush(); }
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
    // Without an end time, a row every 10,000 events or every 4 events a disc, whichever is
    // more: a row reads every disc (at N = 1e5, a row per 10,000 events cost a fifth of the
    // run's memory traffic, 250 instructions an event).
    next_events_ = e.counts().total + std::max<std::uint64_t>(10000, 4 * static_cast<std::uint64_t>(e.size()));
  }
  void close() {
    out_.close();
    std::error_code ec;
    std::filesystem::rename(partial(), path_, ec);
  }
  std::string partial() const { return path_.string() + ".partial"; }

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
    const auto p = engine.wrapped_position(i);  // periodic positions are unwrapped; frames show the box
    f.discs.push_back({Traits::to_double(p.x), Traits::to_double(p.y), Traits::to_double(v.x),
                       Traits::to_double(v.y), w, discs[i].r, Traits::to_double(engine.mass(i)), s.discs[i].colour});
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

/// Writes DIR/checkpoint atomically (DIR/checkpoint.tmp, fsync, rename, fsync of DIR):
/// a kill at any moment leaves the previous checkpoint or this one. "" on success.
template <class T>
std::string write_checkpoint(const std::string& dir, const kinetic::Engine<T>& engine, RunState& run,
                             EnergyLog& energy_log) {
  energy_log.sync(run);  // first: the checkpoint must never record rows that are not on disk
  ++run.checkpoints;
  kinetic::CheckpointContent c{number::NumberTraits<T>::name(), run.to_json().dump(1), {}};
  try {
    c.state = kinetic::save_engine_state(engine);
  } catch (const kinetic::CheckpointError& e) {
    return (std::filesystem::path(dir) / "checkpoint").string() + ": " + e.what();
  }
  return io::atomic_write(std::filesystem::path(dir) / "checkpoint", kinetic::encode_checkpoint(c));
}

template <class T>
Outcome simulate(const RunOptions& opt, const scene::Scene& s, RunState run, const Resume* resume) {
  using Traits = number::NumberTraits<T>;
  const auto t0 = std::chrono::steady_clock::now();
  kinetic::EngineConfig config = kinetic::engine_config(s);
  config.certified = is_certified_number(opt.number);
  kinetic::Engine<T> engine(config);
  // The pressure sums are not part of checkpoint format 1: a resumed run does not measure it.
  const std::string pressure_na = resume ? "the run was resumed from a checkpoint, which does not hold the pressure sums"
                                         : pressure_not_applicable(engine.model(), opt, engine.size());
  std::optional<measure::PressureMeter<T>> meter;
  if (pressure_na.empty()) {
    meter.emplace(opt.equilibrate, opt.until, kPressureBlocks, static_cast<std::uint32_t>(engine.size()), config.width,
                  config.height, measure::walls_of(engine));
    engine.set_impact_observer([&meter](const kinetic::ImpactRecord<T>& r) { meter->record(r); });
  }
  const kinetic::Ledger<T> ledger0 = engine.ledger();  // the initial state, also for a resumed run
  const double e0 = Traits::to_double(ledger0.total());
  std::optional<EnergyLog> energy_log_storage;
  if (resume) {
    // Everything that can refuse the checkpoint comes before the first write.
    kinetic::restore_engine_state(engine, resume->state);
    if (const std::string e = EnergyLog::resume_error(opt.out, run); !e.empty())
      throw kinetic::CheckpointError(e);
    energy_log_storage.emplace(opt.out, run);
    ++run.resumes;
  } else {
    energy_log_storage.emplace(opt.out, std::isfinite(opt.until) ? opt.until / 1000 : 0);
  }
  EnergyLog& energy_log = *energy_log_storage;
  if (!resume) energy_log.row(engine, ledger0);
  Progress progress(std::isfinite(opt.until) ? opt.until : 0, !opt.quiet);
  const auto t_start = std::chrono::steady_clock::now();
  const double wall_before = run.wall_seconds;
  if (!resume) run.setup_seconds = std::chrono::duration<double>(t_start - t0).count();
  const kinetic::EventObserver<T> observer = [&](const kinetic::Engine<T>& e, const kinetic::Event<T>&) {
    if ((e.counts().total & 1023) == 0) progress.update(Traits::to_double(e.now()), e.counts().total);
    if (energy_log.due(Traits::to_double(e.now()), e.counts().total)) energy_log.row(e, ledger0);
  };
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  };
  std::vector<std::string> snapshot_notes;
  std::string checkpoint_error;
  std::optional<kinetic::CheckpointContent> complete_checkpoint;
  int interrupted = 0;
  kinetic::StopReason stop = kinetic::StopReason::until_reached;
  if (opt.snapshots) {
    stop = run_with_snapshots(engine, opt, s, config, observer, snapshot_notes);
  } else {
    // engine.run in chunks of events, checking for signals and checkpoints in between:
    // the same steps in the same order as one engine.run(until, max_events) (run only
    // ends early when step finds nothing to do, and then it ends here too).
    const bool periodic = run.checkpoint_every >= 0;
    if (periodic && !resume) checkpoint_error = write_checkpoint(opt.out, engine, run, energy_log);
    double last_checkpoint = 0;
    std::uint64_t left = opt.max_events - std::min(opt.max_events, engine.counts().total);
    stop = kinetic::StopReason::max_events;
    while (left > 0 && checkpoint_error.empty()) {
      const std::uint64_t before = engine.counts().total;
      stop = engine.run(opt.until, std::min<std::uint64_t>(left, 256), observer);
      left -= engine.counts().total - before;
      if (stop != kinetic::StopReason::max_events) break;
      if (g_signal != 0) {
        interrupted = g_signal;
        break;
      }
      if (periodic && elapsed() - last_checkpoint >= run.checkpoint_every) {
        run.wall_seconds = wall_before + elapsed();
        checkpoint_error = write_checkpoint(opt.out, engine, run, energy_log);
        last_checkpoint = elapsed();
      }
    }
    run.wall_seconds = wall_before + elapsed();
    // The last checkpoint before the end, without the final energy row (a run resumed
    // from it writes that row itself): where an interrupted run continues, and where a
    // run killed while it writes its outputs redoes them.
    if (checkpoint_error.empty() && (interrupted || periodic))
      checkpoint_error = write_checkpoint(opt.out, engine, run, energy_log);
    if (!interrupted) energy_log.row(engine, ledger0);
    if (!interrupted && (periodic || resume) && checkpoint_error.empty()) {
      // The finished run's checkpoint, marked complete so that --resume refuses to run it
      // again; the command writes it after summary.json and final.svg.
      energy_log.sync(run);
      run.complete = true;
      ++run.checkpoints;
      complete_checkpoint = kinetic::CheckpointContent{Traits::name(), run.to_json().dump(1),
                                                       kinetic::save_engine_state(engine)};
    }
  }
  if (opt.snapshots) energy_log.row(engine, ledger0);
  if (interrupted || complete_checkpoint || !checkpoint_error.empty()) {
    // Stays energy.csv.partial: a resumed run continues it, or the command renames it
    // once the complete checkpoint is written.
    energy_log.flush();
  } else {
    energy_log.close();
  }
  const double wall = wall_before + elapsed();
  progress.finish();
  const double setup = run.setup_seconds;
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
  // A checkpoint that cannot be written stops the run (the user asked for them).
  j["stop_reason"] = interrupted                 ? "interrupted"
                     : !checkpoint_error.empty() ? "checkpoint_failed"
                                                 : stop_name(stop);
  j["complete"] = !interrupted && checkpoint_error.empty();
  if (interrupted) j["interrupted_by"] = interrupted == SIGINT ? "SIGINT" : "SIGTERM";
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
  // Every bit of the engine's final state (the checkpoint's engine state): equal for a
  // resumed run and the uninterrupted one.
  try {
    j["state_hash"] = hex64(kinetic::fnv1a64(kinetic::save_engine_state(engine)));
  } catch (const kinetic::CheckpointError&) {
  }
  if (run.checkpoints > 0 || resume)
    j["checkpoint"] = {{"file", (std::filesystem::path(opt.out) / "checkpoint").string()},
                       {"written", run.checkpoints},
                       {"resumes", run.resumes}};
  const geometry::FilterStats& fs = geometry::filter_stats();
  j["filter"] = {{"power_calls", fs.power_calls}, {"power_exact", fs.power_exact},
                 {"orient_calls", fs.orient_calls}, {"orient_exact", fs.orient_exact}};
  j["pressure"] = pressure_summary(meter ? &*meter : nullptr, engine, config, opt, pressure_na);
  if (config.certified) {
    const kinetic::CertifiedStats& cs = engine.certified_stats();
    j["certified"] = {{"filtered", cs.filtered}, {"exact_slots", cs.exact_slots}, {"close_calls", cs.close_calls},
                      {"exact_orders", cs.exact_orders}, {"known_ties", cs.known_ties},
                      {"tightened", cs.tightened}, {"uncertified_walls", cs.uncertified_walls},
                      {"exact_contact", cs.exact_contact}, {"exact_certificate", cs.exact_certificate},
                      {"exact_overlap", cs.exact_overlap}, {"exact_near_event", cs.exact_near_event},
                      {"exact_wall", cs.exact_wall}, {"still_hulls", cs.still_hulls}};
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
    const nlohmann::json& p = j["pressure"];
    auto num = [](const nlohmann::json& v) { return v.is_number() ? std::to_string(v.get<double>()) : "n/a"; };
    if (p.contains("not_applicable"))
      std::cout << "  pressure not measured: " << p["not_applicable"].get<std::string>() << "\n";
    else
      std::cout << "  pressure over " << p["measured_time"].get<double>() << " s after " << opt.equilibrate
                << " s: Z " << num(p["Z"]) << " +- " << num(p["Z_error"]) << " (virial)"
                << (p.contains("Z_wall") ? ", " + num(p["Z_wall"]) + " +- " + num(p["Z_wall_error"]) + " (walls)"
                                         : std::string())
                << "; Henderson " << num(p["henderson_Z"])
                << " at packing fraction " << num(p["packing_fraction"]) << "; mean free time "
                << num(p["mean_free_time"]) << " +- " << num(p["mean_free_time_error"]) << " s\n";
    if (!engine.error().empty()) std::cerr << "kinetri run: " << engine.error() << "\n";
  }
  if (interrupted && checkpoint_error.empty())
    std::cerr << "kinetri run: stopped by " << j["interrupted_by"].get<std::string>() << " after " << c.total
              << " events; continue with: kinetri run --resume " << opt.out << "\n";
  Outcome out{j,
              !checkpoint_error.empty() ? kExitBadInput
              : !engine.error().empty() ? kExitInvariant
              : interrupted             ? kExitInterrupted
                                        : kExitOk,
              {},
              {}};
  if (!checkpoint_error.empty()) {
    std::cerr << "kinetri run: checkpoint: " << checkpoint_error << "\n";
    out.summary["checkpoint_error"] = checkpoint_error;
  }
  final_picture(engine, s, out);
  out.notes = std::move(snapshot_notes);
  out.complete_checkpoint = std::move(complete_checkpoint);
  return out;
}

}  // namespace

void add_run(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run", "Simulate a scene; write DIR/summary.json and DIR/final.svg");
  auto* scene_arg = cmd->add_option("scene", opt->scene, "Scene file (JSON); not with --resume");
  // Unsigned options: CLI11 would wrap "-5" to 2^64 - 5; refuse a sign instead.
  const CLI::Validator unsigned_integer(
      [](std::string& s) { return s.find_first_not_of("0123456789") == std::string::npos && !s.empty()
                                      ? std::string() : "must be a non-negative integer (got '" + s + "')"; },
      "UINT");
  auto* until = cmd->add_option("--until", opt->until, "Simulated time to stop at, in seconds (default: no limit)");
  auto* max_events = cmd->add_option("--max-events", opt->max_events, "Stop after this many events")
                         ->check(unsigned_integer);
  auto* number = cmd->add_option("--number", opt->number, std::string("Number type: ") + kNumberNames);
  auto* seed = cmd->add_option("--seed", opt->seed, "Seed for the scene's generators (overrides the scene's)")
                   ->check(unsigned_integer);
  auto* out = cmd->add_option("--out", opt->out, "Output directory (default: out)");
  cmd->add_flag("--quiet", opt->quiet, "No progress bar and no summary on stdout");
  auto* snaps = cmd->add_option("--snapshots", opt->snapshots,
                                "Write K >= 2 snapshots evenly spaced over [0, until]: DIR/snapshots/frame-NNNNN.svg, "
                                "DIR/frames.jsonl, and DIR/animation.mp4 when ffmpeg is on PATH");
  cmd->add_flag("--snapshot-triangulation", opt->snapshot_triangulation,
                "Draw the triangulation's edges in the snapshots")->needs(snaps);
  cmd->add_option("--fps", opt->fps, "Frames per second of DIR/animation.mp4 (default 25)")->needs(snaps);
  auto* equilibrate = cmd->add_option("--equilibrate", opt->equilibrate,
                                      "Measure the pressure (summary.json: pressure) over [T, until] only (default 0)");
  cmd->add_option(
      "--checkpoint-every", opt->checkpoint_every,
      "Write DIR/checkpoint every SECONDS of wall time (and at the start and the end); SIGINT and "
      "SIGTERM always write one");
  auto* resume =
      cmd->add_option("--resume", opt->resume,
                      "Continue the run whose checkpoint is DIR/checkpoint (its scene and settings; "
                      "--number, --checkpoint-every and --quiet may be given)");
  cmd->callback([opt, until, scene_arg, max_events, number, seed, out, snaps, resume, equilibrate, &exit_code] {
    if (opt->checkpoint_every && !(std::isfinite(*opt->checkpoint_every) && *opt->checkpoint_every >= 0)) {
      std::cerr << "kinetri run: --checkpoint-every must be a finite number of seconds >= 0 (got "
                << *opt->checkpoint_every << ")\n";
      exit_code = kExitBadInput;
      return;
    }
    if (opt->checkpoint_every && opt->number == "certified") {
      std::cerr << "kinetri run: --checkpoint-every cannot be combined with --number certified yet (certified "
                   "mode's schedule state is not in the checkpoint format)\n";
      exit_code = kExitBadInput;
      return;
    }
    if (opt->checkpoint_every && opt->snapshots) {
      std::cerr
          << "kinetri run: --checkpoint-every cannot be combined with --snapshots yet (the snapshot series "
             "and its animation cannot be resumed)\n";
      exit_code = kExitBadInput;
      return;
    }
    // From here on SIGINT / SIGTERM only raise the flag (a snapshot run dies of them as
    // before): a signal during setup stops the run at its first check, with a checkpoint.
    std::optional<StopSignals> signals;
    if (!opt->snapshots) signals.emplace();
    std::optional<Resume> resumed;
    if (resume->count() > 0) {
      for (CLI::Option* o : {scene_arg, until, max_events, seed, out, snaps, equilibrate})
        if (o->count() > 0) {
          std::cerr << "kinetri run: --resume DIR takes the scene and the settings from DIR/checkpoint; "
                    << (o == scene_arg ? std::string("SCENE") : o->get_name())
                    << " cannot be given with it\n";
          exit_code = kExitBadInput;
          return;
        }
      const std::filesystem::path file = std::filesystem::path(opt->resume) / "checkpoint";
      auto refuse = [&](const std::string& why) {
        std::cerr << "kinetri run: " << file.string() << ": " << why << "\n";
        exit_code = kExitBadInput;
      };
      const std::optional<std::string> bytes = read_file(file);
      if (!bytes) return refuse(std::string("cannot read the checkpoint: ") + std::strerror(errno));
      try {
        const kinetic::CheckpointContent c = kinetic::decode_checkpoint(*bytes);
        resumed = Resume{RunState::from_json(c.header), c.state};
      } catch (const kinetic::CheckpointError& e) {
        return refuse(e.what());
      }
      const RunState& r = resumed->run;
      if (number->count() > 0 && opt->number != r.number)
        return refuse("a checkpoint of a " + r.number + " run; --number " + opt->number +
                      " cannot resume it");
      if (r.complete) return refuse("the run is complete (summary.json has its result); nothing to resume");
      const std::optional<std::string> scene_bytes = read_file(r.scene_file);
      if (!scene_bytes) return refuse("its scene file " + r.scene_file + " cannot be read");
      if (hex64(kinetic::fnv1a64(*scene_bytes)) != r.scene_hash)
        return refuse("its scene file " + r.scene_file + " has changed since the run started (FNV-1a " +
                      hex64(kinetic::fnv1a64(*scene_bytes)) + ", the checkpoint records " + r.scene_hash +
                      ")");
      opt->scene = r.scene;
      opt->until = r.until;
      opt->max_events = r.max_events;
      opt->number = r.number;
      opt->seed = r.seed;
      opt->out = opt->resume;
      if (opt->checkpoint_every) resumed->run.checkpoint_every = *opt->checkpoint_every;
    } else if (scene_arg->count() == 0) {
      std::cerr
          << "kinetri run: a scene is required: give a SCENE file to run, or --resume DIR to continue a "
             "checkpointed run\n";
      exit_code = kExitBadInput;
      return;
    }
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
    if (equilibrate->count() > 0 && !std::isfinite(opt->until)) {
      std::cerr << "kinetri run: --equilibrate needs --until (the pressure is measured over [equilibrate, until])\n";
      exit_code = kExitBadInput;
      return;
    }
    if (equilibrate->count() > 0 &&
        !(std::isfinite(opt->equilibrate) && opt->equilibrate >= 0 && opt->equilibrate < opt->until)) {
      std::cerr << "kinetri run: --equilibrate must be a finite time >= 0 in seconds and less than --until (got "
                << opt->equilibrate << ", until " << opt->until << ")\n";
      exit_code = kExitBadInput;
      return;
    }
    if (opt->snapshots && (opt->snapshots < 2 || !std::isfinite(opt->until) || !(opt->fps > 0))) {
      std::cerr << "kinetri run: --snapshots K needs K >= 2, --until T (they are spaced over [0, T]) and --fps > 0 "
                   "(got K = " << opt->snapshots << ", until " << opt->until << ", fps " << opt->fps << ")\n";
      exit_code = kExitBadInput;
      return;
    }
    auto scene = scene::read_scene(resumed ? resumed->run.scene_file : opt->scene, opt->seed);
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
    RunState run;
    if (resumed) {
      run = resumed->run;
    } else {
      const std::optional<std::string> scene_bytes = read_file(opt->scene);
      std::error_code ec;
      run.scene = opt->scene;
      run.scene_file = std::filesystem::absolute(opt->scene, ec).string();
      run.scene_hash = hex64(kinetic::fnv1a64(scene_bytes.value_or("")));
      run.seed = opt->seed;
      run.until = opt->until;
      run.max_events = opt->max_events;
      run.checkpoint_every = opt->checkpoint_every.value_or(-1);
      // As given: mpfr-100 runs at 101 bits (NumberTraits' name) and is resumed by setting
      // 100 again; the state's own type tag then checks that the precision is the same.
      run.number = opt->number;
    }
    std::optional<Outcome> outcome;
    try {
      outcome = with_number_type(opt->number, [&]<class T>() {
        return simulate<T>(*opt, scene.value(), run, resumed ? &*resumed : nullptr);
      });
    } catch (const kinetic::CheckpointError& e) {
      std::cerr << "kinetri run: " << (std::filesystem::path(opt->out) / "checkpoint").string() << ": "
                << e.what() << "\n";
      exit_code = kExitBadInput;
      return;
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
    if (outcome->complete_checkpoint) {
      const std::filesystem::path dir(opt->out);
      std::filesystem::rename(dir / "energy.csv.partial", dir / "energy.csv", ec);
      if (const std::string e =
              io::atomic_write(dir / "checkpoint", kinetic::encode_checkpoint(*outcome->complete_checkpoint));
          !e.empty()) {
        std::cerr << "kinetri run: checkpoint: " << e << "\n";
        exit_code = kExitBadInput;
        return;
      }
    }
    if (!opt->quiet) std::cout << "  wrote " << file.string() << " and " << svg << "\n";
    if (!opt->quiet)
      for (const std::string& n : outcome->notes) std::cout << "  " << n << "\n";
    exit_code = outcome->exit_code;
  });
}

}  // namespace kinetri::cli
