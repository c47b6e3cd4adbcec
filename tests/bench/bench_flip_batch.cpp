// The flip kernel (kinetic/flip_batch.hpp) per batch of n edges, n = 1..20: the AVX2 kernel
// (four edges a group) against the AVX-512 one (flip_batch_avx512.cpp, eight a group) with
// three splits of a batch: eight lanes while at least 1 (all groups of eight, the last one
// padded), 5 (the engine's: a tail of one to four edges is one AVX2 group) or 8 (only full
// groups of eight, the rest AVX2) edges are left. The inputs are records of discs near each
// other, as at a collision (the engine's batches are ~18 edges at a collision, ~4 at a flip),
// random otherwise; all fit in L1, as the engine's few touched discs do.
// Run: build/bench/bench_flip_batch --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "kinetri/kinetic/flip_batch.hpp"

namespace {

using namespace kinetri::kinetic;

#ifdef KINETRI_POWER_AVX2

struct Batch {
  std::vector<FreeDisc<double>> discs;
  std::vector<const FreeDisc<double>*> edges;
  std::vector<double> out;
  double now = 1.0;
  Vec2<double> g{0, 0};
};

/// 64 batches of n edges (cycled through, so the branches do not repeat one input).
std::vector<Batch> make_batches(std::size_t n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> pick(0, 15);
  std::vector<Batch> out(64);
  for (Batch& b : out) {
    b.discs.resize(16);
    for (auto& d : b.discs) {
      d.motion = {0.5 + 0.05 * unit(rng), 0.5 + 0.05 * unit(rng), unit(rng), unit(rng), b.now - 0.01 * std::fabs(unit(rng))};
      d.r = 0.01 * (1.5 + 0.5 * unit(rng));
    }
    b.edges.resize(4 * n);
    for (auto& e : b.edges) e = &b.discs[static_cast<std::size_t>(pick(rng))];
    b.out.resize(detail::flip_batch_size(n));
  }
  return out;
}

void BM_flip_avx2(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  std::vector<Batch> batches = make_batches(n);
  std::size_t k = 0;
  for (auto _ : state) {
    Batch& b = batches[k++ & 63];
    detail::flip_bounds_avx2(b.edges.data(), n, b.now, b.g, b.out.data());
    benchmark::DoNotOptimize(b.out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}

void BM_flip_avx512(benchmark::State& state) {
  if (!detail::have_avx512()) {
    state.SkipWithError("this CPU has no AVX-512 F/DQ/VL");
    return;
  }
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const std::size_t eight_from = static_cast<std::size_t>(state.range(1));
  std::vector<Batch> batches = make_batches(n);
  std::size_t k = 0;
  for (auto _ : state) {
    Batch& b = batches[k++ & 63];
    detail::flip_bounds_avx512(b.edges.data(), n, b.now, b.g, b.out.data(), eight_from);
    benchmark::DoNotOptimize(b.out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}

BENCHMARK(BM_flip_avx2)->DenseRange(1, 20);
BENCHMARK(BM_flip_avx512)->ArgsProduct({benchmark::CreateDenseRange(1, 20, 1), {1, 5, 8}});

#endif

}  // namespace

BENCHMARK_MAIN();
