// new_diagonal_bound (src/kinetri/kinetic/diagonal_bound.hpp): the bound before which a
// flip's new diagonal cannot fail, checked exactly against the Sturm oracle
// (polynomial::exact_failure with the "after turning valid" semantics, which
// first_failure_time(c, true) has) on the certificate's coefficients as exact rationals:
//  * no failure after the turn at or before tau, and c(tau) > 0 (a recheck at tau sees a
//    valid certificate);
//  * on (0, tau] exactly one odd root when c(0) < 0 (the turn), none when c(0) >= 0;
//  * the documented margins: r(tau) = (c(tau) - c0) / tau >= c1 / 5, and for c0 < 0,
//    c(tau) >= 15 |c0| (the noise margin a recheck relies on);
//  * infinity only when no coefficient beyond c1 is negative (then c never fails after
//    its turn).
// Generators: random certificates with c0 a tiny positive or negative residue; c1 tiny;
// a single negative term (the bound's tightest case: dropping a margin puts tau on or
// past the flip back); double roots just after the turn; scales 2^-1000 .. 2^1000.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "kinetri/kinetic/diagonal_bound.hpp"
#include "kinetri/polynomial/sturm.hpp"

namespace kinetri::kinetic {
namespace {

using number::Rational;
using polynomial::ExactTime;
using polynomial::RationalPolynomial;

struct Tally {
  int negative = 0, nonnegative = 0, infinite = 0, none = 0;
};

/// Checks the bound of the certificate p (coefficients in T) exactly; counts its kind.
template <class T>
void check_bound(const polynomial::Polynomial<T>& p, Tally& tally, const char* what, int trial) {
  const double tau = new_diagonal_bound(p);
  ASSERT_FALSE(std::isnan(tau));
  ASSERT_GE(tau, 0.0);
  if (tau == 0) {
    ++tally.none;
    return;
  }
  RationalPolynomial e;
  for (int k = 0; k <= p.degree(); ++k) e.set(k, number::NumberTraits<T>::to_rational(p[k]));
  const Rational c0 = e[0], c1 = e[1];
  ASSERT_GT(c1, 0) << what << " " << trial;
  const std::optional<ExactTime> fail = polynomial::exact_failure(e, Rational(0), true);
  if (tau == std::numeric_limits<double>::infinity()) {
    ++tally.infinite;
    for (int k = 2; k <= e.degree(); ++k) EXPECT_GE(e[k], 0) << what << " " << trial << " c" << k;
    EXPECT_FALSE(fail.has_value()) << what << " " << trial << ": an infinite bound, but c fails after its turn";
    return;
  }
  (c0 < 0 ? tally.negative : tally.nonnegative)++;
  const Rational t(tau);
  const Rational at = e(t);
  EXPECT_GT(at, 0) << what << " " << trial << ": c(tau) <= 0, tau = " << tau;
  if (fail) {
    EXPECT_GT(polynomial::compare(*fail, t), 0)
        << what << " " << trial << ": fails (after turning valid) at or before tau = " << tau;
  }
  // The odd roots in (0, tau]: the turn alone when c0 < 0.
  ExactTime roots[4];
  const int n = polynomial::odd_roots_after(e, Rational(0), 4, roots);
  int before = 0;
  for (int i = 0; i < n; ++i)
    if (polynomial::compare(roots[i], t) <= 0) ++before;
  EXPECT_EQ(before, c0 < 0 ? 1 : 0) << what << " " << trial << ": odd roots in (0, tau], tau = " << tau;
  // The margins the engine relies on.
  EXPECT_GE(Rational((at - c0) / t), Rational(c1 / 5)) << what << " " << trial << ": r(tau) < c1 / 5";
  if (c0 < 0) {
    EXPECT_GE(at, Rational(-15 * c0)) << what << " " << trial << ": c(tau) < 15 |c0|";
  }
}

double signed_mag(std::mt19937_64& rng, int lo, int hi) {
  std::uniform_real_distribution<double> mant(0.5, 1.0);
  std::uniform_int_distribution<int> expo(lo, hi), sign(0, 1);
  return (sign(rng) ? 1 : -1) * std::ldexp(mant(rng), expo(rng));
}

TEST(NewDiagonalBound, RandomCertificatesWithResidueAtZero) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> scale(-1000, 1000), pick(0, 9), zero(0, 5);
  Tally tally;
  for (int trial = 0; trial < 20000; ++trial) {
    // c1 > 0 (the diagonal rising) of magnitude 1 before scaling; higher coefficients of
    // mixed signs over many orders of magnitude, some zero; c0 a residue far below
    // (or, one trial in ten, not small at all).
    double c[5];
    c[1] = std::fabs(signed_mag(rng, -3, 3));
    for (int k = 2; k <= 4; ++k) c[k] = zero(rng) == 0 ? 0.0 : signed_mag(rng, -12, 12);
    c[0] = pick(rng) == 0 ? signed_mag(rng, -6, 2) : signed_mag(rng, -60, -20);
    if (pick(rng) == 0) c[0] = 0;
    if (pick(rng) == 1) c[1] = -c[1];  // c1 <= 0: never a bound
    // One scale for the polynomial (each coefficient's own power of two rescales time).
    const int s = scale(rng), ts = scale(rng) / 4;
    double sc[5];
    for (int k = 0; k < 5; ++k) sc[k] = std::ldexp(c[k], s + k * ts);
    if (!std::isfinite(sc[0] + sc[1] + sc[2] + sc[3] + sc[4])) continue;
    const polynomial::Polynomial<double> p{sc[0], sc[1], sc[2], sc[3], sc[4]};
    check_bound(p, tally, "random", trial);
    if (c[1] <= 0) {
      EXPECT_EQ(new_diagonal_bound(p), 0.0);
    }
    if (HasFailure()) return;
  }
  EXPECT_GT(tally.negative, 3000);
  EXPECT_GT(tally.nonnegative, 3000);
  EXPECT_GT(tally.infinite, 100);
  EXPECT_GT(tally.none, 1000);
}

TEST(NewDiagonalBound, OneNegativeTermFlipsBackJustAfterTheBound) {
  // c = c0 + c1 t - n t^k: r's one negative term sets the bound, the flip back comes at
  // about (c1 / n)^(1/(k-1)), within a factor 2 to 1.6 of tau: a margin dropped (c1 / m
  // instead of c1 / (4m), doubling while q > 0) puts tau at or past it.
  std::mt19937_64 rng(12);
  std::uniform_int_distribution<int> scale(-900, 900), deg(2, 4), resid(-70, -10);
  std::uniform_real_distribution<double> mant(0.5, 1.0);
  Tally tally;
  for (int trial = 0; trial < 6000; ++trial) {
    const int k = deg(rng), s = scale(rng);
    double c[5] = {0, 0, 0, 0, 0};
    c[1] = mant(rng);
    c[k] = -mant(rng) * std::ldexp(1.0, resid(rng) / 8);
    c[0] = (trial % 3 == 0 ? 1 : -1) * std::ldexp(mant(rng), resid(rng));
    if (trial % 7 == 0) c[0] = -std::ldexp(mant(rng), -4);  // a large residue: near the 16 t* limit
    for (double& x : c) x = std::ldexp(x, s);
    check_bound(polynomial::Polynomial<double>{c[0], c[1], c[2], c[3], c[4]}, tally, "one term", trial);
    if (HasFailure()) return;
  }
  EXPECT_GT(tally.negative, 2000);
  EXPECT_GT(tally.nonnegative, 1000);
  EXPECT_GT(tally.none, 100);
}

TEST(NewDiagonalBound, TinySlopeDoubleRootsAndNearlyDegenerateTurns) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  std::uniform_int_distribution<int> e(-60, -1), scale(-600, 600);
  Tally tally;
  for (int trial = 0; trial < 6000; ++trial) {
    double c[5];
    const int kind = trial % 3;
    if (kind == 0) {
      // c1 tiny against the rest: the turn and the flip back crowd near 0.
      c[1] = std::ldexp(u(rng), e(rng));
      for (int k = 2; k <= 4; ++k) c[k] = (u(rng) < 0.5 ? -1 : 1) * u(rng);
      c[0] = (u(rng) < 0.5 ? -1 : 1) * c[1] * c[1] * u(rng);
    } else {
      // A rising certificate that comes back to touch 0 at R (a double root):
      // c0 + t (t - R)^2 (a + b t) = c0 + a R^2 t + (b R^2 - 2 a R) t^2 + (a - 2 b R) t^3 + b t^4,
      // with c0 a residue of either sign (c0 < 0: it fails just before R).
      const double R = std::ldexp(u(rng), e(rng) / 4), a = u(rng), b = (u(rng) < 0.5 ? -1 : 1) * u(rng) * (kind == 1 ? 0 : 1);
      c[0] = (u(rng) < 0.5 ? -1 : 1) * std::ldexp(u(rng), -70) * a * R * R * R;
      c[1] = a * R * R;
      c[2] = b * R * R - 2 * a * R;
      c[3] = a - 2 * b * R;
      c[4] = b;
    }
    const int s = scale(rng);
    for (double& x : c) x = std::ldexp(x, s);
    check_bound(polynomial::Polynomial<double>{c[0], c[1], c[2], c[3], c[4]}, tally, "degenerate", trial);
    if (HasFailure()) return;
  }
  EXPECT_GT(tally.negative + tally.nonnegative, 1000);
  EXPECT_GT(tally.none, 100);
}

TEST(NewDiagonalBound, TouchAtZeroAndNonFiniteCoefficients) {
  using P = polynomial::Polynomial<double>;
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(new_diagonal_bound(P{0.0, 0.0, 1.0}), 0.0);    // c1 = 0: a touch, no slope to bound with
  EXPECT_EQ(new_diagonal_bound(P{-1e-30, 0.0, 1.0}), 0.0);
  EXPECT_EQ(new_diagonal_bound(P{0.0, -1.0, 1.0}), 0.0);
  EXPECT_EQ(new_diagonal_bound(P{1e-20, 1.0, inf}), 0.0);
  EXPECT_EQ(new_diagonal_bound(P{1e-20, 1.0, nan}), 0.0);
  EXPECT_EQ(new_diagonal_bound(P{nan, 1.0, -1.0}), 0.0);
  EXPECT_EQ(new_diagonal_bound(P{-1e-20, 1.0, 0.0, 2.0}), inf);  // rises for good
  EXPECT_EQ(new_diagonal_bound(P{-1e-20}), 0.0);
  // c = -eps + t - t^2: the turn at ~eps, the flip back at ~1; tau = 1/2 (1 - 2^-40).
  const double tau = new_diagonal_bound(P{-1e-20, 1.0, -1.0});
  EXPECT_GT(tau, 0.49);
  EXPECT_LT(tau, 0.5);
  // A residue too large for the noise margin: t* = 5 |c0| / c1 = 0.05 > tau / 16.
  EXPECT_EQ(new_diagonal_bound(P{-0.01, 1.0, -1.0}), 0.0);
}

/// The coefficients of wider T are read as doubles, moved the safe way: the bound is still
/// one of T's exact polynomial.
template <class T>
class NewDiagonalBoundT : public ::testing::Test {
 protected:
  void SetUp() override { number::set_mpfr_bits(200); }
};
using FloatTypes = ::testing::Types<double, long double, number::Float128, number::Mpfr>;
TYPED_TEST_SUITE(NewDiagonalBoundT, FloatTypes);

TYPED_TEST(NewDiagonalBoundT, WiderCoefficientsAreBoundedExactly) {
  using T = TypeParam;
  std::mt19937_64 rng(14);
  std::uniform_int_distribution<int> deg(2, 4), scale(-200, 200);
  std::uniform_real_distribution<double> mant(0.5, 1.0);
  Tally tally;
  for (int trial = 0; trial < 3000; ++trial) {
    // c1 t - n t^k with c1 and n perturbed below double's resolution (T's extra bits), so
    // the double reading rounds them; c0 a residue of either sign.
    const int k = deg(rng), s = scale(rng);
    T c[5] = {T(0), T(0), T(0), T(0), T(0)};
    const T tiny = T(std::ldexp(1.0, -60));
    c[1] = T(std::ldexp(mant(rng), s)) * (T(1) + tiny * T(mant(rng)));
    c[k] = -T(std::ldexp(mant(rng), s)) * (T(1) - tiny * T(mant(rng)));
    c[0] = T((trial % 2 ? 1 : -1) * std::ldexp(mant(rng), s - 50)) * (T(1) + tiny);
    check_bound(polynomial::Polynomial<T>{c[0], c[1], c[2], c[3], c[4]}, tally, "wide", trial);
    if (this->HasFailure()) return;
  }
  EXPECT_GT(tally.negative, 1000);
  EXPECT_GT(tally.nonnegative, 1000);
}

}  // namespace
}  // namespace kinetri::kinetic
