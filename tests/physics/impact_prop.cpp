// Properties of the impact law (src/kinetri/physics/impact.hpp) over random impacts, for
// double, long double, float128 and mpfr-256: D >= 0 exactly, the energy balance (-D for
// two discs, W - D against a wall), linear momentum, each disc's angular momentum about
// its contact point, the slip after as the law says (measured from the material points'
// velocities), Coulomb's bound, and the frictionless path as the engine's old formula bit
// for bit. docs/physics.md, "Impact law", derives each. RC_PARAMS="max_success=100000"
// runs them longer.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <numbers>
#include <type_traits>

#include "kinetri/physics/impact.hpp"

namespace kinetri::physics {
namespace {

using kinetic::Vec2;
using number::Float128;
using number::Mpfr;

// Rounding errors are bounded by kTol eps S, S the sum of the magnitudes of the terms the
// checked quantity is computed from (docs/physics.md, end). Each checked quantity takes a
// few dozen correctly rounded operations at most; 64 leaves a margin of a few over them.
constexpr double kTol = 64;
// Checks pass RC_ASSERT a bool: decomposing a comparison of two T's would print them,
// and Boost's float formatting trips a GCC 12 -Wrestrict false positive. A failure still
// shows the generated inputs.

template <class T>
T eps() {
  if constexpr (std::is_same_v<T, Mpfr>) return T(std::ldexp(1.0, -number::NumberTraits<T>::digits()));
  else return T(std::ldexp(1.0, -number::NumberTraits<T>::digits));
}
template <class T> T abs_(const T& x) { return number::NumberTraits<T>::abs(x); }
template <class T> T dot(const Vec2<T>& a, const Vec2<T>& b) { return a.x * b.x + a.y * b.y; }
template <class T> T cross(const Vec2<T>& a, const Vec2<T>& b) { return a.x * b.y - a.y * b.x; }
template <class T> Vec2<T> perp(const Vec2<T>& a) { return {-a.y, a.x}; }
template <class T> Vec2<T> operator+(const Vec2<T>& a, const Vec2<T>& b) { return {a.x + b.x, a.y + b.y}; }
template <class T> Vec2<T> operator-(const Vec2<T>& a, const Vec2<T>& b) { return {a.x - b.x, a.y - b.y}; }
template <class T> Vec2<T> operator*(const T& s, const Vec2<T>& a) { return {s * a.x, s * a.y}; }
template <class T> T norm1(const Vec2<T>& a) { return abs_(a.x) + abs_(a.y); }
/// |a - b| <= kTol eps scale.
template <class T> bool close(const T& a, const T& b, const T& scale) {
  return abs_(T(a - b)) <= T(kTol) * eps<T>() * scale;
}
template <class T> T inertia(const T& m, const T& r) { return m * r * r / T(2); }
template <class T> T energy(const Vec2<T>& v, const T& w, const T& m, const T& r) {
  return m * dot(v, v) / T(2) + inertia(m, r) * w * w / T(2);
}

// --- generators (doubles, converted exactly to T) ---

/// Uniform in [lo, hi), whatever the test's size: rc::gen::inRange narrows its range to
/// the low end at small sizes, which would skew every distribution below.
int pick(int lo, int hi) { return *rc::gen::resize(100, rc::gen::inRange(lo, hi)); }

double uniform(double lo, double hi) {
  return lo + (hi - lo) * (pick(0, 1 << 30)) / double(1 << 30);
}
double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }
/// A velocity component of mixed scale, sometimes exactly 0.
double speed() { return pick(0, 8) == 0 ? 0.0 : uniform(-1, 1) * log_uniform(1e-2, 1e2); }
/// 1 - u 2^-k, u in [1, 2) with 30 random bits, k in [1, 52]: values next to 1 (where
/// 1 - x^2 cancels) whose squares need rounding.
double near_one() { return 1 - std::ldexp(uniform(1, 2), -pick(1, 53)); }
/// e, mu, beta0 with the end values and their neighbours weighted in (the special cases
/// of the law, and where the dissipation's factors 1 - e^2, 1 - beta0^2 are tiny).
struct LawD { double e, mu, beta0; };
LawD random_law() {
  const int pick_e = pick(0, 7), pick_mu = pick(0, 6);
  const int pick_b = pick(0, 10);
  const double e = pick_e == 0 ? 0.0 : pick_e == 1 ? 1.0 : pick_e == 2 ? near_one() : uniform(0, 1);
  const double mu = pick_mu == 0 ? 0.0 : pick_mu == 1 ? log_uniform(1e-3, 0.05) : log_uniform(0.05, 5);
  const double beta0 = pick_b == 0 ? -1.0 : pick_b == 1 ? 0.0 : pick_b == 2 ? 1.0 : pick_b == 3 ? -near_one()
                     : pick_b == 4 ? near_one() : uniform(-1, 1);
  return {e, mu, beta0};
}
struct BodyD { double vx, vy, w, m, r; };
BodyD random_body(double m, double r) {
  const double w = pick(0, 5) == 0 ? 0.0 : speed() / r;  // r w of the velocities' scale
  return {speed(), speed(), w, m, r};
}
template <class T> T to(double x) { return number::from_double<T>(x); }
template <class T> Body<T> to(const BodyD& b) {
  return {{to<T>(b.vx), to<T>(b.vy)}, to<T>(b.w), to<T>(b.m), to<T>(b.r)};
}
template <class T> Law<T> to(const LawD& l) { return {to<T>(l.e), to<T>(l.mu), to<T>(l.beta0)}; }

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

template <class T>
bool identical(const T& a, const T& b) {
  using std::signbit;
  using boost::multiprecision::signbit;
  return a == b && signbit(a) == signbit(b);
}

template <class T>
void check_disc_disc() {
  if constexpr (std::is_same_v<T, Mpfr>) number::set_mpfr_bits(256);
  const LawD ld = random_law();
  const double m1d = log_uniform(1e-2, 1e2), m2d = m1d * log_uniform(1e-3, 1e3);
  const double r1d = log_uniform(1e-3, 1), r2d = r1d * log_uniform(1e-3, 1e3);
  const BodyD b1d = random_body(m1d, r1d), b2d = random_body(m2d, r2d);
  // A quarter of the contacts axis-aligned (exact n), the rest in any direction.
  const bool axis = pick(0, 4) == 0;
  const double angle = axis ? (std::numbers::pi / 2) * pick(0, 4) : uniform(0, 2 * std::numbers::pi);
  double dx = (r1d + r2d) * std::cos(angle), dy = (r1d + r2d) * std::sin(angle);
  // Mostly approaching: flip the centre difference of a receding pair nine times in ten.
  if ((b1d.vx - b2d.vx) * dx + (b1d.vy - b2d.vy) * dy > 0 && pick(0, 10) != 0) {
    dx = -dx;
    dy = -dy;
  }
  const Law<T> law = to<T>(ld);
  const Body<T> b1 = to<T>(b1d), b2 = to<T>(b2d);
  const Vec2<T> d{to<T>(dx), to<T>(dy)};
  const Impact<T> out = disc_disc_impact(b1, b2, d, law);

  const T zero(0), one(1);
  const T approach = dot(b1.v - b2.v, d);
  RC_ASSERT(bool(out.applied == (approach < zero)));
  RC_CLASSIFY(!out.applied, "not approaching");
  if (!out.applied) {
    RC_ASSERT(bool(identical(out.v1.x, b1.v.x) && identical(out.v1.y, b1.v.y) && identical(out.w1, b1.w)));
    RC_ASSERT(bool(identical(out.v2.x, b2.v.x) && identical(out.v2.y, b2.v.y) && identical(out.w2, b2.w)));
    RC_ASSERT(bool(out.jn == zero && out.jt == zero && out.dissipated == zero && !out.sticking));
    return;
  }
  RC_CLASSIFY(ld.mu == 0, "frictionless");
  RC_CLASSIFY(ld.mu != 0 && out.sticking, "stick");
  RC_CLASSIFY(ld.mu != 0 && !out.sticking, "slide");

  // D >= 0 for the rounded numbers, no tolerance (I7).
  RC_ASSERT(bool(!(out.dissipated < zero)));
  // Energy: E' - E = -D (I6).
  const T e_before = energy(b1.v, b1.w, b1.m, b1.r) + energy(b2.v, b2.w, b2.m, b2.r);
  const T e_after = energy(out.v1, out.w1, b1.m, b1.r) + energy(out.v2, out.w2, b2.m, b2.r);
  RC_ASSERT(close(T(e_after - e_before), T(-out.dissipated), T(e_before + e_after + out.dissipated)));
  // Linear momentum.
  const Vec2<T> p_before = b1.m * b1.v + b2.m * b2.v, p_after = b1.m * out.v1 + b2.m * out.v2;
  const T p_scale = b1.m * (norm1(b1.v) + norm1(out.v1)) + b2.m * (norm1(b2.v) + norm1(out.v2));
  RC_ASSERT(close(p_after.x, p_before.x, p_scale));
  RC_ASSERT(close(p_after.y, p_before.y, p_scale));
  // Each disc's angular momentum about its contact point P_k (docs/physics.md, Momentum):
  // c1 - P_1 = r1 n, c2 - P_2 = -r2 n, with n = d / |d|.
  const T dist = number::NumberTraits<T>::sqrt(dot(d, d));
  const Vec2<T> n{d.x / dist, d.y / dist}, t = perp(n);
  const Vec2<T> arm1 = b1.r * n, arm2 = T(-b2.r) * n;
  const T i1 = inertia(b1.m, b1.r), i2 = inertia(b2.m, b2.r);
  auto l1 = [&](const Vec2<T>& v, const T& w) { return i1 * w + b1.m * cross(arm1, v); };
  auto l2 = [&](const Vec2<T>& v, const T& w) { return i2 * w + b2.m * cross(arm2, v); };
  RC_ASSERT(close(l1(out.v1, out.w1), l1(b1.v, b1.w),
                  T(i1 * (abs_(b1.w) + abs_(out.w1)) + b1.m * b1.r * (norm1(b1.v) + norm1(out.v1)))));
  RC_ASSERT(close(l2(out.v2, out.w2), l2(b2.v, b2.w),
                  T(i2 * (abs_(b2.w) + abs_(out.w2)) + b2.m * b2.r * (norm1(b2.v) + norm1(out.v2)))));
  // The reported impulse is what disc 1 received: m1 (v1' - v1) = jn n + jt t (I2).
  const Vec2<T> j = b1.m * (out.v1 - b1.v), j_reported = out.jn * n + out.jt * t;
  const T j_scale = b1.m * (norm1(b1.v) + norm1(out.v1)) + abs_(out.jn) + abs_(out.jt);
  RC_ASSERT(close(j.x, j_reported.x, j_scale));
  RC_ASSERT(close(j.y, j_reported.y, j_scale));
  // Normal restitution, measured: g_n' = -e g_n, and J_n = -(1 + e) m_eff g_n (I4).
  const T g_n = dot(b1.v - b2.v, n), g_n_after = dot(out.v1 - out.v2, n);
  const T v_scale = norm1(b1.v) + norm1(b2.v) + norm1(out.v1) + norm1(out.v2);
  RC_ASSERT(close(g_n_after, T(-law.e * g_n), v_scale));
  const T m_eff = b1.m * b2.m / (b1.m + b2.m);
  RC_ASSERT(close(out.jn, T(-(one + law.e) * m_eff * g_n), T(m_eff * v_scale)));

  if (ld.mu == 0) {
    // The engine's old formula, bit for bit (I8); spins untouched.
    Body<T> a = b1, b = b2;
    old_engine_collision(a, b, d, law.e);
    RC_ASSERT(bool(identical(out.v1.x, a.v.x) && identical(out.v1.y, a.v.y) && identical(out.v2.x, b.v.x) &&
              identical(out.v2.y, b.v.y)));
    RC_ASSERT(bool(identical(out.w1, b1.w) && identical(out.w2, b2.w)));
    RC_ASSERT(bool(out.jt == zero && !out.sticking));
    return;
  }
  // Slip of the contact points, from the material points' velocities u = v + w perp(rho),
  // rho = P - c (I1): the test's own reading of the convention.
  auto slip = [&](const Vec2<T>& v1, const T& w1, const Vec2<T>& v2, const T& w2) {
    const Vec2<T> u1 = v1 + w1 * perp(T(-b1.r) * n), u2 = v2 + w2 * perp(b2.r * n);
    return dot(u1 - u2, t);
  };
  const T g_t = slip(b1.v, b1.w, b2.v, b2.w), g_t_after = slip(out.v1, out.w1, out.v2, out.w2);
  const T g_scale = v_scale + b1.r * (abs_(b1.w) + abs_(out.w1)) + b2.r * (abs_(b2.w) + abs_(out.w2));
  const T m_t = m_eff / T(3);
  RC_ASSERT(bool(abs_(out.jt) <= law.mu * out.jn));  // Coulomb, exactly (I5)
  if (out.sticking) {
    RC_ASSERT(close(g_t_after, T(-law.beta0 * g_t), g_scale));  // (I5)
    RC_ASSERT(close(out.jt, T(-(one + law.beta0) * m_t * g_t), T(m_t * g_scale)));
  } else {
    RC_ASSERT(bool(abs_(out.jt) == law.mu * out.jn));  // sliding: the friction limit, exactly
    RC_ASSERT(close(g_t_after, T(g_t + out.jt / m_t), g_scale));
    if (abs_(g_t) > T(kTol) * eps<T>() * g_scale) RC_ASSERT(bool((out.jt > zero) == (g_t < zero)));
    // Slide means the stick impulse would break Coulomb's bound (measured slip, so to rounding).
    const T stick_needs = (one + law.beta0) * m_t * abs_(g_t), limit = law.mu * out.jn;
    RC_ASSERT(bool(stick_needs + T(kTol) * eps<T>() * (limit + m_t * g_scale) >= limit));
  }
  // The law never increases the slip (this is D_t >= 0).
  RC_ASSERT(bool(abs_(g_t_after) <= abs_(g_t) + T(kTol) * eps<T>() * g_scale));
}

template <class T>
void check_wall() {
  if constexpr (std::is_same_v<T, Mpfr>) number::set_mpfr_bits(256);
  const LawD ld = random_law();
  const double rd = log_uniform(1e-3, 1);
  const BodyD bd = random_body(log_uniform(1e-3, 1e3), rd);
  const int side = pick(0, 4);
  const double nxd[4] = {1, -1, 0, 0}, nyd[4] = {0, 0, 1, -1};
  const int pick_v = pick(0, 4);  // fixed, moving along itself, along n, anyhow
  double vxd = pick_v == 0 ? 0.0 : speed(), vyd = pick_v == 0 ? 0.0 : speed();
  if (pick_v == 1) (side < 2 ? vxd : vyd) = 0;
  if (pick_v == 2) (side < 2 ? vyd : vxd) = 0;
  const Law<T> law = to<T>(ld);
  Body<T> b = to<T>(bd);
  const Vec2<T> n{to<T>(nxd[side]), to<T>(nyd[side])}, V{to<T>(vxd), to<T>(vyd)};
  // Mostly approaching: reflect a receding disc's relative normal velocity nine times in ten.
  if (!(dot(b.v - V, n) < T(0)) && pick(0, 10) != 0) {
    if (side < 2) b.v.x = V.x - (b.v.x - V.x);
    else b.v.y = V.y - (b.v.y - V.y);
  }
  const WallImpact<T> out = disc_wall_impact(b, n, V, law);

  const T zero(0);
  const T g_n = dot(b.v - V, n);
  RC_ASSERT(bool(out.applied == (g_n < zero)));
  RC_CLASSIFY(!out.applied, "not approaching");
  if (!out.applied) {
    RC_ASSERT(bool(identical(out.v.x, b.v.x) && identical(out.v.y, b.v.y) && identical(out.w, b.w)));
    RC_ASSERT(bool(out.jn == zero && out.jt == zero && out.dissipated == zero && out.wall_work == zero &&
                   !out.sticking));
    return;
  }
  RC_CLASSIFY(ld.mu == 0, "frictionless");
  RC_CLASSIFY(ld.mu != 0 && out.sticking, "stick");
  RC_CLASSIFY(ld.mu != 0 && !out.sticking, "slide");

  RC_ASSERT(bool(!(out.dissipated < zero)));  // (I7)
  // Energy: E' - E = W - D, W = J.V (I10), and W is the work of the measured impulse.
  const T e_before = energy(b.v, b.w, b.m, b.r), e_after = energy(out.v, out.w, b.m, b.r);
  RC_ASSERT(close(T(e_after - e_before), T(out.wall_work - out.dissipated),
                  T(e_before + e_after + abs_(out.wall_work) + out.dissipated)));
  const Vec2<T> t = perp(n), j = b.m * (out.v - b.v), j_reported = out.jn * n + out.jt * t;
  const T v_scale = norm1(b.v) + norm1(out.v) + norm1(V);
  RC_ASSERT(close(j.x, j_reported.x, T(b.m * v_scale)));
  RC_ASSERT(close(j.y, j_reported.y, T(b.m * v_scale)));
  RC_ASSERT(close(out.wall_work, dot(j, V), T(b.m * v_scale * norm1(V))));
  // Angular momentum about the contact point P = c - r n: I w + m (r n) x v (Momentum).
  const T i = inertia(b.m, b.r);
  auto l = [&](const Vec2<T>& v, const T& w) { return i * w + b.m * cross(b.r * n, v); };
  RC_ASSERT(close(l(out.v, out.w), l(b.v, b.w), T(i * (abs_(b.w) + abs_(out.w)) + b.m * b.r * v_scale)));
  // Normal: reflected relative to the wall (I9).
  RC_ASSERT(close(dot(out.v - V, n), T(-law.e * g_n), v_scale));
  if (ld.mu == 0) {
    RC_ASSERT(bool(identical(out.w, b.w) && out.jt == zero && !out.sticking));
    RC_ASSERT(bool(dot(out.v, t) == dot(b.v, t)));  // axis-aligned n: the tangential component exactly
    if (vxd == 0 && vyd == 0) {
      // A fixed wall: the engine's old reflection, v_n -> -e v_n (compared as values).
      if (side < 2) RC_ASSERT(bool(out.v.x == -law.e * b.v.x && out.v.y == b.v.y));
      else RC_ASSERT(bool(out.v.y == -law.e * b.v.y && out.v.x == b.v.x));
    }
    return;
  }
  // Slip of the disc's lowest point (rho = -r n) relative to the wall, measured.
  auto slip = [&](const Vec2<T>& v, const T& w) { return dot(v + w * perp(T(-b.r) * n) - V, t); };
  const T g_t = slip(b.v, b.w), g_t_after = slip(out.v, out.w);
  const T g_scale = v_scale + b.r * (abs_(b.w) + abs_(out.w));
  const T m_t = b.m / T(3);
  RC_ASSERT(bool(abs_(out.jt) <= law.mu * out.jn));
  if (out.sticking) {
    RC_ASSERT(close(g_t_after, T(-law.beta0 * g_t), g_scale));
  } else {
    RC_ASSERT(bool(abs_(out.jt) == law.mu * out.jn));
    RC_ASSERT(close(g_t_after, T(g_t + out.jt / m_t), g_scale));
    if (abs_(g_t) > T(kTol) * eps<T>() * g_scale) RC_ASSERT(bool((out.jt > zero) == (g_t < zero)));
  }
  RC_ASSERT(bool(abs_(g_t_after) <= abs_(g_t) + T(kTol) * eps<T>() * g_scale));
}

RC_GTEST_PROP(ImpactProp, DiscDiscDouble, ()) { check_disc_disc<double>(); }
RC_GTEST_PROP(ImpactProp, DiscDiscLongDouble, ()) { check_disc_disc<long double>(); }
RC_GTEST_PROP(ImpactProp, DiscDiscFloat128, ()) { check_disc_disc<Float128>(); }
RC_GTEST_PROP(ImpactProp, DiscDiscMpfr256, ()) { check_disc_disc<Mpfr>(); }
RC_GTEST_PROP(ImpactProp, DiscWallDouble, ()) { check_wall<double>(); }
RC_GTEST_PROP(ImpactProp, DiscWallLongDouble, ()) { check_wall<long double>(); }
RC_GTEST_PROP(ImpactProp, DiscWallFloat128, ()) { check_wall<Float128>(); }
RC_GTEST_PROP(ImpactProp, DiscWallMpfr256, ()) { check_wall<Mpfr>(); }

}  // namespace
}  // namespace kinetri::physics
