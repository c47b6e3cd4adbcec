// Throughput of the kinetic engine (Engine<double>) on elastic hard-disc gases in a static
// box, no gravity, packing fraction 0.5: N = 1024, 1e4, 1e5, monodisperse and polydisperse
// (radii in [5, 10] mm). Scenes come from the scene library's gas generator through
// parse_scene, so N = 1024 monodisperse is exactly data/scenes/gas-1024.json. The
// generator starts near a lattice, so each engine first runs a warm-up that melts the
// gas; then measured stretches are timed back to back and medians are reported. The
// comparison "rebuild the triangulation with CGAL at every event" times
// verify::cgal_build_epick on the positions at the end of the run.
// A plain main() (not Google Benchmark): the figures form one table with ratios between
// rows, which is clearer printed directly. Usage: bench_engine [--quick] [--reps K] [--n N] [--kind mono|poly]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "kinetri/kinetic/engine.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/scene/reader.hpp"
#include "verify/cgal_oracle.hpp"

namespace {

namespace kin = kinetri::kinetic;
namespace scn = kinetri::scene;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// CPU seconds of this process. The machine's two cores are shared, so wall time also
/// counts time spent waiting for a core; CPU time shows what the engine itself costs.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Times {
  double wall, cpu;
};

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

enum class Kind { mono, poly };
const char* kind_name(Kind k) { return k == Kind::mono ? "mono" : "poly"; }

/// The gas-1024.json recipe at other sizes. Monodisperse: the box grows as sqrt(N / 1024)
/// so that the discs keep gas-1024's radius (sqrt(0.5 / (1024 pi)) m, about 12.5 mm) and
/// its mean free time. Polydisperse: radii drawn uniformly in [5, 10] mm and a square box
/// whose side gives packing fraction 0.5 for the expected sum of pi r^2; the generator
/// then rescales all radii by one common factor (close to 1) to hit 0.5 exactly.
std::string scene_json(std::uint64_t n, Kind kind) {
  const double fn = static_cast<double>(n);
  char buf[512];
  if (kind == Kind::mono) {
    const double side = std::sqrt(fn / 1024.0);
    std::snprintf(buf, sizeof buf,
                  R"({"kinetri_scene": 1, "name": "gas-mono-%llu", "box": {"width": %.17g, "height": %.17g},
  "restitution": 1.0, "generators": [{"type": "gas", "count": %llu, "packing_fraction": 0.5,
  "speed": 1.0, "seed": 1}]})",
                  static_cast<unsigned long long>(n), side, side, static_cast<unsigned long long>(n));
  } else {
    const double a = 0.005, b = 0.010;
    const double mean_r2 = (a * a + a * b + b * b) / 3;  // E[r^2] for r uniform in [a, b]
    const double side = std::sqrt(fn * std::numbers::pi * mean_r2 / 0.5);
    std::snprintf(buf, sizeof buf,
                  R"({"kinetri_scene": 1, "name": "gas-poly-%llu", "box": {"width": %.17g, "height": %.17g},
  "restitution": 1.0, "generators": [{"type": "gas", "count": %llu, "packing_fraction": 0.5,
  "radius": [%.17g, %.17g], "speed": 1.0, "seed": 1}]})",
                  static_cast<unsigned long long>(n), side, side, static_cast<unsigned long long>(n), a, b);
  }
  return buf;
}

struct Plan {
  std::uint64_t n;
  Kind kind;
  double warmup_per_disc, measure_per_disc;
  int reps;
  int cgal_reps;
};

struct Row {
  Plan plan;
  double rmin = 0, rmax = 0, phi = 0;
  double setup_s = 0, warmup_s = 0;
  double coll_per_s = 0, events_per_s = 0;  // medians over the measured stretches
  double cpu_coll_per_s = 0, cpu_events_per_s = 0;  // the same per CPU second
  double spread = 0;                        // (max - min) / median of events/s
  kin::EventCounts d;                       // summed over the measured stretches
  std::uint64_t rechecks = 0;
  double cgal_s = 0, cgal_cpu_s = 0;  // median CGAL Epick rebuild of the final positions
  double energy_drift = 0, max_overlap = 0;
  std::string error;
};

kin::EventCounts minus(const kin::EventCounts& a, const kin::EventCounts& b) {
  return {a.total - b.total, a.flip - b.flip, a.hull - b.hull, a.disc_disc - b.disc_disc,
          a.disc_wall - b.disc_wall};
}

/// One timed stretch. Not inlined so that a profile can be limited to it:
/// valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*measured_stretch*'
[[gnu::noinline]] Times measured_stretch(kin::Engine<double>& engine, std::uint64_t events) {
  const double c0 = cpu_seconds();
  const auto t0 = Clock::now();
  engine.run(std::numeric_limits<double>::infinity(), events);
  return {seconds_since(t0), cpu_seconds() - c0};
}

Row run_plan(const Plan& p) {
  Row row;
  row.plan = p;
  const std::string text = scene_json(p.n, p.kind);
  const auto t_setup = Clock::now();
  auto scene = scn::parse_scene(text, std::string("gas-") + kind_name(p.kind) + "-" + std::to_string(p.n));
  if (!scene) {
    row.error = scene.error().format();
    return row;
  }
  const scn::Scene& s = scene.value();
  row.rmin = std::numeric_limits<double>::infinity();
  double area = 0;
  for (const auto& d : s.discs) {
    row.rmin = std::min(row.rmin, d.r);
    row.rmax = std::max(row.rmax, d.r);
    area += std::numbers::pi * d.r * d.r;
  }
  row.phi = area / (s.width * s.height);
  kin::Engine<double> engine(kin::engine_config(s));
  row.setup_s = seconds_since(t_setup);
  const double inf = std::numeric_limits<double>::infinity();
  const double fn = static_cast<double>(p.n);
  const double e0 = engine.energy();

  const auto t_warm = Clock::now();
  engine.run(inf, static_cast<std::uint64_t>(p.warmup_per_disc * fn));
  row.warmup_s = seconds_since(t_warm);

  std::vector<double> coll, evs, cpu_coll, cpu_evs;
  const kin::EventCounts c0 = engine.counts();
  const std::uint64_t r0 = engine.rechecks();
  for (int k = 0; k < p.reps && engine.error().empty(); ++k) {
    const kin::EventCounts before = engine.counts();
    const Times dt = measured_stretch(engine, static_cast<std::uint64_t>(p.measure_per_disc * fn));
    const kin::EventCounts d = minus(engine.counts(), before);
    coll.push_back(static_cast<double>(d.disc_disc) / dt.wall);
    evs.push_back(static_cast<double>(d.total) / dt.wall);
    cpu_coll.push_back(static_cast<double>(d.disc_disc) / dt.cpu);
    cpu_evs.push_back(static_cast<double>(d.total) / dt.cpu);
  }
  row.d = minus(engine.counts(), c0);
  row.rechecks = engine.rechecks() - r0;
  row.coll_per_s = median(coll);
  row.events_per_s = median(evs);
  row.cpu_coll_per_s = median(cpu_coll);
  row.cpu_events_per_s = median(cpu_evs);
  if (!evs.empty()) row.spread = (*std::max_element(evs.begin(), evs.end()) - *std::min_element(evs.begin(), evs.end())) / row.events_per_s;
  row.error = engine.error();
  row.energy_drift = std::fabs(engine.energy() - e0) / e0;
  row.max_overlap = engine.max_overlap();

  // The alternative the kinetic structure replaces: a fresh CGAL build at every event.
  const auto discs = engine.discs_as_double();
  std::vector<double> cg, cg_cpu;
  for (int k = 0; k < p.cgal_reps; ++k) {
    const double c0 = cpu_seconds();
    const auto t0 = Clock::now();
    const std::size_t v = kinetri::verify::cgal_build_epick(discs);
    cg.push_back(seconds_since(t0));
    cg_cpu.push_back(cpu_seconds() - c0);
    if (v != discs.size()) row.error += " CGAL kept " + std::to_string(v) + " of " + std::to_string(discs.size()) + " vertices;";
  }
  row.cgal_s = median(cg);
  row.cgal_cpu_s = median(cg_cpu);
  return row;
}

double per_coll(std::uint64_t x, const kin::EventCounts& d) {
  return d.disc_disc ? static_cast<double>(x) / static_cast<double>(d.disc_disc) : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  int reps_small = 5, reps_big = 3;
  std::uint64_t only_n = 0;
  std::string only_kind;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) {
      quick = true;
    } else if (!std::strcmp(argv[i], "--reps") && i + 1 < argc) {
      reps_small = reps_big = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--n") && i + 1 < argc) {
      only_n = std::strtoull(argv[++i], nullptr, 10);
    } else if (!std::strcmp(argv[i], "--kind") && i + 1 < argc) {
      only_kind = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--quick] [--reps K] [--n N] [--kind mono|poly]\n", argv[0]);
      return 2;
    }
  }
  // Warm-up (events a disc) melts the lattice start: 20 events, about 13 collisions a
  // disc; 10 at 1e5. Measured stretches: 50, 30 and 5 events a disc, shorter for larger N
  // to keep the whole program around three minutes on two shared cores.
  std::vector<Plan> plans;
  for (Kind kind : {Kind::mono, Kind::poly}) {
    if (quick) {
      plans.push_back({1024, kind, 5, 10, 3, 3});
      plans.push_back({10000, kind, 5, 5, 1, 1});
      plans.push_back({100000, kind, 2, 1, 1, 1});
    } else {
      plans.push_back({1024, kind, 20, 50, reps_small, 9});
      plans.push_back({10000, kind, 20, 30, reps_big, 5});
      plans.push_back({100000, kind, 10, 5, reps_big, 3});
    }
  }

  std::printf("kinetri bench_engine%s: Engine<double>, elastic gas, static box, no gravity, packing fraction 0.5\n",
              quick ? " --quick" : "");
  std::fflush(stdout);
  std::vector<Row> rows;
  int status = 0;
  for (const Plan& p : plans) {
    if ((only_n && p.n != only_n) || (!only_kind.empty() && only_kind != kind_name(p.kind))) continue;
    std::fprintf(stderr, "  running N=%llu %s ...\n", static_cast<unsigned long long>(p.n), kind_name(p.kind));
    rows.push_back(run_plan(p));
    if (!rows.back().error.empty()) {
      std::fprintf(stderr, "N=%llu %s: %s\n", static_cast<unsigned long long>(p.n), kind_name(p.kind),
                   rows.back().error.c_str());
      status = 1;
    }
  }

  std::printf("\n%7s %4s %10s %10s %5s %10s %10s %6s %6s %6s %6s %7s %9s %8s\n", "N", "kind", "coll/s",
              "events/s", "+-%", "cpu coll/s", "cpu ev/s", "flip/c", "hull/c", "wall/c", "ev/c", "rchk/ev",
              "CGAL ms", "CGAL/ev");
  for (const Row& r : rows) {
    std::printf("%7llu %4s %10.0f %10.0f %5.1f %10.0f %10.0f %6.3f %6.3f %6.3f %6.3f %7.3f %9.3f %8.0f\n",
                static_cast<unsigned long long>(r.plan.n), kind_name(r.plan.kind), r.coll_per_s, r.events_per_s,
                100 * r.spread / 2, r.cpu_coll_per_s, r.cpu_events_per_s, per_coll(r.d.flip, r.d),
                per_coll(r.d.hull, r.d), per_coll(r.d.disc_wall, r.d), per_coll(r.d.total, r.d),
                r.d.total ? static_cast<double>(r.rechecks) / static_cast<double>(r.d.total) : 0.0,
                1e3 * r.cgal_s, r.cgal_cpu_s * r.cpu_events_per_s);
  }
  std::printf("\n%7s %4s %6s %6s %7s %9s %9s %9s %12s %11s\n", "N", "kind", "rmin", "rmax", "phi", "setup s",
              "warmup s", "measured", "energy drift", "max overlap");
  for (const Row& r : rows)
    std::printf("%7llu %4s %6.2f %6.2f %7.4f %9.3f %9.3f %9llu %12.2e %11.2e\n",
                static_cast<unsigned long long>(r.plan.n), kind_name(r.plan.kind), 1e3 * r.rmin, 1e3 * r.rmax, r.phi,
                r.setup_s, r.warmup_s, static_cast<unsigned long long>(r.d.total), r.energy_drift, r.max_overlap);

  std::printf("\nScaling, events/s at N=1e5 over events/s at N=1024 (target >= 0.6):\n");
  for (Kind kind : {Kind::mono, Kind::poly}) {
    const Row *small = nullptr, *big = nullptr;
    for (const Row& r : rows) {
      if (r.plan.kind != kind) continue;
      if (r.plan.n == 1024) small = &r;
      if (r.plan.n == 100000) big = &r;
    }
    if (small && big)
      std::printf("  %s: %.3f %s (per CPU second: %.3f)\n", kind_name(kind), big->events_per_s / small->events_per_s,
                  big->events_per_s / small->events_per_s >= 0.6 ? "(meets 0.6)" : "(below 0.6)",
                  big->cpu_events_per_s / small->cpu_events_per_s);
  }
  for (const Row& r : rows)
    if (r.plan.n == 1024 && r.plan.kind == Kind::mono)
      std::printf("\nN=1024 mono (data/scenes/gas-1024.json): %.0f collisions/s (%.0f per CPU second); target "
                  "430000 %s; DynamO about 216000 (ratio %.2f)\n",
                  r.coll_per_s, r.cpu_coll_per_s, r.coll_per_s >= 430000 ? "met" : "not met", r.coll_per_s / 216000.0);
  std::printf(
      "\nColumns: coll/s = disc-disc collisions per wall second and events/s (medians over the measured\n"
      "stretches); +-%% = half the (max - min) spread of events/s in %% of the median; cpu coll/s, cpu ev/s =\n"
      "the same per CPU second of this process (insensitive to waiting for a shared core); flip/c, hull/c,\n"
      "wall/c, ev/c = flip, hull, disc-wall and all events per disc-disc collision; rchk/ev = the\n"
      "engine's rechecks() (flip certificates revisited when their cheap bound ran out; not events) per event; CGAL ms =\n"
      "median wall time of a CGAL Epick build of the final positions; CGAL/ev = its CPU time over the\n"
      "engine's CPU time per event (the cost ratio of rebuilding at every event). rmin, rmax in mm.\n");
  return status;
}
