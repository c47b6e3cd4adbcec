// The certificate builders must equal the static determinants of the moved discs at
// every t, exactly (Rational), and round consistently for double.
#include "kinetri/polynomial/certificates.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "kinetri/geometry/predicates.hpp"

namespace kinetri::polynomial {
namespace {

using number::Rational;

Rational small_rational() { return Rational(*rc::gen::inRange(-1000, 1001), *rc::gen::inRange(1, 64)); }

MovingDisc<Rational> random_disc() {
  return MovingDisc<Rational>{small_rational(), small_rational(), small_rational(),
                              small_rational(), Rational(*rc::gen::inRange(1, 200), 1000)};
}

geometry::Disc<Rational> at(const MovingDisc<Rational>& d, const Rational& t) {
  return geometry::Disc<Rational>{d.x + d.vx * t, d.y + d.vy * t, d.r};
}

RC_GTEST_PROP(CertificatesProp, PowerPolynomialIsTheMovedPowerDeterminant, ()) {
  const auto p = random_disc(), q = random_disc(), r = random_disc(), s = random_disc();
  const Polynomial<Rational> cert = power_polynomial(p, q, r, s);
  RC_ASSERT(cert.degree() <= 4);
  for (int k = 0; k < 3; ++k) {
    const Rational t = small_rational();
    RC_ASSERT(cert(t) == geometry::power_determinant(at(p, t), at(q, t), at(r, t), at(s, t)));
  }
}

RC_GTEST_PROP(CertificatesProp, OrientPolynomialIsTheMovedOrientation, ()) {
  const auto a = random_disc(), b = random_disc(), c = random_disc();
  const Polynomial<Rational> cert = orient_polynomial(a, b, c);
  RC_ASSERT(cert.degree() <= 2);
  for (int k = 0; k < 3; ++k) {
    const Rational t = small_rational();
    const auto A = at(a, t), B = at(b, t), C = at(c, t);
    RC_ASSERT(cert(t) == (B.x - A.x) * (C.y - A.y) - (B.y - A.y) * (C.x - A.x));
    RC_ASSERT(number::sign_of(cert(t)) == geometry::orient2d(A, B, C));
  }
}

RC_GTEST_PROP(CertificatesProp, ContactPolynomialIsTheMovedGap, ()) {
  const auto a = random_disc(), b = random_disc();
  const Polynomial<Rational> cert = contact_polynomial(a, b);
  RC_ASSERT(cert.degree() <= 2);
  const Rational t = small_rational();
  const auto A = at(a, t), B = at(b, t);
  const Rational dx = A.x - B.x, dy = A.y - B.y, sigma = a.r + b.r;
  RC_ASSERT(cert(t) == dx * dx + dy * dy - sigma * sigma);
}

TEST(Certificates, DiscsOnACommonPowerCircleGiveAZeroConstantTerm) {
  // Unit-radius-0 points on the unit circle: cocircular at t = 0; s then moves outward,
  // so the determinant (positive iff s is inside) becomes negative.
  const MovingDisc<Rational> p{1, 0, 0, 0, 0}, q{0, 1, 0, 0, 0}, r{-1, 0, 0, 0, 0}, s{0, -1, 0, -1, 0};
  const Polynomial<Rational> cert = power_polynomial(p, q, r, s);
  EXPECT_EQ(cert[0], 0);
  EXPECT_EQ(sign_after(cert, Rational(0)), Sign::negative);
  // Moving inward instead makes it positive (s inside: illegal edge).
  const MovingDisc<Rational> s_in{0, -1, 0, 1, 0};
  EXPECT_EQ(sign_after(power_polynomial(p, q, r, s_in), Rational(0)), Sign::positive);
}

TEST(Certificates, DoubleBuildersMatchTheStaticDeterminantAtTimeZero) {
  const MovingDisc<double> p{0.1, 0.2, 1.5, -0.5, 0.01}, q{0.7, 0.25, 0, 0, 0.02},
      r{0.3, 0.9, -1, 0.25, 0.015}, s{0.45, 0.5, 0.125, 0.5, 0.01};
  const auto d = [](const MovingDisc<double>& m) { return geometry::Disc<double>{m.x, m.y, m.r}; };
  // At t = 0 the polynomial's constant term is computed by the same expression tree.
  EXPECT_EQ(power_polynomial(p, q, r, s)[0], geometry::power_determinant(d(p), d(q), d(r), d(s)));
}

}  // namespace
}  // namespace kinetri::polynomial
