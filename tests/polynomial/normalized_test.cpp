// detail::normalized for double reads the largest coefficient's exponent from its bits and
// builds the factor 2^-e directly (normal_scale) instead of calling frexp and ldexp twice.
// Every root the engine computes goes through it, so the event sequence depends on every bit:
// checked against the libm formula it replaces, bit for bit, on coefficients over the whole
// exponent range with zeros of both signs, subnormals, the largest doubles, infinities, NaNs.
#include "kinetri/polynomial/roots.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace kinetri::polynomial {
namespace {

/// normalized's body before normal_scale: frexp for the exponent, ldexp for the factor.
Polynomial<double> libm_normalized(const Polynomial<double>& p) {
  double largest = 0;
  for (int i = 0; i <= p.degree(); ++i)
    if (largest < std::fabs(p[i])) largest = std::fabs(p[i]);
  int emax = 0;
  (void)std::frexp(largest, &emax);
  const double factor = std::ldexp(1.0, -emax);
  const bool usable = std::isfinite(factor) && factor > 0 && std::ldexp(factor, emax) == 1.0;
  double c[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i <= p.degree(); ++i) c[i] = usable ? p[i] * factor : std::ldexp(p[i], -emax);
  return Polynomial<double>{c[0], c[1], c[2], c[3], c[4]};
}

TEST(Normalized, DoubleIsTheLibmFormulaBitForBit) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> expo(-1080, 1030), kind(0, 12);
  std::uniform_real_distribution<double> mant(-1, 1);
  const double specials[] = {0.0,
                             -0.0,
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::min(),
                             0x1p1022,
                             0x1p1023,
                             0x1.fffffffffffffp1021,
                             -0x1p-1022};
  int compared = 0, by_bits = 0, by_libm = 0;
  for (int trial = 0; trial < 400000; ++trial) {
    double c[5];
    for (double& x : c) {
      const int k = kind(rng);
      x = k == 0 ? specials[rng() % 12] : k == 1 ? 0.0 : std::ldexp(mant(rng), expo(rng) / (k < 6 ? 1 : 20));
    }
    const Polynomial<double> p{c[0], c[1], c[2], c[3], c[4]};
    if (p.is_zero()) continue;
    const Polynomial<double> got = detail::normalized(p), want = libm_normalized(p);
    ASSERT_EQ(got.degree(), want.degree()) << "trial " << trial;
    for (int i = 0; i <= 4; ++i) {
      if (std::isnan(got[i]) && std::isnan(want[i])) continue;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(got[i]), std::bit_cast<std::uint64_t>(want[i]))
          << "trial " << trial << ", coefficient " << i << ": " << got[i] << " vs " << want[i];
    }
    double largest = 0;
    for (int i = 0; i <= p.degree(); ++i)
      if (largest < std::fabs(p[i])) largest = std::fabs(p[i]);
    int e = 0;
    double f = 0;
    ++(detail::normal_scale(largest, e, f) ? by_bits : by_libm);
    ++compared;
  }
  // Both paths ran often: the bits for normal largest coefficients below 2^1022, libm for
  // the rest (zero, subnormal or huge largest, infinities).
  EXPECT_GT(by_bits, compared / 2);
  EXPECT_GT(by_libm, 1000);
}

}  // namespace
}  // namespace kinetri::polynomial
