// Construction time of the regular triangulation of n random discs, n = 1e3 .. 1e6:
// kinetri's incremental insertion and seed-paper sweep (exact StaticGeometry) against
// CGAL's Regular_triangulation_2 with Epick and Epeck (range insertion, spatially
// sorted). Discs are uniform in the unit square with radii in [0.5, 1] * 0.25 / sqrt(n),
// placed by rejection so that none overlaps (the sweep requires no redundant disc).
// Before timing, each set is built once by both constructions and checked.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <sstream>
#include <vector>

#include "kinetri/geometry/filtered_predicates.hpp"
#include "kinetri/triangulation/regular_triangulation.hpp"
#include "kinetri/triangulation/static_geometry.hpp"
#include "verify/cgal_oracle.hpp"

namespace {

using D = kinetri::geometry::Disc<double>;
namespace tri = kinetri::triangulation;

std::vector<D> make_discs(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1), ru(0.5, 1.0);
  const double rmax = 0.25 / std::sqrt(double(n));
  const std::size_t cells = std::max<std::size_t>(1, std::size_t(1.0 / (2 * rmax)));
  std::vector<std::vector<std::uint32_t>> grid(cells * cells);
  auto cell = [&](double v) { return std::min(cells - 1, std::size_t(v * cells)); };
  std::vector<D> out;
  out.reserve(n);
  while (out.size() < n) {
    const D d{u(rng), u(rng), ru(rng) * rmax};
    const std::size_t cx = cell(d.x), cy = cell(d.y);
    bool free = true;
    for (std::size_t i = cx ? cx - 1 : 0; free && i <= std::min(cells - 1, cx + 1); ++i)
      for (std::size_t j = cy ? cy - 1 : 0; free && j <= std::min(cells - 1, cy + 1); ++j)
        for (std::uint32_t k : grid[i * cells + j]) {
          const double dx = d.x - out[k].x, dy = d.y - out[k].y, s = d.r + out[k].r;
          if (dx * dx + dy * dy <= s * s) { free = false; break; }
        }
    if (!free) continue;
    grid[cx * cells + cy].push_back(static_cast<std::uint32_t>(out.size()));
    out.push_back(d);
  }
  return out;
}

const std::vector<D>& discs(std::size_t n) {
  static std::map<std::size_t, std::vector<D>> cache;
  auto it = cache.find(n);
  if (it == cache.end()) it = cache.emplace(n, make_discs(n, 1000 + n)).first;
  return it->second;
}

/// Builds once with both constructions and checks the results before anything is timed.
void check(std::size_t n) {
  const auto& d = discs(n);
  const tri::StaticGeometry g(d);
  for (int method = 0; method < 2; ++method) {
    tri::Tds tds;
    const tri::BuildResult r = method == 0 ? tri::build_incremental(tds, g) : tri::build_sweep(tds, g);
    std::ostringstream why;
    const bool valid = r.ok && (n > 100000 || tri::is_valid(tds, g, &why));
    if (!valid || !r.hidden.empty()) {
      std::fprintf(stderr, "n = %zu: %s failed: ok %d error '%s' hidden %zu valid: %s\n", n,
                   method == 0 ? "build_incremental" : "build_sweep", r.ok, r.error.c_str(),
                   r.hidden.size(), why.str().c_str());
      std::exit(1);
    }
    std::printf("n = %zu: %s ok, %llu flips, %zu faces%s\n", n,
                method == 0 ? "build_incremental" : "build_sweep",
                static_cast<unsigned long long>(r.flips), tds.num_faces(),
                n > 100000 ? " (is_valid skipped above 1e5)" : ", is_valid");
  }
  const std::size_t cgal_vertices = kinetri::verify::cgal_build_epick(d);
  if (cgal_vertices != n) {
    std::fprintf(stderr, "n = %zu: CGAL kept %zu vertices\n", n, cgal_vertices);
    std::exit(1);
  }
}

void BM_incremental(benchmark::State& state) {
  const auto& d = discs(std::size_t(state.range(0)));
  const tri::StaticGeometry g(d);
  const auto before = kinetri::geometry::filter_stats();
  for (auto _ : state) {
    tri::Tds tds;
    auto r = tri::build_incremental(tds, g);
    benchmark::DoNotOptimize(r.flips);
  }
  const auto after = kinetri::geometry::filter_stats();
  state.counters["power_tests"] = benchmark::Counter(double(after.power_calls - before.power_calls) /
                                                     double(state.iterations()));
  state.counters["fallbacks"] = benchmark::Counter(double(after.power_exact - before.power_exact +
                                                          after.orient_exact - before.orient_exact) /
                                                   double(state.iterations()));
}

void BM_sweep(benchmark::State& state) {
  const auto& d = discs(std::size_t(state.range(0)));
  const tri::StaticGeometry g(d);
  for (auto _ : state) {
    tri::Tds tds;
    auto r = tri::build_sweep(tds, g);
    benchmark::DoNotOptimize(r.flips);
  }
}

void BM_cgal_epick(benchmark::State& state) {
  const auto& d = discs(std::size_t(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(kinetri::verify::cgal_build_epick(d));
}

void BM_cgal_epeck(benchmark::State& state) {
  const auto& d = discs(std::size_t(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(kinetri::verify::cgal_build_epeck(d));
}

#define SIZES ->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)
BENCHMARK(BM_incremental) SIZES;
BENCHMARK(BM_sweep) SIZES;
BENCHMARK(BM_cgal_epick) SIZES;
BENCHMARK(BM_cgal_epeck) SIZES;

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (!std::getenv("KINETRI_BENCH_NO_CHECK"))
    for (std::size_t n : {1000, 10000, 100000, 1000000}) check(n);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
