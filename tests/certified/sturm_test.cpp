// The engine's exact fallback (polynomial/sturm.hpp, Sturm sequences over GMP rationals)
// against CGAL's algebraic kernel: first failures with both semantics, exact comparisons
// (equal roots of different polynomials included), directed rounding to doubles.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "certified/recount.hpp"
#include "kinetri/polynomial/sturm.hpp"

namespace kinetri::certified_test {
namespace {

using polynomial::ExactTime;

/// The CGAL time is inside t's interval (equal to it for a point).
bool inside(const ExactTime& t, const Algebraic& r) {
  if (t.is_point) return cmp(r, point(t.lo)) == 0;
  return cmp(point(t.lo), r) < 0 && cmp(r, point(t.hi)) < 0;
}

/// lead * prod (t - r_i).
RPoly from_roots(const Rational& lead, const std::vector<Rational>& roots) {
  RPoly p = RPoly::constant(lead);
  for (const Rational& r : roots) p = p * RPoly::linear(-r, Rational(1));
  return p;
}

/// Random polynomials of degree <= 4 that exercise the degenerate cases: small integer
/// roots (repeated ones, roots at t0), irreducible quadratic factors, or random integer
/// coefficients.
RPoly random_polynomial(std::mt19937_64& rng) {
  const auto small = [&] { return Rational(static_cast<int>(rng() % 9) - 4, 1 + static_cast<int>(rng() % 3)); };
  switch (rng() % 3) {
    case 0: {
      std::vector<Rational> roots;
      const int n = 1 + static_cast<int>(rng() % 4);
      for (int i = 0; i < n; ++i) roots.push_back(small());
      return from_roots(rng() % 2 ? Rational(1) : Rational(-3, 2), roots);
    }
    case 1: {
      // (t^2 + c) times a linear or quadratic factor: complex pairs, touches for c = 0.
      const Rational c = Rational(static_cast<int>(rng() % 5) - 1, 4);
      RPoly q{c, Rational(0), Rational(1)};
      return q * from_roots(Rational(1), {small(), small()});
    }
    default: {
      RPoly p;
      for (int i = 0; i <= 4; ++i) p.set(i, Rational(static_cast<int>(rng() % 21) - 10));
      return p;
    }
  }
}

TEST(Sturm, FirstFailureAgreesWithCgal) {
  std::mt19937_64 rng(11);
  int roots = 0, points = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const RPoly p = random_polynomial(rng);
    const Rational t0(static_cast<int>(rng() % 13) - 6, 1 + static_cast<int>(rng() % 4));
    for (const bool flipped : {false, true}) {
      const std::optional<ExactTime> mine = polynomial::exact_failure(p, t0, flipped);
      const std::optional<Algebraic> cgal = failure(p, t0, flipped);
      ASSERT_EQ(mine.has_value(), cgal.has_value()) << "trial " << trial << " flipped " << flipped;
      if (!mine) continue;
      ASSERT_TRUE(inside(*mine, *cgal)) << "trial " << trial << " flipped " << flipped;
      if (!mine->is_point) {
        ++roots;
        // The interval's ends are not roots and the square-free polynomial changes sign.
        ASSERT_LT(to_int(number::sign_of(mine->s(mine->lo))) * to_int(number::sign_of(mine->s(mine->hi))), 0);
      } else {
        ++points;
      }
    }
  }
  std::cout << "[sturm] " << roots << " isolated roots and " << points << " rational points agree with CGAL\n";
  EXPECT_GT(roots, 1000);
  EXPECT_GT(points, 300);
}

TEST(Sturm, DoublePolynomialsLikeTheEngines) {
  // Dyadic coefficients spread over many binades with clustered roots, as certificates of
  // doubles have: the double-guided isolation must agree with CGAL.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 1500; ++trial) {
    const double scale = std::ldexp(1.0, static_cast<int>(rng() % 60) - 30);
    std::vector<Rational> r;
    const double base = std::fabs(U(rng)) * scale;
    for (int i = 0; i < 4; ++i)
      r.emplace_back(base * (1 + (rng() % 3 == 0 ? std::ldexp(U(rng), -40) : U(rng))));
    const RPoly p = from_roots(Rational(U(rng) + 2), r);
    for (const bool flipped : {false, true}) {
      const std::optional<ExactTime> mine = polynomial::exact_failure(p, Rational(0), flipped);
      const std::optional<Algebraic> cgal = failure(p, Rational(0), flipped);
      ASSERT_EQ(mine.has_value(), cgal.has_value()) << trial;
      if (mine) { ASSERT_TRUE(inside(*mine, *cgal)) << trial; }
    }
  }
}

TEST(Sturm, CompareAgreesWithCgalEqualRootsIncluded) {
  std::mt19937_64 rng(13);
  int equal = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    // Two polynomials sharing a factor half of the time: equal roots from different
    // polynomials (gcd detection), or roots 2^-60 apart (refinement).
    const Rational shared(static_cast<int>(rng() % 7) - 3, 1 + static_cast<int>(rng() % 5));
    const RPoly common = rng() % 2 ? RPoly{Rational(-2), Rational(0), Rational(1)} : RPoly::linear(-shared, Rational(1));
    const RPoly a = common * RPoly::linear(Rational(static_cast<int>(rng() % 5)), Rational(1));
    const Rational nudge = rng() % 3 == 0 ? Rational(std::ldexp(1.0, -60)) : Rational(0);
    const RPoly b = (rng() % 2 ? common : RPoly::linear(-(shared + nudge), Rational(1))) *
                    RPoly{Rational(3), Rational(static_cast<int>(rng() % 3)), Rational(1)};
    const Rational t0(-4);
    std::optional<ExactTime> ta = polynomial::exact_failure(a, t0, false);
    std::optional<ExactTime> tb = polynomial::exact_failure(-b, t0, false);
    const std::optional<Algebraic> ca = failure(a, t0, false), cb = failure(-b, t0, false);
    ASSERT_EQ(ta.has_value(), ca.has_value());
    ASSERT_EQ(tb.has_value(), cb.has_value());
    if (!ta || !tb) continue;
    const int mine = polynomial::compare(*ta, *tb);
    ASSERT_EQ(mine, cmp(*ca, *cb)) << trial;
    equal += mine == 0;
    // Refinement keeps the intervals valid.
    ASSERT_TRUE(inside(*ta, *ca));
    ASSERT_TRUE(inside(*tb, *cb));
  }
  std::cout << "[sturm] " << equal << " exactly equal pairs among 2000\n";
  EXPECT_GT(equal, 100);
}

TEST(Sturm, DirectedRounding) {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 20000; ++trial) {
    const double d = std::ldexp(static_cast<double>(rng() >> 11), static_cast<int>(rng() % 200) - 150);
    const Rational q = Rational(d) + (Rational(static_cast<long>(rng() % 2000) - 1000) / Rational(1e6)) * Rational(d) *
                                         (rng() % 4 == 0 ? Rational(0) : Rational(std::ldexp(1.0, -50)));
    const double lo = polynomial::round_down(q), hi = polynomial::round_up(q);
    ASSERT_LE(Rational(lo), q);
    ASSERT_GE(Rational(hi), q);
    ASSERT_GT(Rational(std::nextafter(lo, INFINITY)), q);
    ASSERT_LT(Rational(std::nextafter(hi, -INFINITY)), q);
    if (Rational(lo) == q) { ASSERT_EQ(lo, hi); }
  }
}

}  // namespace
}  // namespace kinetri::certified_test
