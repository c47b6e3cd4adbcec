// Cost of physics::first_wall_contact (a disc against a sinusoidally moving wall) per
// call, with the search's steps and evaluations (one sin and one cos each) per call, on
// three typical scenes: a disc falling onto a shaking floor, a disc resting on one (just
// after an impact: touching, receding), a disc flying sideways between shaking walls.
// 1024 pre-generated inputs per scene (fixed seed), shaking at 20-60 Hz with 0.5-2 mm.
// Also: the static quadratic (kinetic::wall_contact_time) and the closed-form early-out
// (no_wall_contact_before) as baselines, and the falling scene in the wider types.
//   build-x/bench/bench_walls --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "kinetri/physics/wall_roots.hpp"

namespace {

using kinetri::physics::WallGap;
using kinetri::physics::WallSearchStats;
namespace number = kinetri::number;

constexpr double kPi = 3.14159265358979323846;
constexpr double kG2 = 4.905;
constexpr std::size_t kCount = 1024;

enum class Scene { falling, resting, sideways };

std::vector<WallGap<double>> scene(Scene which) {
  std::mt19937_64 rng(4242 + static_cast<int>(which));
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<WallGap<double>> out;
  for (std::size_t i = 0; i < kCount; ++i) {
    const double a = 0.5e-3 + 1.5e-3 * u(rng), w = 2 * kPi * (20 + 40 * u(rng)), phase = 2 * kPi * u(rng);
    const double s = std::sin(phase), c = std::cos(phase);
    switch (which) {
      case Scene::falling:  // 2-20 cm above the floor's rest line, up to 0.5 m/s either way
        out.push_back({0.02 + 0.18 * u(rng), -0.5 + u(rng), -kG2, a, w, s, c});
        break;
      case Scene::resting:  // touching, leaving at 0-5 cm/s relative to the floor
        out.push_back({a * s, a * w * c + 0.05 * u(rng), -kG2, a, w, s, c});
        break;
      case Scene::sideways:  // 1-10 cm from a side wall, 0.05-1 m/s toward it or away
        out.push_back(
            {0.01 + 0.09 * u(rng), (u(rng) < 0.5 ? -1 : 1) * (0.05 + 0.95 * u(rng)), 0.0, a, w, s, c});
        break;
    }
  }
  return out;
}

template <class T>
WallGap<T> convert(const WallGap<double>& g) {
  return {T(g.c0), T(g.c1), T(g.c2), T(g.amplitude), T(g.omega), T(g.sin_phase), T(g.cos_phase)};
}

template <class T>
void run(benchmark::State& state, Scene which) {
  if constexpr (std::is_same_v<T, number::Mpfr>) number::set_mpfr_bits(256);
  std::vector<WallGap<T>> gaps;
  for (const auto& g : scene(which)) gaps.push_back(convert<T>(g));
  const T horizon = std::numeric_limits<T>::infinity();
  WallSearchStats stats;
  long contacts = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto r = kinetri::physics::first_wall_contact(gaps[i], horizon, stats);
    contacts += r.contact ? 1 : 0;
    benchmark::DoNotOptimize(r);
    i = (i + 1) % gaps.size();
  }
  const double calls = static_cast<double>(state.iterations());
  state.counters["steps"] = static_cast<double>(stats.steps) / calls;
  state.counters["evals"] = static_cast<double>(stats.evaluations) / calls;
  state.counters["contacts"] = static_cast<double>(contacts) / calls;
}

void BM_FallingOntoShakingFloor(benchmark::State& s) { run<double>(s, Scene::falling); }
void BM_RestingOnShakingFloor(benchmark::State& s) { run<double>(s, Scene::resting); }
void BM_SidewaysBetweenShakingWalls(benchmark::State& s) { run<double>(s, Scene::sideways); }
void BM_FallingLongDouble(benchmark::State& s) { run<long double>(s, Scene::falling); }
void BM_FallingFloat128(benchmark::State& s) { run<number::Float128>(s, Scene::falling); }
void BM_FallingMpfr256(benchmark::State& s) { run<number::Mpfr>(s, Scene::falling); }
BENCHMARK(BM_FallingOntoShakingFloor);
BENCHMARK(BM_RestingOnShakingFloor);
BENCHMARK(BM_SidewaysBetweenShakingWalls);
BENCHMARK(BM_FallingLongDouble);
BENCHMARK(BM_FallingFloat128);
BENCHMARK(BM_FallingMpfr256);

/// Baselines: the static wall (the engine's quadratic) and the early-out, on the falling scene.
void BM_StaticWallQuadratic(benchmark::State& state) {
  const auto gaps = scene(Scene::falling);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& g = gaps[i];
    benchmark::DoNotOptimize(kinetri::kinetic::wall_contact_time(g.c0, g.c1, g.c2));
    i = (i + 1) % gaps.size();
  }
}
void BM_NoContactBeforeEarlyOut(benchmark::State& state) {
  const auto gaps = scene(Scene::falling);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kinetri::physics::no_wall_contact_before(gaps[i]));
    i = (i + 1) % gaps.size();
  }
}
BENCHMARK(BM_StaticWallQuadratic);
BENCHMARK(BM_NoContactBeforeEarlyOut);

}  // namespace

BENCHMARK_MAIN();
