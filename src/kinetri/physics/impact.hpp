// The impact law: instantaneous impulses between two rough discs, and between a disc and a
// moving wall (a body of infinite mass). Normal restitution e, Coulomb friction mu and
// Walton's tangential restitution beta0. Every formula is derived in docs/physics.md,
// "Impact law"; the tags (I1)..(I10) below refer to its equations.
//
// Conventions (docs/physics.md (I1)): n is the unit vector from body 2 to body 1 (for a
// wall, the wall's normal pointing into the box, the wall being body 2), t = (-n_y, n_x),
// angular velocities are counterclockwise positive, I = m r^2 / 2. Body 1 receives the
// impulse J = jn n + jt t at the contact point, body 2 receives -J.
#pragma once

#include "kinetri/kinetic/motion.hpp"
#include "kinetri/number/number_traits.hpp"

namespace kinetri::physics {

/// e in [0, 1] (normal restitution), mu >= 0 (Coulomb friction), beta0 in [-1, 1]
/// (tangential restitution in the stick regime: -1 smooth, 0 no slip after, 1 perfectly rough).
template <class T>
struct Law {
  T e, mu, beta0;
};

/// A uniform disc at the instant of impact: velocity, angular velocity, mass, radius.
template <class T>
struct Body {
  kinetic::Vec2<T> v;
  T w;
  T m;
  T r;
};

template <class T>
struct Impact {
  kinetic::Vec2<T> v1, v2;  // velocities after
  T w1, w2;                 // angular velocities after (unchanged when mu == 0)
  T jn, jt;                 // impulse on body 1 along n and along t
  T dissipated;             // closed form D, (I6)
  bool sticking;            // the stick branch was taken (false when mu == 0)
  bool applied;             // false when not approaching (g_n >= 0): nothing changed, D = 0
};

template <class T>
struct WallImpact {
  kinetic::Vec2<T> v;  // velocity after
  T w;                 // angular velocity after
  T jn, jt;            // impulse on the disc along n and along t
  T dissipated;        // closed form D, (I6) with m_eff = m, m_t = m / 3
  T wall_work;         // W = J.V, work the moving wall does on the disc (I10)
  bool sticking;
  bool applied;        // false when not approaching ((v - V).n >= 0): nothing changed
};

namespace detail {

/// The tangential half of the law, shared by discs and walls: Walton's stick/slide choice
/// (I5) and the tangential part of the dissipation (I6). g_t is the tangential slip
/// velocity before, m_t the tangential effective mass, jn > 0 the normal impulse.
template <class T>
struct Tangential {
  T jt;
  T dissipated;  // m_t (g_t^2 - g_t'^2) / 2 >= 0
  bool sticking;
};

template <class T>
Tangential<T> tangential_impulse(const T& g_t, const T& m_t, const T& jn, const Law<T>& law) {
  using Tr = number::NumberTraits<T>;
  const T one(1), two(2);
  // q = m_t |g_t| is the impulse that stops the slip; sticking needs (1 + beta0) q (I5).
  const T q = m_t * Tr::abs(g_t);
  const T stick_needs = (one + law.beta0) * q;
  const T friction_limit = law.mu * jn;
  if (stick_needs <= friction_limit) {
    // Stick: J_t = -(1 + beta0) m_t g_t, so g_t' = -beta0 g_t and D_t = m_t (1 - beta0^2) g_t^2 / 2
    // (I5, I6), with 1 - beta0^2 as (1 - beta0)(1 + beta0), accurate next to |beta0| = 1 (I7).
    // |J_t| is stick_needs itself, so |J_t| <= mu J_n holds for the rounded values.
    const T jt = g_t > T(0) ? -stick_needs : stick_needs;
    return {jt, m_t * ((one - law.beta0) * (one + law.beta0)) * g_t * g_t / two, true};
  }
  // Slide: |J_t| = mu J_n against the slip, D_t = P (2 q - P) / (2 m_t) with P = mu J_n
  // (I5, I6). P < (1 + beta0) q <= 2 q holds for the rounded values too, so D_t >= 0 (I7).
  const T& p = friction_limit;
  return {g_t > T(0) ? -p : p, p * (two * q - p) / (two * m_t), false};
}

}  // namespace detail

/// Impact of disc 1 on disc 2; d = c1 - c2 is the centre difference (not normalised,
/// |d| ~ r1 + r2 at contact). Both paths decide "approaching" by (v1 - v2).d < 0.
template <class T>
Impact<T> disc_disc_impact(const Body<T>& b1, const Body<T>& b2, const kinetic::Vec2<T>& d,
                           const Law<T>& law) {
  using Tr = number::NumberTraits<T>;
  const T zero(0), one(1), two(2), three(3);
  Impact<T> out{b1.v, b2.v, b1.w, b2.w, zero, zero, zero, false, false};
  const T dx = d.x, dy = d.y;
  const T dvx = b1.v.x - b2.v.x, dvy = b1.v.y - b2.v.y;
  const T d2 = dx * dx + dy * dy;
  const T approach = dvx * dx + dvy * dy;  // |d| g_n (I1)
  if (!(approach < zero)) return out;      // receding or grazing (or by round-off): no impulse
  out.applied = true;
  const T m_eff = b1.m * b2.m / (b1.m + b2.m);  // (I3)
  const T one_minus_e2 = (one - law.e) * (one + law.e);  // 1 - e^2 without cancellation (I7)

  if (law.mu == zero) {
    // Frictionless, without a square root (I8): the engine's formula, operation for
    // operation. dv.n n = (dv.d) d / |d|^2, so v1 -= k m2 d, v2 += k m1 d.
    const T k = (one + law.e) * approach / (d2 * (b1.m + b2.m));
    out.v1.x -= k * b2.m * dx;
    out.v1.y -= k * b2.m * dy;
    out.v2.x += k * b1.m * dx;
    out.v2.y += k * b1.m * dy;
    // D = m_eff (1 - e^2) g_n^2 / 2 with g_n^2 = approach^2 / |d|^2 (I6, I8).
    out.dissipated = m_eff * one_minus_e2 * (approach * approach / d2) / two;
    // J_n = -(1 + e) m_eff g_n (I4); only this reported value needs |d|.
    out.jn = -(one + law.e) * m_eff * approach / Tr::sqrt(d2);
    return out;
  }

  const T dist = Tr::sqrt(d2);
  const T nx = dx / dist, ny = dy / dist;
  const T tx = -ny, ty = nx;
  const T g_n = approach / dist;                                      // (I1), < 0
  const T g_t = dvx * tx + dvy * ty - (b1.r * b1.w + b2.r * b2.w);  // (I1)
  const T m_t = m_eff / three;                                        // (I3)
  out.jn = -(one + law.e) * m_eff * g_n;                              // (I4)
  const detail::Tangential<T> tan = detail::tangential_impulse(g_t, m_t, out.jn, law);
  out.jt = tan.jt;
  out.sticking = tan.sticking;
  out.dissipated = m_eff * one_minus_e2 * g_n * g_n / two + tan.dissipated;  // (I6)
  // Body 1 gets +J, body 2 gets -J (I2).
  const T jx = out.jn * nx + out.jt * tx, jy = out.jn * ny + out.jt * ty;
  out.v1.x += jx / b1.m;
  out.v1.y += jy / b1.m;
  out.v2.x -= jx / b2.m;
  out.v2.y -= jy / b2.m;
  // The torque of J about each centre (I2): the contact point is at -r1 n from c1 and at
  // +r2 n from c2, so both angular velocities change by -r J_t / I.
  const T i1 = b1.m * b1.r * b1.r / two, i2 = b2.m * b2.r * b2.r / two;
  out.w1 -= b1.r * out.jt / i1;
  out.w2 -= b2.r * out.jt / i2;
  return out;
}

/// Impact of a disc on a wall moving with velocity V; n is the wall's unit normal pointing
/// into the box (axis-aligned walls give exact components). No square root.
template <class T>
WallImpact<T> disc_wall_impact(const Body<T>& b, const kinetic::Vec2<T>& n, const kinetic::Vec2<T>& V,
                               const Law<T>& law) {
  const T zero(0), one(1), two(2), three(3);
  WallImpact<T> out{b.v, b.w, zero, zero, zero, zero, false, false};
  const T tx = -n.y, ty = n.x;
  // Components along n and t; for an axis-aligned n these are exact (I9).
  const T v_n = b.v.x * n.x + b.v.y * n.y, v_t = b.v.x * tx + b.v.y * ty;
  const T V_n = V.x * n.x + V.y * n.y, V_t = V.x * tx + V.y * ty;
  const T g_n = v_n - V_n;  // (I1) relative to the wall, (I9)
  if (!(g_n < zero)) return out;
  out.applied = true;
  // Reflect the relative normal velocity: v_n' = V_n - e (v_n - V_n) (I9).
  const T v_n_after = V_n - law.e * g_n;
  out.jn = -(one + law.e) * b.m * g_n;  // (I4) with m_eff = m
  const T one_minus_e2 = (one - law.e) * (one + law.e);  // (I7)
  T v_t_after = v_t;
  T dissipated_t = zero;
  if (!(law.mu == zero)) {
    const T g_t = v_t - V_t - b.r * b.w;  // (I1): the wall's contact point moves with V
    const detail::Tangential<T> tan = detail::tangential_impulse(g_t, b.m / three, out.jn, law);  // m_t = m/3
    out.jt = tan.jt;
    out.sticking = tan.sticking;
    dissipated_t = tan.dissipated;
    v_t_after = v_t + out.jt / b.m;
    out.w -= b.r * out.jt / (b.m * b.r * b.r / two);  // (I2): -r J_t / I
  }
  out.v = {v_n_after * n.x + v_t_after * tx, v_n_after * n.y + v_t_after * ty};
  out.dissipated = b.m * one_minus_e2 * g_n * g_n / two + dissipated_t;  // (I6)
  out.wall_work = out.jn * V_n + out.jt * V_t;  // W = J.V (I10)
  return out;
}

}  // namespace kinetri::physics
