// The fallback counters: every exact fallback is counted, degenerate input falls back,
// random input almost never does (the rate is printed).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <thread>

#include "geometry/predicate_support.hpp"

namespace kinetri::geometry {
namespace {

using namespace test_support;

TEST(FilterStats, DegenerateInputFallsBack) {
  const FilterStats before = filter_stats();
  // Cocircular (a unit square), collinear (three points on a line).
  const D a{0, 0, 0}, b{1, 0, 0}, c{1, 1, 0}, d{0, 1, 0};
  EXPECT_EQ(power_test_filtered(a, b, c, d), Sign::zero);
  EXPECT_EQ(orient2d_filtered(a, c, D{2, 2, 0}), Sign::zero);
  const FilterStats after = filter_stats();
  EXPECT_EQ(after.power_calls - before.power_calls, 1u);
  EXPECT_EQ(after.power_exact - before.power_exact, 1u);
  EXPECT_EQ(after.orient_calls - before.orient_calls, 1u);
  EXPECT_EQ(after.orient_exact - before.orient_exact, 1u);
}

TEST(FilterStats, RandomInputRarelyFallsBack) {
  std::mt19937_64 rng(99);
  for (double scale : {1e-6, 1.0, 1e6, 0.0}) {
    const FilterStats before = filter_stats();
    const int n = 100000;
    int second_stage = 0;  // calls the cheap chat^2 bound alone could not decide
    for (int i = 0; i < n; ++i) {
      const D p = random_disc(rng, scale), q = random_disc(rng, scale), r = random_disc(rng, scale),
              s = random_disc(rng, scale);
      (void)power_test_filtered(p, q, r, s);
      (void)orient2d_filtered(p, q, r);
      second_stage += !power_test_semi_static_chat2(p, q, r, s).decided;
    }
    const FilterStats after = filter_stats();
    const double power_rate = double(after.power_exact - before.power_exact) / n;
    const double orient_rate = double(after.orient_exact - before.orient_exact) / n;
    std::printf("[filter] scale %g: power fallback rate %.2e (chat^2 stage undecided %.2e), "
                "orient fallback rate %.2e (n = %d)\n",
                scale, power_rate, double(second_stage) / n, orient_rate, n);
    EXPECT_EQ(after.power_calls - before.power_calls, std::uint64_t(n));
    if (scale > 0) {
      EXPECT_LT(power_rate, 1e-3);
      EXPECT_LT(orient_rate, 1e-3);
    } else {
      // Mixed scales (x of one disc 1e6, y of another 1e-6, ...): the semi-static bound
      // uses the largest |x|, |y| and x^2 + y^2 + |w| over all rows, which overestimates
      // the error of such lopsided determinants; a few tenths of a percent fall back.
      EXPECT_LT(power_rate, 2e-2);
      EXPECT_LT(orient_rate, 2e-2);
    }
  }
}

/// Fallback rates on the quadruples a kinetic engine tests: one cell of a jittered square
/// lattice of equal-ish discs (a dense gas: nearly cocircular), and thin quadrilaterals
/// (four discs in a strip of the given aspect ratio). Prints the exact-fallback rate and
/// how often the cheap chat^2 stage alone was undecided.
TEST(FilterStats, EngineLikeInputs) {
  const int n = 100000;
  auto measure = [&](const char* name, double param, auto make) {
    std::mt19937_64 rng(7);
    const FilterStats before = filter_stats();
    int second_stage = 0;
    for (int i = 0; i < n; ++i) {
      const std::array<D, 4> d = make(rng, i);
      (void)power_test_filtered(d[0], d[1], d[2], d[3]);
      second_stage += !power_test_semi_static_chat2(d[0], d[1], d[2], d[3]).decided;
    }
    const double rate = double(filter_stats().power_exact - before.power_exact) / n;
    std::printf("[filter] %s %g: power fallback rate %.2e (chat^2 stage undecided %.2e, n = %d)\n",
                name, param, rate, double(second_stage) / n, n);
    return rate;
  };
  const double h = 1.0 / 32;  // lattice spacing / strip length
  for (double jitter : {1e-2, 1e-6, 1e-10, 1e-12}) {
    const double rate = measure("dense gas cell, jitter (in spacings)", jitter, [&](std::mt19937_64& rng, int i) {
      std::uniform_real_distribution<double> u(-1, 1);
      const int gx = std::uniform_int_distribution<int>(0, 30)(rng), gy = std::uniform_int_distribution<int>(0, 30)(rng);
      auto disc = [&](int dx, int dy) {
        return D{(gx + dx) * h + jitter * h * u(rng), (gy + dy) * h + jitter * h * u(rng),
                 0.45 * h * (1 + 0.1 * jitter * u(rng))};
      };
      const std::array<D, 4> c{disc(0, 0), disc(1, 0), disc(1, 1), disc(0, 1)};
      const int k = i & 3;  // each corner in turn plays s
      return std::array<D, 4>{c[(k + 1) & 3], c[(k + 2) & 3], c[(k + 3) & 3], c[k]};
    });
    if (jitter >= 1e-6) {
      EXPECT_LT(rate, 1e-3);
    }
  }
  for (double aspect : {1e-3, 1e-6}) {
    const double rate = measure("thin quadrilateral, aspect", aspect, [&](std::mt19937_64& rng, int) {
      std::uniform_real_distribution<double> u(0, 1);
      const double x0 = u(rng), y0 = u(rng), angle = 6.283185307179586 * u(rng);
      const double c = std::cos(angle), s = std::sin(angle);
      std::array<D, 4> d{};
      for (D& e : d) {
        const double a = h * u(rng), b = aspect * h * u(rng);
        e = {x0 + c * a - s * b, y0 + s * a + c * b, 0.045 * h * u(rng)};
      }
      return d;
    });
    EXPECT_LT(rate, 1e-3);
  }
}

TEST(FilterStats, CountersArePerThread) {
  filter_stats() = {};
  std::uint64_t other = 1;
  std::thread t([&] {
    (void)orient2d_filtered(0, 0, 1, 0, 0, 1);
    other = filter_stats().orient_calls;
  });
  t.join();
  EXPECT_EQ(other, 1u);
  EXPECT_EQ(filter_stats().orient_calls, 0u);
}

}  // namespace
}  // namespace kinetri::geometry
