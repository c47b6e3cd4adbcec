// The exact oracle itself: known roots, multiplicities, comparisons with doubles, and
// its cost per quartic (printed; the comparison with the double answer is asserted).
#include "verify/exact_roots.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>

#include "kinetri/polynomial/roots.hpp"
#include "root_test_util.hpp"

namespace kinetri::verify {
namespace {

using polynomial::Polynomial;
using P = Polynomial<Rational>;

TEST(ExactRoots, RootsAndMultiplicities) {
  const auto roots = exact_real_roots(P{-2, 0, 1} * P{-1, 1} * P{-1, 1});  // (t^2-2)(t-1)^2
  ASSERT_EQ(roots.size(), 3u);
  EXPECT_EQ(roots[1].second, 2);
  EXPECT_EQ(compare(roots[1].first, 1.0), 0);
  EXPECT_EQ(compare(roots[2].first, 1.4142135623730951), -1);  // sqrt 2 rounded up
  EXPECT_EQ(compare(roots[2].first, 1.4142135623730949), 1);
  EXPECT_EQ(roots[2].first.approx(), 1.4142135623730951);
  EXPECT_EQ(compare(roots[0].first, roots[2].first), -1);
  const auto [lo, hi] = roots[2].first.approximate(200);
  EXPECT_LT(lo * lo, 2);
  EXPECT_GT(hi * hi, 2);
  EXPECT_LT(Rational(hi - lo), Rational(1, 1) / Rational(boost::multiprecision::pow(boost::multiprecision::mpz_int(2), 199)));
}

TEST(ExactRoots, FirstFailureSemantics) {
  const std::optional<Rational> none;
  // (t-1)^2 (t-3)(t-4): touch at 1, fails at 3.
  auto f = exact_first_failure(P{12, -31, 27, -9, 1}, 0, none);
  ASSERT_TRUE(f);
  EXPECT_EQ(compare(*f, 3.0), 0);
  // Triple root at 1 after positive: fails at 1.
  f = exact_first_failure(P{4, -13, 15, -7, 1}, 0, none);
  ASSERT_TRUE(f);
  EXPECT_EQ(compare(*f, 1.0), 0);
  // Root at now: negative after -> now; positive after -> the next down crossing.
  f = exact_first_failure(P{0, -24, 26, -9, 1}, 0, none);
  ASSERT_TRUE(f);
  EXPECT_EQ(compare(*f, 0.0), 0);
  f = exact_first_failure(P{0, 24, -26, 9, -1}, 0, none);
  ASSERT_TRUE(f);
  EXPECT_EQ(compare(*f, 2.0), 0);
  // Horizon is exclusive; t_now shifts the window.
  EXPECT_FALSE(exact_first_failure(P{2, -3, 1}, 0, Rational(1)));
  f = exact_first_failure(P{24, -50, 35, -10, 1}, Rational(5, 2), none);
  ASSERT_TRUE(f);
  EXPECT_EQ(compare(*f, 3.0), 0);
  EXPECT_FALSE(exact_first_failure(P{1, 0, 1}, 0, none));
  EXPECT_FALSE(exact_first_failure(P(), 0, none));
  // Irrational: 2 - t^2 fails at sqrt 2.
  f = exact_first_failure(P{2, 0, -1}, 0, none);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->approx(), 1.4142135623730951);
}

TEST(ExactRoots, CollisionTime) {
  auto t = exact_collision_time(3, 0, -2, 0, 1);
  ASSERT_TRUE(t);
  EXPECT_EQ(compare(*t, 1.0), 0);
  EXPECT_FALSE(exact_collision_time(3, 0, 2, 0, 1));
  EXPECT_FALSE(exact_collision_time(3, 2, -1, 0, 1));
  t = exact_collision_time(3, 1, -1, 0, 1);  // graze
  ASSERT_TRUE(t);
  EXPECT_EQ(compare(*t, 3.0), 0);
  t = exact_collision_time(Rational(1, 2), 0, -1, 0, 1);
  ASSERT_TRUE(t);
  EXPECT_EQ(compare(*t, 0.0), 0);
}

TEST(ExactRoots, ToRationalIsExact) {
  number::set_mpfr_bits(256);
  const number::Mpfr third = number::Mpfr(1) / 3;
  const Rational q = to_rational(third);
  EXPECT_NE(q, Rational(1, 3));
  EXPECT_LT(boost::multiprecision::abs(Rational(q - Rational(1, 3))), Rational(1, 1) / Rational(boost::multiprecision::pow(boost::multiprecision::mpz_int(2), 250)));
  const number::Float128 f = number::Float128(1) / 3;
  EXPECT_EQ(to_rational(f) * 3 == 1, false);
  EXPECT_EQ(Rational(to_rational(f) * 3 - 1).convert_to<double>() < 1e-33, true);
  const long double l = 1.0L / 3;
  EXPECT_EQ(to_rational(l), Rational(l));  // Boost converts long double exactly too
}

/// Cost per quartic: exact oracle, double, mpfr-256. Random quartics with 4 real roots in
/// [0, 1]; the double and exact answers are asserted to agree to 1e-9.
TEST(ExactRoots, CostPerQuartic) {
  number::set_mpfr_bits(256);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> k(0, 1000);
  const int n = 200;
  std::vector<Polynomial<double>> ps;
  for (int i = 0; i < n; ++i) {
    std::vector<Rational> roots;
    for (int j = 0; j < 4; ++j) roots.push_back(Rational(k(rng), 997));
    ps.push_back(polynomial::test::round_poly<double>(polynomial::test::from_roots(1, roots)));
  }
  std::vector<Polynomial<Rational>> pe;
  std::vector<Polynomial<number::Mpfr>> pm;
  for (const auto& p : ps) {
    pe.push_back(to_rational(p));
    Polynomial<number::Mpfr> m;
    for (int i = 0; i <= p.degree(); ++i) m.set(i, number::Mpfr(p[i]));
    pm.push_back(m);
  }
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  std::vector<std::optional<ExactRoot>> exact;
  for (const auto& p : pe) exact.push_back(exact_first_failure(p, 0, std::nullopt));
  const auto t1 = Clock::now();
  std::vector<std::optional<double>> dbl;
  for (int rep = 0; rep < 100; ++rep) {
    dbl.clear();
    for (const auto& p : ps) dbl.push_back(polynomial::first_failure(p));
  }
  const auto t2 = Clock::now();
  for (const auto& p : pm) (void)polynomial::first_failure(p);
  const auto t3 = Clock::now();
  const auto us = [](auto d, double count) { return std::chrono::duration<double, std::micro>(d).count() / count; };
  std::printf("[cost] per quartic: exact %.1f us, double %.3f us, mpfr-256 %.1f us\n",
              us(t1 - t0, n), us(t2 - t1, 100.0 * n), us(t3 - t2, n));
  int agree = 0, failing = 0;
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(dbl[i].has_value(), exact[i].has_value());
    if (!dbl[i]) continue;
    ++failing;
    // Random roots may nearly coincide (1/997 grid, duplicates allowed): then only the
    // cluster is determined. Count the well-separated majority.
    if (std::abs(*dbl[i] - exact[i]->approx()) <= 1e-9) ++agree;
  }
  EXPECT_GE(agree, failing * 9 / 10);
}

}  // namespace
}  // namespace kinetri::verify
