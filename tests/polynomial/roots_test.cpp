// Adversarial cases for first_failure and collision_time, for every floating T; answers
// known in closed form (exactly representable coefficients, so the exact root is known).
#include "kinetri/polynomial/roots.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace kinetri::polynomial {
namespace {

template <class T>
class RootsTest : public ::testing::Test {
 protected:
  void SetUp() override { number::set_mpfr_bits(256); }
  static T eps() { return detail::unit_roundoff<T>() * T(2); }
  /// |got - want| <= k eps max(1, |want|).
  static void expect_near(const std::optional<T>& got, double want, double k, const char* what) {
    ASSERT_TRUE(got.has_value()) << what;
    const T w(want);
    const T scale = w > T(1) ? w : T(1);
    const T err = number::NumberTraits<T>::abs(T(*got - w));
    EXPECT_TRUE(err <= T(k) * eps() * scale)
        << what << ": got " << number::to_double(*got) << " want " << want << " ("
        << number::NumberTraits<T>::name() << ")";
  }
  static Polynomial<T> poly(std::initializer_list<double> c) {
    Polynomial<T> p;
    int i = 0;
    for (double x : c) p.set(i++, T(x));
    return p;
  }
};

using FloatTypes = ::testing::Types<double, long double, number::Float128, number::Mpfr>;
TYPED_TEST_SUITE(RootsTest, FloatTypes);

TYPED_TEST(RootsTest, SimpleRootsFailAtTheFirstDownCrossing) {
  using T = TypeParam;
  // (t-1)(t-2)(t-3)(t-4): positive at 0, negative on (1, 2).
  this->expect_near(first_failure(this->poly({24, -50, 35, -10, 1})), 1.0, 64, "quartic");
  // -(t-1)(t-2)(t-3): positive at 0, fails at 1.
  this->expect_near(first_failure(this->poly({6, -11, 6, -1})), 1.0, 64, "cubic");
  // (t-1)(t-2)(t-3): negative at 0 already: fails now.
  EXPECT_TRUE(first_failure(this->poly({-6, 11, -6, 1})) == std::optional<T>(T(0)));
  // Starting later: from t_now = 1.5 the quartic is negative: fails at 1.5 itself; from
  // 2.5 it is positive until 3.
  EXPECT_TRUE(first_failure(this->poly({24, -50, 35, -10, 1}), T(1.5), std::optional<T>()) ==
              std::optional<T>(T(1.5)));
  this->expect_near(first_failure(this->poly({24, -50, 35, -10, 1}), T(2.5), std::optional<T>()),
                    3.0, 64, "from 2.5");
  // Linear and quadratic closed forms.
  this->expect_near(first_failure(this->poly({3, -2})), 1.5, 4, "linear");
  this->expect_near(first_failure(this->poly({2, -3, 1})), 1.0, 4, "quadratic");
  EXPECT_FALSE(first_failure(this->poly({2, 3, 1})).has_value());  // roots -1, -2
  EXPECT_FALSE(first_failure(this->poly({1, 0, 1, 0, 1})).has_value());  // no real roots
}

TYPED_TEST(RootsTest, DoubleRootIsATouchNotAFailure) {
  // (t-1)^2 (t-3)(t-4) = t^4 - 9t^3 + 27t^2 - 31t + 12: touches 0 at 1, fails at 3.
  this->expect_near(first_failure(this->poly({12, -31, 27, -9, 1})), 3.0, 64, "touch then fail");
  // (t-1)^2 (t^2 + 1): a touch and nothing else.
  EXPECT_FALSE(first_failure(this->poly({1, -2, 2, -2, 1})).has_value());
  // Quadratic touch (t-1)^2 and cubic touch (t-1)^2 (t+2).
  EXPECT_FALSE(first_failure(this->poly({1, -2, 1})).has_value());
  EXPECT_FALSE(first_failure(this->poly({2, -3, 0, 1})).has_value());
  // (t-0.75)^2 (t-2)^2: two touches.
  EXPECT_FALSE(first_failure(this->poly({2.25, -8.25, 10.5625, -5.5, 1})).has_value());
}

TYPED_TEST(RootsTest, TripleRootFails) {
  using T = TypeParam;
  // (t-1)^3 (t-4) = t^4 - 7t^3 + 15t^2 - 13t + 4: positive at 0, negative after 1. A
  // triple root moves by eps^(1/3) under rounding: assert that scale.
  const std::optional<T> t = first_failure(this->poly({4, -13, 15, -7, 1}));
  ASSERT_TRUE(t.has_value());
  const double tol = 8 * std::cbrt(number::to_double(this->eps()) * 40);
  EXPECT_NEAR(number::to_double(*t), 1.0, tol);
  // -(t-1)^3: positive before 1, negative after.
  const std::optional<T> c = first_failure(this->poly({1, -3, 3, -1}));
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(number::to_double(*c), 1.0, tol);
}

TYPED_TEST(RootsTest, RootExactlyAtNow) {
  using T = TypeParam;
  // t (t-2)(t-3)(t-4): zero at 0 and negative just after: fails now, exactly 0.
  EXPECT_TRUE(first_failure(this->poly({0, -24, 26, -9, 1})) == std::optional<T>(T(0)));
  // -t (t-2)(t-3)(t-4): zero at 0, positive just after: no event at 0, fails at 2.
  this->expect_near(first_failure(this->poly({0, 24, -26, 9, -1})), 2.0, 64, "after now");
  // t^2 (t - 1) * -1 = -t^3 + t^2: double root at now, positive after, fails at 1.
  this->expect_near(first_failure(this->poly({0, 0, 1, -1})), 1.0, 64, "double at now");
  // -t^3 (triple root at now, negative after): fails now.
  EXPECT_TRUE(first_failure(this->poly({0, 0, 0, -1})) == std::optional<T>(T(0)));
  // Contact certificate touching at now and separating: t^2 + t: no event.
  EXPECT_FALSE(first_failure(this->poly({0, 1, 1})).has_value());
  // The zero polynomial never fails.
  EXPECT_FALSE(first_failure(Polynomial<T>()).has_value());
}

TYPED_TEST(RootsTest, VanishingLeadingCoefficientsReduceTheDegree) {
  using T = TypeParam;
  Polynomial<T> p = this->poly({2, -3, 1, 0, 0});
  EXPECT_EQ(p.degree(), 2);
  this->expect_near(first_failure(p), 1.0, 4, "degree 2 stored as 4");
  // A cubic whose leading coefficient is cancelled by subtraction.
  const Polynomial<T> a = this->poly({3, -2, 0, 5}), b = this->poly({0, 0, 0, 5});
  this->expect_near(first_failure(a - b), 1.5, 4, "cancelled cubic");
  EXPECT_TRUE(first_failure(this->poly({-1, 0, 0, 0, 0})) == std::optional<T>(T(0)));
  EXPECT_FALSE(first_failure(this->poly({1, 0, 0, 0, 0})).has_value());
}

TYPED_TEST(RootsTest, HorizonIsHalfOpen) {
  using T = TypeParam;
  const Polynomial<T> p = this->poly({24, -50, 35, -10, 1});
  EXPECT_FALSE(first_failure(p, T(0), std::optional<T>(T(0.5))).has_value());
  EXPECT_FALSE(first_failure(p, T(0), std::optional<T>(T(1))).has_value());
  this->expect_near(first_failure(p, T(0), std::optional<T>(T(1.25))), 1.0, 64, "inside");
  EXPECT_FALSE(first_failure(this->poly({2, -3, 1}), T(0), std::optional<T>(T(1))).has_value());
  EXPECT_FALSE(first_failure(this->poly({3, -2}), T(0), std::optional<T>(T(1.5))).has_value());
  // Empty window.
  EXPECT_FALSE(first_failure(this->poly({-1}), T(2), std::optional<T>(T(2))).has_value());
}

TEST(RootsExtreme, CoefficientMagnitudesFrom1em300To1e300) {
  for (double s : {1e-300, 1e-200, 1e-30, 1.0, 1e30, 1e200, 1e300}) {
    // s (t-1)(t-2)(t-3)(t-4) in double: s * 50 overflows nothing once normalized; without
    // the power-of-two scaling b^2 and Horner overflow (1e300) or underflow (1e-300).
    Polynomial<double> p{24 * s / 50, -s, 35 * s / 50, -10 * s / 50, s / 50};
    const auto t = first_failure(p);
    ASSERT_TRUE(t.has_value()) << s;
    EXPECT_NEAR(*t, 1.0, 1e-12) << s;
    Polynomial<double> q{2 * s, -3 * s, s};
    ASSERT_TRUE(first_failure(q).has_value()) << s;
    EXPECT_NEAR(*first_failure(q), 1.0, 1e-15) << s;
    Polynomial<double> c{s, -3 * s, 3 * s, -s};  // -s (t-1)^3
    ASSERT_TRUE(first_failure(c).has_value()) << s;
    EXPECT_NEAR(*first_failure(c), 1.0, 1e-4) << s;
  }
  // Mixed magnitudes: 1e-300 t^2 - 1e300 t + 1e300 has roots near 1 and 1e600; after
  // normalization the t^2 term is below double's range and flushes: the root near 1 stays.
  const auto m = first_failure(Polynomial<double>{1e300, -1e300, 1e-300});
  ASSERT_TRUE(m.has_value());
  EXPECT_NEAR(*m, 1.0, 1e-15);
  // 1e-300 - 1e300 t: the root 1e-600 rounds to 0 in double: fails now.
  EXPECT_EQ(first_failure(Polynomial<double>{1e-300, -1e300}), std::optional<double>(0.0));
  // 1e300 - 1e-300 t: the root 1e600 is beyond double: never within T's range.
  EXPECT_FALSE(first_failure(Polynomial<double>{1e300, -1e-300}).has_value());
  // -1e-300 t^3 + 1e300 with the t^3 term flushed: a positive constant.
  EXPECT_FALSE(first_failure(Polynomial<double>{1e300, 0, 0, -1e-300}).has_value());
  // A quartic with a tiny but representable leading coefficient: 1e-20 t^4 - t + 1 has
  // a root just above 1 and a far one near 4.6e6.
  const auto f = first_failure(Polynomial<double>{1, -1, 0, 0, 1e-20});
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(*f, 1.0, 1e-15);
}

TEST(RootsExtreme, ClusteredRootsGiveTheFirstCluster) {
  // (t-1)(t-1-e)(t-1-2e)(t-3), e = 1e-12, rounded to double: the three roots near 1 are
  // inside the rounding noise; the answer must be in the cluster, not at 3.
  const double e = 1e-12;
  const double r1 = 1, r2 = 1 + e, r3 = 1 + 2 * e;
  const double e1 = r1 + r2 + r3, e2 = r1 * r2 + r1 * r3 + r2 * r3, e3 = r1 * r2 * r3;
  // prod (t - ri) = t^3 - e1 t^2 + e2 t - e3; times (t - 3).
  Polynomial<double> cubic{-e3, e2, -e1, 1};
  Polynomial<double> p = cubic * Polynomial<double>{-3, 1};
  const auto t = first_failure(p);
  ASSERT_TRUE(t.has_value());
  EXPECT_LT(std::abs(*t - 1), 1e-4);
}

TYPED_TEST(RootsTest, CollisionTimeClosedForm) {
  using T = TypeParam;
  // Head-on: gap 3 - 1 = 2 at closing speed 2: t = 1.
  this->expect_near(collision_time(T(3), T(0), T(-2), T(0), T(1)), 1.0, 4, "head-on");
  // Receding and parallel: none.
  EXPECT_FALSE(collision_time(T(3), T(0), T(2), T(0), T(1)).has_value());
  EXPECT_FALSE(collision_time(T(3), T(0), T(0), T(1), T(1)).has_value());
  // Missing: passes at distance 2 > sigma = 1.
  EXPECT_FALSE(collision_time(T(3), T(2), T(-1), T(0), T(1)).has_value());
  // Grazing: passes at distance exactly 1: touching time 3.
  this->expect_near(collision_time(T(3), T(1), T(-1), T(0), T(1)), 3.0, 4, "graze");
  // In contact and approaching: now. Overlapping and approaching: now.
  EXPECT_TRUE(collision_time(T(1), T(0), T(-1), T(0), T(1)) == std::optional<T>(T(0)));
  EXPECT_TRUE(collision_time(T(0.5), T(0), T(-1), T(0), T(1)) == std::optional<T>(T(0)));
  // In contact and separating: none.
  EXPECT_FALSE(collision_time(T(1), T(0), T(1), T(0), T(1)).has_value());
}

TEST(RootsExtreme, CollisionTimeNearContactIsLimitedByTheGapCancellation) {
  // Gap 1e-10 head-on at speed 1, sigma 1: t = gap. c = |dx|^2 - sigma^2 cancels, so the
  // relative error is about u (|dx|^2 + sigma^2) / c (4e-7 here), not u: see docs/roots.md.
  const double dx = 1 + 1e-10;
  const auto t = collision_time(dx, 0.0, -1.0, 0.0, 1.0);
  ASSERT_TRUE(t.has_value());
  const double gap = dx - 1;                 // exact (Sterbenz); t_exact = gap
  const double c = (dx - 1) * (dx + 1);      // the gap's square difference, to ~2u
  const double bound = 8 * 0x1p-53 * (dx * dx + 1) / c;
  EXPECT_LE(std::abs(*t - gap), bound * gap);
}

}  // namespace
}  // namespace kinetri::polynomial
