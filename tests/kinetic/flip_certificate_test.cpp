// flip_certificate (kinetic/certificates.hpp) against -power_polynomial of the same discs
// (polynomial/certificates.hpp), bit for bit and for every T: the engine's event sequence
// (its event hash) depends on every bit of the flip certificates, and flip_certificate
// repeats power_polynomial's operations only to read the engine's discs without copies.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "kinetri/kinetic/certificates.hpp"

namespace kinetri::kinetic {
namespace {

template <class T>
class FlipCertificate : public ::testing::Test {
 protected:
  void SetUp() override { number::set_mpfr_bits(160); }
};

using FloatTypes = ::testing::Types<double, long double, number::Float128, number::Mpfr>;
TYPED_TEST_SUITE(FlipCertificate, FloatTypes);

/// Same value, including the sign of a zero (a -0 coefficient divides differently).
template <class T>
bool same_bits(const T& a, const T& b) {
  using Tr = number::NumberTraits<T>;
  if (!(a == b)) return false;
  return std::signbit(Tr::to_double(a)) == std::signbit(Tr::to_double(b));
}

TYPED_TEST(FlipCertificate, IsMinusPowerPolynomialBitForBit) {
  using T = TypeParam;
  using Tr = number::NumberTraits<T>;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> expo(-20, 20), pick(0, 9);
  const int trials = std::is_same_v<T, number::Mpfr> ? 20000 : 200000;
  int zero_coefficients = 0;
  for (int trial = 0; trial < trials; ++trial) {
    // Discs at mixed scales, with the degeneracies certificates meet: equal velocities
    // (degree drops), coincident coordinates, equal radii, a repeated disc (zero polynomial).
    MovingDisc<T> d[4];
    for (auto& m : d) {
      const double scale = std::ldexp(1.0, expo(rng));
      m = {{Tr::from_double(unit(rng) * scale), Tr::from_double(unit(rng) * scale)},
           {Tr::from_double(unit(rng)), Tr::from_double(unit(rng))},
           Tr::from_double(std::fabs(unit(rng)) * scale)};
      if (pick(rng) == 0) m.v = {T(0), T(0)};
      if (pick(rng) == 0) m.p.x = T(0);
    }
    if (pick(rng) == 0) d[1] = d[0];
    if (pick(rng) == 0) d[2].v = d[3].v;
    if (pick(rng) == 0) d[3].r = d[0].r;
    const polynomial::Polynomial<T> got = flip_certificate(d[0], d[1], d[2], d[3]);
    const polynomial::Polynomial<T> want =
        -polynomial::power_polynomial(as_moving(d[0]), as_moving(d[1]), as_moving(d[2]), as_moving(d[3]));
    ASSERT_EQ(got.degree(), want.degree()) << "trial " << trial;
    for (int k = 0; k <= polynomial::Polynomial<T>::max_degree; ++k) {
      ASSERT_TRUE(same_bits(got[k], want[k])) << "trial " << trial << ", coefficient " << k << ": "
                                              << Tr::to_double(got[k]) << " vs " << Tr::to_double(want[k]);
      zero_coefficients += number::sign_of(want[k]) == Sign::zero;
    }
  }
  // The degenerate cases above must have been met (else they test nothing).
  EXPECT_GT(zero_coefficients, trials / 10);
}

// The raw coefficients (certified mode's filter negates all five, zeros above the degree
// included) of flip_coefficients against the scalar power_coefficients: for double on an
// AVX2 CPU flip_coefficients runs the vector-lane path, which must agree bit for bit.
TYPED_TEST(FlipCertificate, CoefficientsAreTheScalarExpansionBitForBit) {
  using T = TypeParam;
  using Tr = number::NumberTraits<T>;
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> expo(-30, 30), pick(0, 7);
  const int trials = std::is_same_v<T, number::Mpfr> ? 20000 : 300000;
  int zeros = 0;
  for (int trial = 0; trial < trials; ++trial) {
    MovingDisc<T> d[4];
    for (auto& m : d) {
      const double scale = std::ldexp(1.0, expo(rng));
      m = {{Tr::from_double(unit(rng) * scale), Tr::from_double(unit(rng) * scale)},
           {Tr::from_double(unit(rng) * scale), Tr::from_double(unit(rng))},
           Tr::from_double(std::fabs(unit(rng)) * scale)};
      if (pick(rng) == 0) m.v = {T(0), T(0)};
      if (pick(rng) == 0) m.p = {T(0), T(0)};
      if (pick(rng) == 0) m.v.y = -m.v.y;
    }
    if (pick(rng) == 0) d[2] = d[3];
    if (pick(rng) == 0) d[0].v = d[3].v;
    if (pick(rng) == 0) d[1].p.y = d[3].p.y;
    T got[5], want[5];
    flip_coefficients(d[0], d[1], d[2], d[3], got);
    polynomial::power_coefficients(d[0], d[1], d[2], d[3], [](const MovingDisc<T>& m) { return disc_view(m); },
                                   want);
    for (int k = 0; k < 5; ++k) {
      ASSERT_TRUE(same_bits(got[k], want[k])) << "trial " << trial << ", coefficient " << k << ": "
                                              << Tr::to_double(got[k]) << " vs " << Tr::to_double(want[k]);
      zeros += number::sign_of(want[k]) == Sign::zero;
    }
  }
  EXPECT_GT(zeros, trials / 10);
  // (Every zero here is +0: d starts at +0 and x - x, +0 + -0 round to +0. The signs of zero
  // that matter come from negating them, which both callers do alike.)
#ifdef KINETRI_POWER_AVX2
  if (std::is_same_v<T, double>)
    std::printf("flip_coefficients<double> ran the %s path\n", detail::have_avx2() ? "AVX2" : "scalar");
#endif
}

}  // namespace
}  // namespace kinetri::kinetic
