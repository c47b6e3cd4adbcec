// first_failure and collision_time against the exact oracle (verify/exact_roots), on
// random polynomials. The oracle runs on the floating polynomial's own coefficients
// (converted exactly), so the comparison measures the root finder, not the rounding of
// the input.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "kinetri/polynomial/roots.hpp"
#include "root_test_util.hpp"

namespace kinetri::polynomial {
namespace {

using number::Mpfr;
using number::Rational;
using test::from_roots;
using test::round_poly;

/// A polynomial of degree 1..4 with known separated real roots in [0, s] (gaps >= s/20),
/// maybe a complex pair with imaginary part >= s/20, a random leading coefficient of
/// magnitude 2^[-900, 900] and random sign. Also a window (t_now, horizon) whose ends are
/// at least s/100 from every root.
struct SeparatedCase {
  Polynomial<Rational> exact;
  Rational t_now, scale;
  std::optional<Rational> horizon;
};

SeparatedCase separated_case() {
  SeparatedCase c;
  const int e = *rc::gen::inRange(-30, 31);
  c.scale = e >= 0 ? Rational(boost::multiprecision::pow(boost::multiprecision::mpz_int(2), e))
                   : Rational(1) / Rational(boost::multiprecision::pow(boost::multiprecision::mpz_int(2), -e));
  const int degree = *rc::gen::inRange(1, 5);
  const bool pair = degree >= 2 && *rc::gen::arbitrary<bool>();
  const int nreal = degree - (pair ? 2 : 0);
  std::vector<int> grid;  // roots at k/1000 s, k in [0, 1000], gaps >= 50
  for (int i = 0; i < nreal; ++i) {
    const int k = *rc::gen::inRange(0, 1001);
    bool ok = true;
    for (int g : grid) ok = ok && std::abs(g - k) >= 50;
    if (ok) grid.push_back(k);
  }
  std::vector<Rational> roots;
  for (int k : grid) roots.push_back(Rational(k, 1000) * c.scale);
  const int exponent = *rc::gen::inRange(-900, 901);
  Rational lead = Rational(*rc::gen::inRange(1 << 20, 1 << 21), 1 << 20);
  lead *= exponent >= 0 ? Rational(boost::multiprecision::pow(boost::multiprecision::mpz_int(2), exponent))
                        : Rational(1) / Rational(boost::multiprecision::pow(boost::multiprecision::mpz_int(2), -exponent));
  if (*rc::gen::arbitrary<bool>()) lead = -lead;
  c.exact = from_roots(lead, roots);
  if (pair) {
    const Rational re = Rational(*rc::gen::inRange(0, 1001), 1000) * c.scale;
    const Rational im = Rational(*rc::gen::inRange(50, 1001), 1000) * c.scale;
    c.exact = c.exact * Polynomial<Rational>{re * re + im * im, -2 * re, 1};
  }
  // Window ends on the grid k/1000 s + s/200, never within s/200 of a root... of the
  // exact roots; rounding moves roots by far less than that.
  const auto away = [&](int k) {
    return Rational(2 * k + 1, 2000) * c.scale;  // half-way between grid points
  };
  c.t_now = *rc::gen::arbitrary<bool>() ? Rational(0) : away(*rc::gen::inRange(0, 1000));
  if (c.t_now != 0)
    for (int g : grid) RC_PRE(boost::multiprecision::abs(Rational(Rational(g, 1000) * c.scale - c.t_now)) > c.scale / 400);
  if (*rc::gen::arbitrary<bool>()) {
    c.horizon = away(*rc::gen::inRange(0, 1100));
    if (*c.horizon <= c.t_now) c.horizon.reset();
  }
  return c;
}

template <class T>
void check_separated(double rel_bound) {
  const SeparatedCase c = separated_case();
  const Polynomial<T> p = round_poly<T>(c.exact);
  RC_PRE(p.degree() == c.exact.degree());
  const Polynomial<Rational> pe = verify::to_rational(p);
  const T t_now = test::round_to<T>(c.t_now);
  std::optional<T> horizon;
  if (c.horizon) horizon = test::round_to<T>(*c.horizon);
  const auto got = first_failure(p, t_now, horizon);
  const auto want = verify::exact_first_failure(pe, verify::to_rational(t_now),
                                                horizon ? std::optional<Rational>(verify::to_rational(*horizon))
                                                        : std::nullopt);
  RC_ASSERT(got.has_value() == want.has_value());
  if (!got) return;
  const double err = test::relative_error(*got, *want, c.scale);
  RC_TAG(want->approx() == number::to_double(t_now) ? "fails now" : "fails later");
  RC_ASSERT(err <= rel_bound);
}

// Bound: |t - t*| <= 1e-10 s for double (derivation in docs/roots.md: cond <= 16 s^4 /
// (s/20)^3 relative, times 2 gamma_8).
RC_GTEST_PROP(RootsProp, DoubleSeparatedRootsWithin1em10, ()) { check_separated<double>(1e-10); }

RC_GTEST_PROP(RootsProp, Mpfr256SeparatedRootsWithin1em60, ()) {
  number::set_mpfr_bits(256);
  check_separated<Mpfr>(1e-60);
}

/// sum |c_i| |x|^i, exactly.
Rational abs_sum(const Polynomial<Rational>& p, const Rational& x) {
  Rational s = 0, ax = x < 0 ? Rational(-x) : x;
  for (int i = p.degree(); i >= 0; --i) s = s * ax + (p[i] < 0 ? Rational(-p[i]) : p[i]);
  return s;
}

// Arbitrary small-integer polynomials (multiple roots, vanishing leading coefficients,
// touches, clusters): every decision double takes must be explainable by rounding.
RC_GTEST_PROP(RootsProp, DoubleOnArbitraryIntegerPolynomials, ()) {
  Polynomial<double> p;
  const int degree = *rc::gen::inRange(0, 5);
  // Products of small factors make multiple roots common.
  p.set(0, 1.0);
  for (int i = 0; i < degree; ++i) {
    const Polynomial<double> f{double(*rc::gen::inRange(-4, 5)), double(*rc::gen::inRange(-3, 4))};
    if (p.degree() + f.degree() <= 4) p = p * f;
  }
  if (*rc::gen::arbitrary<bool>()) p = p + Polynomial<double>{double(*rc::gen::inRange(-2, 3))};
  RC_PRE(!p.is_zero());
  const Polynomial<Rational> pe = verify::to_rational(p);
  const auto got = first_failure(p);
  const auto want = verify::exact_first_failure(pe, Rational(0), std::nullopt);
  const double u = 0x1p-53;
  // At t = 0, Horner is exact on integer coefficients: failing now is decided exactly.
  RC_ASSERT((got && *got == 0.0) == (want && compare(*want, 0.0) == 0));
  if (got) {
    // A reported failure comes with an exact one no later than it (up to the distance a
    // root of multiplicity <= 3 moves under rounding).
    RC_ASSERT(want.has_value());
    RC_ASSERT(want->approx() <= *got + 1e-4 * std::max(1.0, *got));
  }
  if (want && (!got || *got > want->approx() + 1e-4 * std::max(1.0, want->approx()))) {
    // Double missed the exact failure: the exact negative dip after it must be too
    // shallow for double to see, i.e. within the Horner error bound at sample points.
    const auto roots = verify::exact_real_roots(pe);
    std::optional<Rational> end;
    bool after = false;
    for (const auto& [r, m] : roots) {
      if (after && m % 2 == 1) { end = r.approximate(80).first; break; }
      if (compare(r, want->approximate(80).first) >= 0 && compare(r, want->approximate(80).second) <= 0) after = true;
    }
    RC_ASSERT(end.has_value());  // negative forever would be visible at the root bound
    const Rational start = want->approximate(80).second;
    for (int k = 1; k < 16; ++k) {
      const Rational x = start + (*end - start) * Rational(k, 16);
      const Rational bound = Rational(16 * 4 + 2) * Rational(u) * 4 * abs_sum(pe, x);
      RC_ASSERT(-pe(x) <= bound);
    }
  }
}

// docs/fuzzing.md finding 3: a middle coefficient 2^513 times the others puts the root
// bound near 1e154, where Horner overflows in double (t^3 alone is 1e462): the cut
// points of the monotone pieces lost their signs and the failure at 9.637e-52 was
// missed. The exact first failure is a simple, well-conditioned root (p ~ 24 - 2^513 t^3
// there): a relative shift of about 18 u (Horner bound over r |p'(r)| = 3 * 24), so
// every floating T must land within 64 u of it.
template <class T>
void check_finding3() {
  Polynomial<T> p;
  const double c[] = {0x1.8000000001p+4, -0x1.9p+5, 0x1.18p+5, -0x1p+513, 0x1.00000000000cp+0};
  for (int i = 0; i < 5; ++i) p.set(i, T(c[i]));
  const auto want = verify::exact_first_failure(verify::to_rational(p), Rational(0), std::nullopt);
  ASSERT_TRUE(want.has_value());
  EXPECT_GT(want->approx(), 9.63e-52);
  EXPECT_LT(want->approx(), 9.64e-52);
  const auto got = first_failure(p);
  ASSERT_TRUE(got.has_value()) << number::NumberTraits<T>::name();
  const double u = number::to_double(detail::unit_roundoff<T>());
  const Rational scale = Rational(want->approximate(80).first);
  EXPECT_LE(test::relative_error(*got, *want, scale), 64 * u) << number::NumberTraits<T>::name();
  // p stays negative far beyond: from just after the root, the answer is "fails now".
  const T later(1e-40);
  EXPECT_TRUE(first_failure(p, later, std::optional<T>()) == std::optional<T>(later));
}

TEST(RootsRegression, Finding3HugeMiddleCoefficientDouble) { check_finding3<double>(); }
TEST(RootsRegression, Finding3HugeMiddleCoefficientLongDouble) { check_finding3<long double>(); }
TEST(RootsRegression, Finding3HugeMiddleCoefficientFloat128) { check_finding3<number::Float128>(); }
TEST(RootsRegression, Finding3HugeMiddleCoefficientMpfr256) {
  number::set_mpfr_bits(256);
  check_finding3<Mpfr>();
}

// docs/fuzzing.md finding 17: q = 2^-1019 t - 1.12 * 2^-399 t^2 + (subnormal) t^3 +
// (subnormal) t^4, zero at t = 0 and positive just after, fails at 1.8 * 2^-621 (c1 /
// |c2|). Normalized (times 2^398) it is 2^-621 t - 0.56 t^2 + ..., whose values near that
// root are about 1e-374: below double's range, so every cut point read 0, no crossing was
// seen, and first_failure answered "fails now". Dividing the exact root at 0 out keeps the
// values representable. A simple, well-conditioned root: within 64 u relative.
template <class T>
void check_finding17() {
  Polynomial<T> p;
  const double c[] = {0x0p+0, 0x1.0100005p-1019, -0x1.1f400fc06ffffp-399, 0x0.000000609b2p-1022,
                      0x0.000000005p-1022};
  for (int i = 0; i < 5; ++i) p.set(i, T(c[i]));
  const auto want = verify::exact_first_failure(verify::to_rational(p), Rational(0), std::nullopt);
  ASSERT_TRUE(want.has_value());
  EXPECT_GT(want->approx(), 0x1.8p-621);
  EXPECT_LT(want->approx(), 0x1p-620);
  const auto got = first_failure(p);
  ASSERT_TRUE(got.has_value()) << number::NumberTraits<T>::name();
  EXPECT_GT(*got, T(0)) << number::NumberTraits<T>::name() << ": fails now, the exact failure is later";
  const double u = number::to_double(detail::unit_roundoff<T>());
  const Rational scale = Rational(want->approximate(80).first);
  EXPECT_LE(test::relative_error(*got, *want, scale), 64 * u) << number::NumberTraits<T>::name();
}

TEST(RootsRegression, Finding17UnderflowNearARootAtZeroDouble) { check_finding17<double>(); }
TEST(RootsRegression, Finding17UnderflowNearARootAtZeroLongDouble) { check_finding17<long double>(); }
TEST(RootsRegression, Finding17UnderflowNearARootAtZeroFloat128) { check_finding17<number::Float128>(); }
TEST(RootsRegression, Finding17UnderflowNearARootAtZeroMpfr256) {
  number::set_mpfr_bits(256);
  check_finding17<Mpfr>();
}

// The search end: at Cauchy's bound 1 + M itself the last root of 1 + M t^3 - t^4
// (t* = M + M^-3) is within 1 of the end, so p there is below its rounding bound in
// every T with fewer than 300 bits for M = 2^300, and the failure was missed (nullopt in
// double before the end moved to 2(1 + M)). Simple root: within 64 u relative.
template <class T>
void check_root_near_cauchy_bound() {
  Polynomial<T> p;
  p.set(0, T(1));
  p.set(3, T(0x1p300));
  p.set(4, T(-1));
  const auto want = verify::exact_first_failure(verify::to_rational(p), Rational(0), std::nullopt);
  ASSERT_TRUE(want.has_value());
  const auto got = first_failure(p);
  ASSERT_TRUE(got.has_value()) << number::NumberTraits<T>::name();
  const double u = number::to_double(detail::unit_roundoff<T>());
  EXPECT_LE(test::relative_error(*got, *want, Rational(want->approximate(80).first)), 64 * u)
      << number::NumberTraits<T>::name();
}

TEST(RootsRegression, RootNearCauchyBound) {
  check_root_near_cauchy_bound<double>();
  check_root_near_cauchy_bound<long double>();
  check_root_near_cauchy_bound<number::Float128>();
  number::set_mpfr_bits(256);
  check_root_near_cauchy_bound<Mpfr>();
}

// The family of finding 3: small integer coefficients (|c_i| <= 64, c0 != 0) and one
// middle coefficient c_k (k = 1, 2, 3) of magnitude 2^[60, 900] and random sign. Near 0,
// p ~ c0 + c_k t^k (tiny roots |c0 / c_k|^(1/k)); far out, the huge roots of
// c_k + ... + c_4 t^(4-k) (up to 2^900, where t^4 overflows double by far). All roots are
// simple and separated by a factor >= 2^20 or by angles of 2 pi / (4 - k) or pi / k, so
// the dominant-balance estimate holds: a relative shift of a few Horner bounds,
// <= 40 u ~ 4e-15; asserted: existence agrees with the exact oracle and the relative
// error is <= 1e-12 (fails-now exactly).
RC_GTEST_PROP(RootsProp, DoubleHugeMiddleCoefficientTinyRoots, ()) {
  const int k = *rc::gen::inRange(1, 4);
  const int e = *rc::gen::inRange(60, 901);
  Polynomial<double> p;
  for (int i = 0; i <= 4; ++i) p.set(i, double(*rc::gen::inRange(-64, 65)));
  int c0 = *rc::gen::inRange(1, 65);
  if (*rc::gen::arbitrary<bool>()) c0 = -c0;
  p.set(0, double(c0));
  double h = std::ldexp(double(*rc::gen::inRange(1 << 20, 1 << 21)), e - 20);
  if (*rc::gen::arbitrary<bool>()) h = -h;
  p.set(k, h);
  const Polynomial<Rational> pe = verify::to_rational(p);
  const auto got = first_failure(p);
  const auto want = verify::exact_first_failure(pe, Rational(0), std::nullopt);
  RC_ASSERT(got.has_value() == want.has_value());
  if (!got) return;
  RC_TAG(*got == 0.0 ? "fails now" : (*got < 1.0 ? "tiny root" : "huge root"));
  if (compare(*want, 0.0) == 0) {
    RC_ASSERT(*got == 0.0);
    return;
  }
  const Rational scale = Rational(want->approximate(80).first);
  RC_ASSERT(test::relative_error(*got, *want, scale) <= 1e-12);
}

// collision_time against the exact contact root, with the error bound of its formula:
// c = |dx|^2 - sigma^2 and disc = b^2 - a c are the only cancellations (docs/roots.md).
RC_GTEST_PROP(RootsProp, CollisionTimeAgainstExact, ()) {
  const auto coord = [] { return double(*rc::gen::inRange(-1 << 20, 1 << 20)) / (1 << 20); };
  const double dx = coord(), dy = coord(), dvx = coord(), dvy = coord();
  const double sigma = double(*rc::gen::inRange(1, 1 << 19)) / (1 << 20);
  const auto got = collision_time(dx, dy, dvx, dvy, sigma);
  const auto want = verify::exact_collision_time(Rational(dx), Rational(dy), Rational(dvx),
                                                 Rational(dvy), Rational(sigma));
  const double u = 0x1p-53;
  const double b = dx * dvx + dy * dvy, a = dvx * dvx + dvy * dvy;
  const double c = dx * dx + dy * dy - sigma * sigma, disc = b * b - a * c;
  const double c_err = 4 * u * (dx * dx + dy * dy + sigma * sigma);
  const double disc_err = 4 * u * (b * b + a * std::abs(c)) + a * c_err;
  // Decisions near their threshold may go either way; elsewhere they must agree.
  const bool clear = std::abs(c) > c_err && std::abs(disc) > disc_err && std::abs(b) > 4 * u * (std::abs(dx * dvx) + std::abs(dy * dvy));
  if (clear) {
    RC_ASSERT(got.has_value() == want.has_value());
  }
  if (!got || !want) return;
  if (*got == 0.0) {
    RC_ASSERT(!clear || compare(*want, 0.0) == 0);
    return;
  }
  if (!clear) return;
  const double sq = std::sqrt(disc), q = -b + sq;
  const double rel = (c_err / c) + 8 * u + (disc_err / disc) * (sq / q);
  const double t = want->approx();
  RC_ASSERT(std::abs(*got - t) <= 2 * rel * t);
}

}  // namespace
}  // namespace kinetri::polynomial
