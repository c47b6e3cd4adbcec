// no_root_before: the cheap bound before which a flip certificate cannot fail. Checked
// against the formula it implements (the least of the four per-term roots, each computed;
// the engine's event sequence depends on every bit of it) and against an accurate
// first failure (no root before the bound), for every T.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "kinetri/kinetic/certificates.hpp"

namespace kinetri::kinetic {
namespace {

/// The bound as documented, with every per-term root computed (cube root included).
double reference_bound(const double c[5], int degree) {
  const double c0 = c[0];
  if (!(c0 > 0) || !std::isfinite(c0)) return 0;
  double neg[5] = {0, 0, 0, 0, 0};
  int m = 0;
  for (int k = 1; k <= degree; ++k)
    if (c[k] < 0) {
      neg[k] = -c[k];
      ++m;
    }
  if (m == 0) return std::numeric_limits<double>::infinity();
  const auto q = [&](double t) { return c0 - t * (neg[1] + t * (neg[2] + t * (neg[3] + t * neg[4]))); };
  double bound = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= 4; ++k) {
    if (neg[k] == 0) continue;
    const double x = c0 / (4.0 * m * neg[k]);
    const double root = k == 1 ? x : k == 2 ? std::sqrt(x) : k == 3 ? std::cbrt(x) : std::sqrt(std::sqrt(x));
    bound = std::min(bound, root * (1 - 0x1p-40));
  }
  for (int step = 0; step < 6 && q(2 * bound) > c0 / 4; ++step) bound *= 2;
  return std::isfinite(bound) ? bound : 0;
}

template <class T>
class NoRootBound : public ::testing::Test {
 protected:
  void SetUp() override { number::set_mpfr_bits(160); }
};

using FloatTypes = ::testing::Types<double, long double, number::Float128, number::Mpfr>;
TYPED_TEST_SUITE(NoRootBound, FloatTypes);

TYPED_TEST(NoRootBound, IsTheDocumentedBoundAndHasNoRootBeforeIt) {
  using T = TypeParam;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mant(0.1, 1.0);
  std::uniform_int_distribution<int> expo(-12, 12), sign(0, 2);
  int cube_least = 0, cube_skipped = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    // Coefficients of mixed signs spread over many orders of magnitude, as certificates'
    // are; some zero. c0 > 0 (a valid certificate) in most trials.
    double c[5];
    for (int k = 0; k < 5; ++k) {
      const int s = sign(rng);
      c[k] = s == 0 ? 0.0 : (s == 1 ? 1 : -1) * std::ldexp(mant(rng), expo(rng));
    }
    if (trial % 10 != 0) c[0] = std::fabs(c[0]) + 1e-3;
    const polynomial::Polynomial<T> p{T(c[0]), T(c[1]), T(c[2]), T(c[3]), T(c[4])};
    double cd[5];
    for (int k = 0; k < 5; ++k) cd[k] = number::NumberTraits<T>::to_double(p[k]);
    const double got = no_root_before(p);
    const double want = reference_bound(cd, p.degree());
    ASSERT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(want))
        << "trial " << trial << ": " << got << " vs " << want;
    if (cd[3] < 0 && cd[0] > 0) {
      // Which term set the bound: the cube root's, or another (then it was skipped or lost).
      const double x3 = cd[0] / (4.0 * ((cd[1] < 0) + (cd[2] < 0) + 1 + (cd[4] < 0)) * -cd[3]);
      if (std::cbrt(x3) * (1 - 0x1p-40) <= want) ++cube_least;
      else ++cube_skipped;
    }
    if (!(got > 0) || got == std::numeric_limits<double>::infinity()) continue;
    // No failure before the bound: the accurate first failure (Mpfr at 256 bits from the
    // exact double coefficients) is at or after it.
    number::set_mpfr_bits(256);
    const polynomial::Polynomial<number::Mpfr> e{number::Mpfr(cd[0]), number::Mpfr(cd[1]), number::Mpfr(cd[2]),
                                                 number::Mpfr(cd[3]), number::Mpfr(cd[4])};
    const std::optional<number::Mpfr> fail = polynomial::first_failure(e);
    if (fail) {
      EXPECT_GE(fail->template convert_to<double>(), got) << "trial " << trial;
    }
    number::set_mpfr_bits(160);
  }
  // Both branches of the cube-root shortcut were exercised.
  EXPECT_GT(cube_least, 100);
  EXPECT_GT(cube_skipped, 100);
}

}  // namespace
}  // namespace kinetri::kinetic
