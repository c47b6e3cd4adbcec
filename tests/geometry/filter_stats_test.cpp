// The fallback counters: every exact fallback is counted, degenerate input falls back,
// random input almost never does (the rate is printed).
#include <gtest/gtest.h>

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
    for (int i = 0; i < n; ++i) {
      const D p = random_disc(rng, scale), q = random_disc(rng, scale), r = random_disc(rng, scale),
              s = random_disc(rng, scale);
      (void)power_test_filtered(p, q, r, s);
      (void)orient2d_filtered(p, q, r);
    }
    const FilterStats after = filter_stats();
    const double power_rate = double(after.power_exact - before.power_exact) / n;
    const double orient_rate = double(after.orient_exact - before.orient_exact) / n;
    std::printf("[filter] scale %g: power fallback rate %.2e, orient fallback rate %.2e (n = %d)\n",
                scale, power_rate, orient_rate, n);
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
