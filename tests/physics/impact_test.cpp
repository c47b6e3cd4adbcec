// The impact law (src/kinetri/physics/impact.hpp) on chosen cases, for double, long double,
// float128 and mpfr-256: the special cases of the law, the sign conventions checked
// against positions and material-point velocities computed here, both branches, the
// frictionless path against the engine's old formula, and walls. docs/physics.md,
// "Impact law", derives what each test expects.
#include "kinetri/physics/impact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <type_traits>
#include <utility>

namespace kinetri::physics {
namespace {

using kinetic::Vec2;
using number::Float128;
using number::Mpfr;

template <class T> T eps() {
  if constexpr (std::is_same_v<T, Mpfr>) return T(std::ldexp(1.0, -number::NumberTraits<T>::digits()));
  else return T(std::ldexp(1.0, -number::NumberTraits<T>::digits));
}
template <class T> T abs_(const T& x) { return number::NumberTraits<T>::abs(x); }
template <class T> T sqrt_(const T& x) { return number::NumberTraits<T>::sqrt(x); }
template <class T> double dbl(const T& x) { return number::to_double(x); }
template <class T> T dot(const Vec2<T>& a, const Vec2<T>& b) { return a.x * b.x + a.y * b.y; }
template <class T> T cross(const Vec2<T>& a, const Vec2<T>& b) { return a.x * b.y - a.y * b.x; }
template <class T> Vec2<T> perp(const Vec2<T>& a) { return {-a.y, a.x}; }
template <class T> Vec2<T> operator+(const Vec2<T>& a, const Vec2<T>& b) { return {a.x + b.x, a.y + b.y}; }
template <class T> Vec2<T> operator-(const Vec2<T>& a, const Vec2<T>& b) { return {a.x - b.x, a.y - b.y}; }
template <class T> Vec2<T> operator*(const T& s, const Vec2<T>& a) { return {s * a.x, s * a.y}; }
template <class T> T inertia(const T& m, const T& r) { return m * r * r / T(2); }
template <class T> T energy(const Vec2<T>& v, const T& w, const T& m, const T& r) {
  return m * dot(v, v) / T(2) + inertia(m, r) * w * w / T(2);
}
/// |a - b| <= 64 eps scale (the budget of impact_prop.cpp).
template <class T> ::testing::AssertionResult close(const T& a, const T& b, const T& scale) {
  if (abs_(T(a - b)) <= T(64) * eps<T>() * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << dbl(a) << " vs " << dbl(b) << " (difference " << dbl(T(a - b))
                                       << ", scale " << dbl(scale) << ")";
}
template <class T>
bool identical(const T& a, const T& b) {
  using std::signbit;
  using boost::multiprecision::signbit;
  return a == b && signbit(a) == signbit(b);
}

/// The engine's apply_collision before the impact law existed, verbatim in its arithmetic.
template <class T>
void old_engine_collision(Body<T>& a, Body<T>& b, const Vec2<T>& d, const T& e) {
  const T dx = d.x, dy = d.y;
  const T dvx = a.v.x - b.v.x, dvy = a.v.y - b.v.y;
  const T d2 = dx * dx + dy * dy;
  const T approach = dvx * dx + dvy * dy;
  if (!(approach < T(0))) return;
  const T k = (T(1) + e) * approach / (d2 * (a.m + b.m));
  a.v.x -= k * b.m * dx;
  a.v.y -= k * b.m * dy;
  b.v.x += k * a.m * dx;
  b.v.y += k * a.m * dy;
}

/// Two discs at contact: c2 at the origin, c1 = c2 + d with |d| = r1 + r2 along (cx, cy).
template <class T>
struct Pair {
  Body<T> b1, b2;
  Vec2<T> d, n, t, c1, c2;
  Pair(Body<T> a, Body<T> b, double cx, double cy) : b1(a), b2(b) {
    const T len = sqrt_(T(T(cx) * T(cx) + T(cy) * T(cy)));
    n = {T(cx) / len, T(cy) / len};
    t = perp(n);
    d = (b1.r + b2.r) * n;
    c2 = {T(0), T(0)};
    c1 = d;
  }
  /// The contact point on the line of centres (at contact, c1 - r1 n = c2 + r2 n).
  Vec2<T> contact() const { return c2 + b2.r * n; }
  /// Tangential slip of disc 1's contact point relative to disc 2's, from the velocities of
  /// the material points there: u = v + w perp(P - c).
  T slip(const Vec2<T>& v1, const T& w1, const Vec2<T>& v2, const T& w2) const {
    const Vec2<T> u1 = v1 + w1 * perp(contact() - c1), u2 = v2 + w2 * perp(contact() - c2);
    return dot(u1 - u2, t);
  }
  T slip_before() const { return slip(b1.v, b1.w, b2.v, b2.w); }
  T slip_after(const Impact<T>& o) const { return slip(o.v1, o.w1, o.v2, o.w2); }
  T energy_before() const { return energy(b1.v, b1.w, b1.m, b1.r) + energy(b2.v, b2.w, b2.m, b2.r); }
  T energy_after(const Impact<T>& o) const {
    return energy(o.v1, o.w1, b1.m, b1.r) + energy(o.v2, o.w2, b2.m, b2.r);
  }
};

template <class T>
Body<T> body(double vx, double vy, double w, double m, double r) {
  return {{T(vx), T(vy)}, T(w), T(m), T(r)};
}

template <class T>
class ImpactTest : public ::testing::Test {
 protected:
  void SetUp() override { number::set_mpfr_bits(256); }
};
using FloatTypes = ::testing::Types<double, long double, Float128, Mpfr>;
TYPED_TEST_SUITE(ImpactTest, FloatTypes);

TYPED_TEST(ImpactTest, HeadOnEqualMassesElasticExchangeVelocities) {
  using T = TypeParam;
  // Along x the numbers are exact: d = (1, 0), both paths give exactly the swap.
  for (double mu : {0.0, 0.5}) {
    const Law<T> law{T(1), T(mu), T(0)};
    const Impact<T> o = disc_disc_impact(body<T>(-1, 0, 0, 2, 0.5), body<T>(0.5, 0, 0, 2, 0.5),
                                         Vec2<T>{T(1), T(0)}, law);
    ASSERT_TRUE(o.applied);
    EXPECT_TRUE(o.v1.x == T(0.5) && o.v1.y == T(0) && o.v2.x == T(-1) && o.v2.y == T(0)) << "mu " << mu;
    EXPECT_TRUE(o.w1 == T(0) && o.w2 == T(0) && o.jt == T(0));
    EXPECT_TRUE(o.jn == T(3));  // 2 (1.5): m (relative speed) for equal masses, e = 1
    EXPECT_TRUE(o.dissipated == T(0));
    EXPECT_EQ(o.sticking, mu > 0);  // no slip: the stick branch, with J_t = 0
  }
  // Along (3, 4) with rounding: still the swap, to rounding.
  for (double mu : {0.0, 0.5}) {
    const Pair<T> p(body<T>(0, 0, 0, 1, 0.3), body<T>(0, 0, 0, 1, 0.2), 3, 4);
    Body<T> b1 = p.b1, b2 = p.b2;
    b1.v = T(-2) * p.n;
    b2.v = T(0.5) * p.n;
    const Impact<T> o = disc_disc_impact(b1, b2, p.d, Law<T>{T(1), T(mu), T(0)});
    ASSERT_TRUE(o.applied);
    EXPECT_TRUE(close(o.v1.x, b2.v.x, T(4)) && close(o.v1.y, b2.v.y, T(4)));
    EXPECT_TRUE(close(o.v2.x, b1.v.x, T(4)) && close(o.v2.y, b1.v.y, T(4)));
    EXPECT_TRUE(close(o.w1, T(0), T(10)) && close(o.w2, T(0), T(10)));
  }
}

TYPED_TEST(ImpactTest, ElasticFrictionlessDissipatesNothing) {
  using T = TypeParam;
  const Pair<T> p(body<T>(0.7, -1.3, 5, 0.25, 0.1), body<T>(-0.4, 0.9, -3, 3.5, 0.4), -2, 1);
  const Impact<T> o = disc_disc_impact(p.b1, p.b2, p.d, Law<T>{T(1), T(0), T(0.5)});
  ASSERT_TRUE(o.applied);
  EXPECT_TRUE(o.dissipated == T(0));  // the factor 1 - e^2 is exactly 0
  EXPECT_TRUE(close(p.energy_after(o), p.energy_before(), T(p.energy_before() + p.energy_after(o))));
  EXPECT_TRUE(identical(o.w1, p.b1.w) && identical(o.w2, p.b2.w));
  EXPECT_FALSE(o.sticking);
}

TYPED_TEST(ImpactTest, FrictionlessPathIsTheOldEngineFormulaBitForBit) {
  using T = TypeParam;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1), logu(-3, 3);
  int applied = 0;
  for (int k = 0; k < 2000; ++k) {
    const double r1 = std::pow(10.0, logu(rng) / 3), r2 = std::pow(10.0, logu(rng) / 3);
    const double a = 3.14159 * u(rng);
    const Vec2<T> d{T((r1 + r2) * std::cos(a)), T((r1 + r2) * std::sin(a))};
    const Body<T> b1 = body<T>(u(rng), u(rng), u(rng), std::pow(10.0, logu(rng)), r1);
    const Body<T> b2 = body<T>(u(rng), u(rng), u(rng), std::pow(10.0, logu(rng)), r2);
    const T e(k % 5 == 0 ? 1.0 : k % 5 == 1 ? 0.0 : (u(rng) + 1) / 2);
    const Impact<T> o = disc_disc_impact(b1, b2, d, Law<T>{e, T(0), T(0.3)});
    Body<T> x = b1, y = b2;
    old_engine_collision(x, y, d, e);
    ASSERT_TRUE(identical(o.v1.x, x.v.x) && identical(o.v1.y, x.v.y) && identical(o.v2.x, y.v.x) &&
                identical(o.v2.y, y.v.y))
        << "case " << k;
    ASSERT_TRUE(identical(o.w1, b1.w) && identical(o.w2, b2.w));
    if (!o.applied) continue;
    ++applied;
    // D = m_eff (1 - e^2) g_n^2 / 2 with g_n^2 = approach^2 / d^2 (I8): recomputed here with a
    // square root, so equal to rounding only.
    const T dist = sqrt_(dot(d, d));
    const T g_n = dot(b1.v - b2.v, d) / dist, m_eff = b1.m * b2.m / (b1.m + b2.m);
    const T expected = m_eff * ((T(1) - e) * (T(1) + e)) * g_n * g_n / T(2);
    ASSERT_TRUE(close(o.dissipated, expected, expected));
    ASSERT_TRUE(close(o.jn, T(-(T(1) + e) * m_eff * g_n), T(m_eff * abs_(g_n))));
  }
  EXPECT_GT(applied, 600);  // about half approach
}

TYPED_TEST(ImpactTest, FrictionlessFixedWallIsTheOldEngineReflection) {
  using T = TypeParam;
  // The engine's old apply_wall: v_n -> -e v_n on the wall's axis, the other component kept.
  const Vec2<T> normals[4] = {{T(1), T(0)}, {T(-1), T(0)}, {T(0), T(1)}, {T(0), T(-1)}};
  for (int side = 0; side < 4; ++side) {
    const Vec2<T> n = normals[side];
    const double e = 0.37;
    Body<T> b = body<T>(0.123456789, -0.987654321, 2.5, 0.3, 0.05);
    if (!(dot(b.v, n) < T(0))) (side < 2 ? b.v.x : b.v.y) = -(side < 2 ? b.v.x : b.v.y);
    const WallImpact<T> o = disc_wall_impact(b, n, Vec2<T>{T(0), T(0)}, Law<T>{T(e), T(0), T(0)});
    ASSERT_TRUE(o.applied) << side;
    if (side < 2) EXPECT_TRUE(o.v.x == -T(e) * b.v.x && o.v.y == b.v.y) << side;
    else EXPECT_TRUE(o.v.y == -T(e) * b.v.y && o.v.x == b.v.x) << side;
    EXPECT_TRUE(identical(o.w, b.w) && o.jt == T(0) && o.wall_work == T(0) && !o.sticking);
    const T g_n = dot(b.v, n);
    EXPECT_TRUE(close(o.dissipated, T(b.m * (T(1) - T(e) * T(e)) * g_n * g_n / T(2)), o.dissipated));
  }
}

TYPED_TEST(ImpactTest, NotApproachingChangesNothing) {
  using T = TypeParam;
  const Pair<T> p(body<T>(1, 0.5, 3, 1, 0.2), body<T>(-1, 0.25, -2, 2, 0.3), 1, 0);  // receding along x
  struct Case { const char* what; Body<T> b1, b2; Vec2<T> d; };
  Body<T> tangential1 = p.b1, tangential2 = p.b2;
  tangential1.v = {T(0), T(1)};
  tangential2.v = {T(0), T(-1)};  // moving along t only: approach exactly 0
  const Case cases[] = {{"receding", p.b1, p.b2, p.d},
                        {"grazing", tangential1, tangential2, p.d},
                        {"coincident centres", p.b1, p.b2, {T(0), T(0)}}};
  for (const Case& c : cases) {
    for (double mu : {0.0, 0.8}) {
      const Impact<T> o = disc_disc_impact(c.b1, c.b2, c.d, Law<T>{T(0.5), T(mu), T(0)});
      EXPECT_FALSE(o.applied) << c.what;
      EXPECT_TRUE(identical(o.v1.x, c.b1.v.x) && identical(o.v1.y, c.b1.v.y) && identical(o.v2.x, c.b2.v.x) &&
                  identical(o.v2.y, c.b2.v.y) && identical(o.w1, c.b1.w) && identical(o.w2, c.b2.w))
          << c.what;
      EXPECT_TRUE(o.jn == T(0) && o.jt == T(0) && o.dissipated == T(0) && !o.sticking) << c.what;
    }
  }
  // Walls: leaving, and sliding along without approaching (g_n = 0), also when the wall moves.
  const Body<T> leaving = body<T>(0.3, 2, 4, 1, 0.1), along = body<T>(0.7, 0.25, 4, 1, 0.1);
  for (double mu : {0.0, 0.8}) {
    const std::pair<Body<T>, Vec2<T>> walls[] = {
        {leaving, {T(0), T(0)}}, {leaving, {T(5), T(1.5)}}, {along, {T(-3), T(0.25)}}};
    for (const auto& [b, V] : walls) {
      const WallImpact<T> o = disc_wall_impact(b, Vec2<T>{T(0), T(1)}, V, Law<T>{T(0.5), T(mu), T(0)});
      EXPECT_FALSE(o.applied);
      EXPECT_TRUE(identical(o.v.x, b.v.x) && identical(o.v.y, b.v.y) && identical(o.w, b.w));
      EXPECT_TRUE(o.jn == T(0) && o.jt == T(0) && o.dissipated == T(0) && o.wall_work == T(0) && !o.sticking);
    }
  }
}

TYPED_TEST(ImpactTest, BothBranchesOccurAndAreReported) {
  using T = TypeParam;
  // Same approach, small or large slip: the spin of disc 1 sets the slip r1 w1.
  for (double w1 : {0.5, 50.0}) {
    const Pair<T> p(body<T>(-1, 0.2, w1, 1, 0.1), body<T>(0.5, 0, 0, 2, 0.1), 1, 1);
    const Law<T> law{T(0.8), T(0.3), T(0)};
    const Impact<T> o = disc_disc_impact(p.b1, p.b2, p.d, law);
    ASSERT_TRUE(o.applied);
    const bool expect_stick = w1 < 1;
    EXPECT_EQ(o.sticking, expect_stick) << "w1 " << w1;
    EXPECT_GT(dbl(o.jn), 0);
    if (expect_stick) {
      EXPECT_TRUE(abs_(o.jt) < law.mu * o.jn);
      EXPECT_TRUE(close(p.slip_after(o), T(0), T(10)));  // beta0 = 0
    } else {
      EXPECT_TRUE(abs_(o.jt) == law.mu * o.jn);  // the friction limit, exactly
      EXPECT_EQ(o.jt > T(0), p.slip_before() < T(0));   // opposing the slip
      EXPECT_GT(dbl(abs_(p.slip_after(o))), 0.1 * dbl(abs_(p.slip_before())));  // still slipping
    }
    EXPECT_TRUE(o.dissipated > T(0));
    EXPECT_TRUE(close(T(p.energy_before() - p.energy_after(o)), o.dissipated, T(p.energy_before() * 4)));
  }
}

TYPED_TEST(ImpactTest, StickWithBeta0ZeroLeavesNoSlipAtTheContact) {
  using T = TypeParam;
  // Spins of both discs and a tangential velocity: the slip computed here from the
  // material points' velocities vanishes after. A wrong sign of r w in the law's g_t would
  // leave slip behind, so this also checks the convention of (I1).
  const Pair<T> p(body<T>(-0.3, 1.1, 7, 0.6, 0.15), body<T>(0.9, -0.2, -4, 1.7, 0.35), 2, 0.5);
  ASSERT_GT(dbl(abs_(p.slip_before())), 1.0);
  const Impact<T> o = disc_disc_impact(p.b1, p.b2, p.d, Law<T>{T(0.6), T(100), T(0)});
  ASSERT_TRUE(o.applied && o.sticking);
  EXPECT_TRUE(close(p.slip_after(o), T(0), T(20)));
  // And D's tangential part is m_t g_t^2 / 2 with the slip measured here.
  const T m_eff = p.b1.m * p.b2.m / (p.b1.m + p.b2.m), g_n = dot(p.b1.v - p.b2.v, p.n);
  const T g_t = p.slip_before();
  const T expected = m_eff * (T(1) - T(0.6) * T(0.6)) * g_n * g_n / T(2) + m_eff / T(3) * g_t * g_t / T(2);
  EXPECT_TRUE(close(o.dissipated, expected, expected));
}

TYPED_TEST(ImpactTest, Beta0MinusOneIsSmoothInTheTangentialDirection) {
  using T = TypeParam;
  // beta0 = -1: the stick test always holds and J_t = 0, so spins and tangential
  // velocities stay and the energy lost is the normal part only (I5).
  const Pair<T> p(body<T>(-0.3, 1.1, 7, 0.6, 0.15), body<T>(0.9, -0.2, -4, 1.7, 0.35), 2, 0.5);
  const Impact<T> o = disc_disc_impact(p.b1, p.b2, p.d, Law<T>{T(0.6), T(0.5), T(-1)});
  ASSERT_TRUE(o.applied);
  EXPECT_TRUE(o.sticking);
  EXPECT_TRUE(o.jt == T(0));
  EXPECT_TRUE(identical(o.w1, p.b1.w) && identical(o.w2, p.b2.w));
  EXPECT_TRUE(close(dot(o.v1, p.t), dot(p.b1.v, p.t), T(4)) && close(dot(o.v2, p.t), dot(p.b2.v, p.t), T(4)));
  EXPECT_TRUE(close(p.slip_after(o), p.slip_before(), T(10)));
  const T m_eff = p.b1.m * p.b2.m / (p.b1.m + p.b2.m), g_n = dot(p.b1.v - p.b2.v, p.n);
  const T normal_part = m_eff * (T(1) - T(0.6) * T(0.6)) * g_n * g_n / T(2);
  EXPECT_TRUE(close(o.dissipated, normal_part, normal_part));
  EXPECT_TRUE(close(T(p.energy_before() - p.energy_after(o)), o.dissipated, p.energy_before()));
}

TYPED_TEST(ImpactTest, PerfectlyRoughElasticConservesEnergy) {
  using T = TypeParam;
  // e = 1, beta0 = 1, sticking: g_n' = -g_n, g_t' = -g_t, D = 0 exactly; energy moves
  // between translation and spin.
  const Pair<T> p(body<T>(-0.3, 1.1, 7, 0.6, 0.15), body<T>(0.9, -0.2, -4, 1.7, 0.35), 2, 0.5);
  const Impact<T> o = disc_disc_impact(p.b1, p.b2, p.d, Law<T>{T(1), T(100), T(1)});
  ASSERT_TRUE(o.applied && o.sticking);
  EXPECT_TRUE(o.dissipated == T(0));
  EXPECT_TRUE(close(p.energy_after(o), p.energy_before(), p.energy_before()));
  EXPECT_TRUE(close(p.slip_after(o), T(-p.slip_before()), T(20)));
  EXPECT_GT(dbl(abs_(T(o.w1 - p.b1.w))), 1.0);  // the spins did change
}

TYPED_TEST(ImpactTest, SpinChangesAreTheImpulseMomentsAboutTheCentres) {
  using T = TypeParam;
  // From positions only: disc 1 received J = m1 (v1' - v1) at the contact point P, so
  // I1 (w1' - w1) = (P - c1) x J; disc 2 received -J = m2 (v2' - v2) there (I2). Also the
  // reported (jn, jt) are J's components in (n, t).
  for (double mu : {0.05, 5.0}) {
    const Pair<T> p(body<T>(-0.3, 1.1, 7, 0.6, 0.15), body<T>(0.9, -0.2, -4, 1.7, 0.35), 1, -3);
    const Impact<T> o = disc_disc_impact(p.b1, p.b2, p.d, Law<T>{T(0.9), T(mu), T(0.4)});
    ASSERT_TRUE(o.applied);
    EXPECT_EQ(o.sticking, mu > 1);
    const Vec2<T> j1 = p.b1.m * (o.v1 - p.b1.v), j2 = p.b2.m * (o.v2 - p.b2.v);
    const T scale(10);
    EXPECT_TRUE(close(j1.x, T(-j2.x), scale) && close(j1.y, T(-j2.y), scale));
    EXPECT_TRUE(close(dot(j1, p.n), o.jn, scale) && close(dot(j1, p.t), o.jt, scale));
    const T i1 = inertia(p.b1.m, p.b1.r), i2 = inertia(p.b2.m, p.b2.r);
    EXPECT_TRUE(close(T(i1 * (o.w1 - p.b1.w)), cross(p.contact() - p.c1, j1), scale));
    EXPECT_TRUE(close(T(i2 * (o.w2 - p.b2.w)), cross(p.contact() - p.c2, j2), scale));
    EXPECT_GT(dbl(abs_(o.jt)), 0.01);
  }
}

TYPED_TEST(ImpactTest, ConveyorFloorSpinsTheDiscUpCounterclockwise) {
  using T = TypeParam;
  // A floor moving along +x under a disc falling onto it without spin: friction on the
  // lowest point pushes along +x, its torque (0, -r) x (f, 0) = r f > 0 spins the disc
  // counterclockwise (docs/physics.md (I10)); the belt does positive work.
  const Vec2<T> n{T(0), T(1)}, V{T(2), T(0)};
  const Body<T> b = body<T>(0, -1, 0, 0.5, 0.1);
  for (double mu : {0.1, 10.0}) {
    const WallImpact<T> o = disc_wall_impact(b, n, V, Law<T>{T(0.5), T(mu), T(0)});
    ASSERT_TRUE(o.applied);
    EXPECT_EQ(o.sticking, mu > 1);
    EXPECT_GT(dbl(o.v.x), 0) << "mu " << mu;
    EXPECT_GT(dbl(o.w), 0) << "mu " << mu;
    EXPECT_TRUE(close(o.v.y, T(0.5), T(4)));  // e = 0.5 off a floor at rest vertically
    const T torque = cross(Vec2<T>{T(0), T(-b.r)}, T(b.m) * (o.v - b.v));
    EXPECT_TRUE(close(T(inertia(b.m, b.r) * o.w), torque, T(4)));
    EXPECT_GT(dbl(o.wall_work), 0);
    EXPECT_TRUE(o.dissipated > T(0));
    const T de = energy(o.v, o.w, b.m, b.r) - energy(b.v, b.w, b.m, b.r);
    EXPECT_TRUE(close(de, T(o.wall_work - o.dissipated), T(4)));
    if (o.sticking) {
      // beta0 = 0: the lowest point leaves moving with the belt, v_x + r w = V_x.
      EXPECT_TRUE(close(T(o.v.x + o.w * b.r), V.x, T(4)));  // u = v + w perp((0, -r)) = v + (w r, 0)
    }
  }
}

TYPED_TEST(ImpactTest, SpinningDiscDroppedOnAFixedFloorIsKickedAgainstItsBottomsMotion) {
  using T = TypeParam;
  // Counterclockwise spin moves the lowest point along +x; friction pushes the disc along
  // -x and slows the spin.
  const Body<T> b = body<T>(0, -1, 30, 0.5, 0.1);
  const Vec2<T> floor_normal{T(0), T(1)}, at_rest{T(0), T(0)};
  const WallImpact<T> o = disc_wall_impact(b, floor_normal, at_rest, Law<T>{T(0.7), T(0.2), T(0)});
  ASSERT_TRUE(o.applied);
  EXPECT_FALSE(o.sticking);
  EXPECT_LT(dbl(o.v.x), 0);
  EXPECT_LT(dbl(o.w), 30);
  EXPECT_GT(dbl(o.w), 0);
  EXPECT_TRUE(o.wall_work == T(0));
  EXPECT_TRUE(close(T(energy(b.v, b.w, b.m, b.r) - energy(o.v, o.w, b.m, b.r)), o.dissipated, T(4)));
}

TYPED_TEST(ImpactTest, MovingWallEnergyIsWorkMinusDissipation) {
  using T = TypeParam;
  const Vec2<T> normals[4] = {{T(1), T(0)}, {T(-1), T(0)}, {T(0), T(1)}, {T(0), T(-1)}};
  for (int side = 0; side < 4; ++side) {
    for (double mu : {0.0, 0.05, 3.0}) {
      const Vec2<T> n = normals[side];
      const Vec2<T> V = T(0.75) * n + T(-1.25) * perp(n);  // towards the disc and along itself
      Body<T> b = body<T>(0, 0, 9, 0.8, 0.05);
      b.v = T(-1.5) * n + T(0.4) * perp(n);
      const WallImpact<T> o = disc_wall_impact(b, n, V, Law<T>{T(0.6), T(mu), T(0.25)});
      ASSERT_TRUE(o.applied);
      const Vec2<T> j = b.m * (o.v - b.v);
      EXPECT_TRUE(close(o.wall_work, dot(j, V), T(10))) << side << " mu " << mu;
      const T de = energy(o.v, o.w, b.m, b.r) - energy(b.v, b.w, b.m, b.r);
      EXPECT_TRUE(close(de, T(o.wall_work - o.dissipated), T(10))) << side << " mu " << mu;
      EXPECT_TRUE(close(dot(o.v - V, n), T(T(-0.6) * dot(b.v - V, n)), T(10)));
      EXPECT_EQ(o.sticking, mu > 1);
    }
  }
}

}  // namespace
}  // namespace kinetri::physics
