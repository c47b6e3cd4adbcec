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

#include "support/adversarial_doubles.hpp"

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
  // Of 13 coefficients: 1 special, 1 zero, 4 at any scale from subnormal (and 0) to
  // overflowing, 7 at moderate scales; -0 from the specials and from underflow.
  test::AdversarialDoubles gen(5);
  const test::Mix mix{.special = 1, .zero = 1, .negative_zero = 0, .narrow = 7, .wide = 4,
                      .narrow_lo = -54, .narrow_hi = 51, .wide_lo = -1080, .wide_hi = 1030};
  test::PathCounts paths({"by the bits", "by libm"});
  for (int trial = 0; trial < 400000; ++trial) {
    double c[5];
    for (double& x : c) x = gen.mixed(mix);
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
    paths.count(detail::normal_scale(largest, e, f) ? 0 : 1);
  }
  paths.print("normal_scale paths");
  // Both paths ran often: the bits for normal largest coefficients below 2^1022, libm for
  // the rest (zero, subnormal or huge largest, infinities).
  EXPECT_GT(paths[0], paths.total() / 2);
  paths.expect_taken_more_than(1000, 1, 2);
}

}  // namespace
}  // namespace kinetri::polynomial
