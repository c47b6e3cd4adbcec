// Predicate cost: the power test and orient2d in plain double, filtered (semi-static
// bound + exact fallback), exact (GMP rationals) and CGAL Epick, on random and on
// degenerate input. Inputs are pre-generated; each iteration evaluates one predicate.
// Before timing, every CGAL answer is checked against ours (radii have <= 26 significant
// bits, so CGAL's double weights r^2 are exact and both compute the same exact sign).
#include <benchmark/benchmark.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "kinetri/geometry/filtered_predicates.hpp"
#include "kinetri/geometry/predicates.hpp"

namespace {

using kinetri::Sign;
using kinetri::geometry::Disc;
using D = Disc<double>;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Wp = K::Weighted_point_2;

constexpr std::size_t kCount = 1 << 12;  // quadruples per input set (about 400 KB)

struct InputSet {
  std::vector<D> discs;  // 4 per quadruple
  std::vector<Wp> cgal;
};

Wp to_cgal(const D& d) { return Wp(K::Point_2(d.x, d.y), d.r * d.r); }

InputSet finish(std::vector<D> discs) {
  InputSet s;
  s.discs = std::move(discs);
  for (const D& d : s.discs) s.cgal.push_back(to_cgal(d));
  return s;
}

/// Centres uniform in the unit square, radii up to 0.01 with 26-bit mantissas.
const InputSet& random_input() {
  static const InputSet set = [] {
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> u(0, 1);
    std::uniform_int_distribution<int> m(0, (1 << 26) - 1);
    std::vector<D> d;
    for (std::size_t i = 0; i < 4 * kCount; ++i) d.push_back({u(rng), u(rng), std::ldexp(m(rng), -33)});
    return finish(std::move(d));
  }();
  return set;
}

/// Co-power-circular quadruples (rectangles of an integer grid, shifted) and the same
/// with one centre moved by a few ulps: every answer is zero or nearly so.
const InputSet& degenerate_input() {
  static const InputSet set = [] {
    std::mt19937_64 rng(777);
    std::uniform_int_distribution<int> c(0, 1000), side(1, 50), nudge(-4, 4);
    std::vector<D> d;
    for (std::size_t i = 0; i < kCount; ++i) {
      const double x0 = c(rng) / 1024.0 + 0.25, y0 = c(rng) / 1024.0 + 0.125;
      const double w = side(rng) / 1024.0, h = side(rng) / 1024.0, r = side(rng) / 4096.0;
      D q[4] = {{x0, y0, r}, {x0 + w, y0, r}, {x0 + w, y0 + h, r}, {x0, y0 + h, r}};
      if (i % 2) {
        for (int k = nudge(rng); k != 0; k += k > 0 ? -1 : 1) q[3].x = std::nextafter(q[3].x, k > 0 ? 2.0 : -2.0);
      }
      d.insert(d.end(), q, q + 4);
    }
    return finish(std::move(d));
  }();
  return set;
}

int to_int(CGAL::Oriented_side s) { return static_cast<int>(s); }

/// Refuses to time anything if CGAL and kinetri disagree on a single input.
void check_against_cgal(const InputSet& s, const char* name) {
  const auto power = K().power_side_of_oriented_power_circle_2_object();
  const auto orient = K().orientation_2_object();
  std::size_t zeros = 0;
  for (std::size_t i = 0; i < kCount; ++i) {
    const D* d = &s.discs[4 * i];
    const Wp* w = &s.cgal[4 * i];
    const int ours = kinetri::to_int(kinetri::geometry::power_test_filtered(d[0], d[1], d[2], d[3]));
    const int exact = kinetri::to_int(kinetri::geometry::power_test_exact(d[0], d[1], d[2], d[3]));
    const int theirs = to_int(power(w[0], w[1], w[2], w[3]));
    const int o_ours = kinetri::to_int(kinetri::geometry::orient2d_filtered(d[0], d[1], d[2]));
    const int o_theirs = static_cast<int>(orient(w[0].point(), w[1].point(), w[2].point()));
    zeros += ours == 0;
    if (ours != theirs || ours != exact || o_ours != o_theirs) {
      std::fprintf(stderr, "%s input %zu: kinetri %d exact %d CGAL %d; orient %d vs %d\n", name, i,
                   ours, exact, theirs, o_ours, o_theirs);
      std::exit(1);
    }
  }
  std::printf("%s: %zu quadruples agree with CGAL Epick (%zu exact zeros)\n", name, kCount, zeros);
}

template <class F>
void run(benchmark::State& state, const InputSet& s, F f) {
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f(&s.discs[4 * i], &s.cgal[4 * i]));
    i = (i + 1) & (kCount - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

auto plain = [](const D* d, const Wp*) { return kinetri::geometry::power_test(d[0], d[1], d[2], d[3]); };
auto filtered = [](const D* d, const Wp*) {
  return kinetri::geometry::power_test_filtered(d[0], d[1], d[2], d[3]);
};
auto inline_filter = [](const D* d, const Wp*) {
  // What an inline fast path in filtered_predicates.hpp would cost (no call, no counter).
  const auto f = kinetri::geometry::power_test_semi_static(d[0], d[1], d[2], d[3]);
  if (f.decided) [[likely]]
    return std::signbit(f.value) ? Sign::negative : Sign::positive;
  return kinetri::geometry::power_test_exact(d[0], d[1], d[2], d[3]);
};
auto exact = [](const D* d, const Wp*) { return kinetri::geometry::power_test_exact(d[0], d[1], d[2], d[3]); };
auto cgal = [](const D*, const Wp* w) {
  return K().power_side_of_oriented_power_circle_2_object()(w[0], w[1], w[2], w[3]);
};
auto o_plain = [](const D* d, const Wp*) { return kinetri::geometry::orient2d(d[0], d[1], d[2]); };
auto o_filtered = [](const D* d, const Wp*) { return kinetri::geometry::orient2d_filtered(d[0], d[1], d[2]); };
auto o_cgal = [](const D*, const Wp* w) {
  return K().orientation_2_object()(w[0].point(), w[1].point(), w[2].point());
};

void BM_power_plain(benchmark::State& s) { run(s, random_input(), plain); }
void BM_power_filtered(benchmark::State& s) { run(s, random_input(), filtered); }
void BM_power_inline_filter(benchmark::State& s) { run(s, random_input(), inline_filter); }
void BM_power_exact(benchmark::State& s) { run(s, random_input(), exact); }
void BM_power_cgal_epick(benchmark::State& s) { run(s, random_input(), cgal); }
void BM_orient_plain(benchmark::State& s) { run(s, random_input(), o_plain); }
void BM_orient_filtered(benchmark::State& s) { run(s, random_input(), o_filtered); }
void BM_orient_cgal_epick(benchmark::State& s) { run(s, random_input(), o_cgal); }
void BM_power_plain_degenerate(benchmark::State& s) { run(s, degenerate_input(), plain); }
void BM_power_filtered_degenerate(benchmark::State& s) { run(s, degenerate_input(), filtered); }
void BM_power_exact_degenerate(benchmark::State& s) { run(s, degenerate_input(), exact); }
void BM_power_cgal_epick_degenerate(benchmark::State& s) { run(s, degenerate_input(), cgal); }

BENCHMARK(BM_power_plain);
BENCHMARK(BM_power_filtered);
BENCHMARK(BM_power_inline_filter);
BENCHMARK(BM_power_exact);
BENCHMARK(BM_power_cgal_epick);
BENCHMARK(BM_orient_plain);
BENCHMARK(BM_orient_filtered);
BENCHMARK(BM_orient_cgal_epick);
BENCHMARK(BM_power_plain_degenerate);
BENCHMARK(BM_power_filtered_degenerate);
BENCHMARK(BM_power_exact_degenerate);
BENCHMARK(BM_power_cgal_epick_degenerate);

}  // namespace

int main(int argc, char** argv) {
  check_against_cgal(random_input(), "random");
  check_against_cgal(degenerate_input(), "degenerate");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
