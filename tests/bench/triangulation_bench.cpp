// Construction times: our incremental and sweep builds against CGAL's range insertion
// (Epick), on random non-overlapping discs (diameters 10-20 mm at packing ~0.5, scaled).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "kinetri/triangulation/regular_triangulation.hpp"
#include "verify/cgal_oracle.hpp"

namespace {

using kinetri::geometry::Disc;

// Random discs on a jittered grid (non-overlapping by construction, fast to generate).
std::vector<Disc<double>> discs(std::size_t n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(double(n))));
  std::vector<Disc<double>> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = 0.25 + 0.25 * u(rng);  // cell 2 x 2, max radius 0.5
    out.push_back({2.0 * (i % side) + 1 + (1 - r) * (2 * u(rng) - 1),
                   2.0 * (i / side) + 1 + (1 - r) * (2 * u(rng) - 1), r});
  }
  return out;
}

void BM_incremental(benchmark::State& st) {
  const auto d = discs(st.range(0));
  kinetri::triangulation::StaticGeometry g(d);
  for (auto _ : st) {
    kinetri::triangulation::Tds tds;
    auto r = kinetri::triangulation::build_incremental(tds, g);
    benchmark::DoNotOptimize(r.flips);
  }
}
void BM_sweep(benchmark::State& st) {
  const auto d = discs(st.range(0));
  kinetri::triangulation::StaticGeometry g(d);
  for (auto _ : st) {
    kinetri::triangulation::Tds tds;
    auto r = kinetri::triangulation::build_sweep(tds, g);
    st.counters["flips"] = double(r.flips);
    benchmark::DoNotOptimize(r.flips);
  }
}
void BM_cgal_epick(benchmark::State& st) {
  const auto d = discs(st.range(0));
  for (auto _ : st) benchmark::DoNotOptimize(kinetri::verify::cgal_build_epick(d));
}

BENCHMARK(BM_incremental)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sweep)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_cgal_epick)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
