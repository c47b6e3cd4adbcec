#include "kinetri/polynomial/polynomial.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

namespace kinetri::polynomial {
namespace {

using number::Rational;
using P = Polynomial<Rational>;

TEST(Polynomial, DegreeFollowsTheHighestNonzeroCoefficient) {
  EXPECT_EQ(P().degree(), -1);
  EXPECT_TRUE(P().is_zero());
  EXPECT_EQ((P{1, 2, 0, 0}).degree(), 1);
  const P a{1, 2, 3}, b{0, 0, 3};
  EXPECT_EQ((a - b).degree(), 1);  // cancelling leading coefficients lower the degree
  EXPECT_EQ((a - a).degree(), -1);
  P c{1};
  c.set(4, Rational(5));
  EXPECT_EQ(c.degree(), 4);
  c.set(4, Rational(0));
  EXPECT_EQ(c.degree(), 0);
}

TEST(Polynomial, ProductAboveDegreeFourThrows) {
  const P a{1, 1, 1}, b{1, 0, 0, 1};
  EXPECT_THROW(a * b, std::length_error);
  EXPECT_EQ((a * a).degree(), 4);
  EXPECT_THROW((P{1, 2, 3, 4, 5, 6}), std::length_error);
}

TEST(Polynomial, HornerAndDerivativeOnAKnownCubic) {
  const P p{-6, 11, -6, 1};  // (t-1)(t-2)(t-3)
  EXPECT_EQ(p(Rational(1)), 0);
  EXPECT_EQ(p(Rational(4)), 6);
  EXPECT_EQ(p.derivative(), (P{11, -12, 3}));
  EXPECT_EQ(p.derivative().derivative().derivative(), (P{6}));
}

TEST(Polynomial, SignAfterAndBeforeUseTheFirstNonzeroDerivative) {
  const P triple{-1, 3, -3, 1};  // (t-1)^3
  EXPECT_EQ(sign_after(triple, Rational(1)), Sign::positive);
  EXPECT_EQ(sign_before(triple, Rational(1)), Sign::negative);
  const P touch{1, -2, 1};  // (t-1)^2
  EXPECT_EQ(sign_after(touch, Rational(1)), Sign::positive);
  EXPECT_EQ(sign_before(touch, Rational(1)), Sign::positive);
  const P down{0, -1, 5};  // fails right after 0
  EXPECT_EQ(sign_after(down, Rational(0)), Sign::negative);
  EXPECT_EQ(sign_after(P(), Rational(0)), Sign::zero);
}

P random_poly(int deg) {
  P p;
  for (int i = 0; i <= deg; ++i) p.set(i, Rational(*rc::gen::inRange(-50, 51), *rc::gen::inRange(1, 9)));
  return p;
}

RC_GTEST_PROP(PolynomialProp, ArithmeticAgreesWithEvaluation, ()) {
  const P a = random_poly(*rc::gen::inRange(0, 3)), b = random_poly(*rc::gen::inRange(0, 2));
  const Rational t(*rc::gen::inRange(-100, 101), *rc::gen::inRange(1, 17));
  RC_ASSERT((a + b)(t) == a(t) + b(t));
  RC_ASSERT((a - b)(t) == a(t) - b(t));
  RC_ASSERT((a * b)(t) == a(t) * b(t));
  RC_ASSERT((Rational(3) * a)(t) == 3 * a(t));
  // The derivative is the limit of difference quotients: check it on p = a*b exactly via
  // the product rule.
  RC_ASSERT((a * b).derivative() == a.derivative() * b + a * b.derivative());
}

RC_GTEST_PROP(PolynomialProp, SignAfterMatchesASmallStep, ()) {
  const P p = random_poly(*rc::gen::inRange(0, 5));
  const Rational t0(*rc::gen::inRange(-20, 21), *rc::gen::inRange(1, 5));
  // Make t0 a root sometimes, of random multiplicity.
  const int mult = *rc::gen::inRange(0, 3);
  P q = p;
  for (int i = 0; i < mult && q.degree() < 4; ++i) q = q * P{-t0, 1};
  const Sign s = sign_after(q, t0);
  if (q.is_zero()) {
    RC_ASSERT(s == Sign::zero);
    return;
  }
  // Coefficients are bounded, so a tiny enough step stays before the next root.
  const Rational h(1, 1000000000);
  RC_ASSERT(number::sign_of(q(t0 + h * h)) == s);
  RC_ASSERT(number::sign_of(q(t0 - h * h)) == sign_before(q, t0));
}

}  // namespace
}  // namespace kinetri::polynomial
