// Certified mode's view of the engine's certificates (docs/certified.md): each
// certificate the double engine computes, with a forward error bound per coefficient
// against the exact certificate of the state the engine holds (positions, velocities and
// reference times are doubles; discs move exactly on those trajectories), and the same
// certificates built exactly over GMP rationals for the fallback. Double only.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>

#include "kinetri/kinetic/motion.hpp"
#include "kinetri/number/number_traits.hpp"
#include "kinetri/polynomial/certified_roots.hpp"
#include "kinetri/polynomial/certificates.hpp"
#include "kinetri/polynomial/sturm.hpp"

namespace kinetri::kinetic::certified {

using polynomial::certified::Ball;
using polynomial::certified::Failure;
using polynomial::certified::Outcome;

/// Bounds on how far a disc's computed state at now (Motion::position_at / velocity_at
/// in double) is from its exact state: |p~ - p| <= dp per coordinate, |v~_x - v_x| <= dvx,
/// |v~_y - v_y| <= dvy. Zero where the computation is exact (no time elapsed since the
/// reference; no gravity along an axis).
struct DiscError {
  double dp = 0, dvx = 0, dvy = 0;
};

DiscError disc_error(const Motion<double>& m, double t, const Vec2<double>& g);

/// A disc's computed state at now and its error bound, and its motion's parameters: two
/// discs with the same (vx, vy, t_ref) move together exactly (co-moving: their exact
/// relative velocity is 0, and so is the computed one).
struct CertDisc {
  MovingDisc<double> m;
  DiscError e;
  const Motion<double>* motion;
};
inline bool comoving(const CertDisc& a, const CertDisc& b) {
  return a.motion->vx == b.motion->vx && a.motion->vy == b.motion->vy && a.motion->t_ref == b.motion->t_ref;
}

/// Motion::position_at / velocity_at at t (the same operations) and disc_error, at once.
/// The x and y halves run side by side in two lanes (SSE2 on x86-64; generic vector code
/// elsewhere): per lane the IEEE operations of the scalar formulas in their order, so the
/// doubles are the same bit for bit (CertifiedBitIdentity.CertDiscIsTheScalarOne compares
/// them with disc_error and Motion's own functions). About 250,000 of these a 10,000-event
/// run on the seed scenes (a cache miss of Engine::cmoving each).
/// Written into `c` (the engine's cache entry: no temporary copied in; the same doubles).
inline void cert_disc_into(CertDisc& c, const Motion<double>& m, double r, double t, const Vec2<double>& g) {
  typedef double Lanes2 __attribute__((vector_size(16)));
  typedef long long Mask2 __attribute__((vector_size(16)));
  constexpr double u = polynomial::certified::kUnit, up = polynomial::certified::kUp;
  const auto load = [](const double* p) {
    Lanes2 v;
    std::memcpy(&v, p, sizeof v);
    return v;
  };
  const auto abs = [](Lanes2 v) {
    const Mask2 mask = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
    return reinterpret_cast<Lanes2>(reinterpret_cast<Mask2>(v) & mask);
  };
  const double dt = t - m.t_ref;
  const double half = dt * dt / 2;
  const Lanes2 p = load(&m.x), v = load(&m.vx), gv = load(&g.x);
  // (x + vx dt) + gx half and vx + gx dt, per lane.
  const Lanes2 a = v * dt, gh = gv * half, gdt = gv * dt;
  const Lanes2 pos = (p + a) + gh, vel = v + gdt;
  c.m.p = {pos[0], pos[1]};
  c.m.v = {vel[0], vel[1]};
  c.m.r = r;
  c.e = {};
  c.motion = &m;
  if (dt != 0) {
    // As disc_error: dp from the larger of the lanes' (|x| + |vx dt|) + |gx half|; the
    // velocity bound 0 along an axis without gravity.
    const Lanes2 mag = (abs(p) + abs(a)) + abs(gh);
    c.e.dp = up * 7 * u * std::max(mag[0], mag[1]);
    const Lanes2 zero = {0, 0};
    const Lanes2 dv = gv == zero ? zero : up * 4 * u * (abs(v) + abs(gdt));
    c.e.dvx = dv[0];
    c.e.dvy = dv[1];
  }
}
inline CertDisc cert_disc(const Motion<double>& m, double r, double t, const Vec2<double>& g) {
  CertDisc c;
  cert_disc_into(c, m, r, t, g);
  return c;
}

/// The next double below / above x (x finite; toward -inf / +inf), without a libm call.
/// The accuracy certified mode promises for event times: an event is processed at the
/// lower end lo of its exact time's enclosure [lo, hi], and an enclosure wider than
/// kTightening max(1, |hi|) is first made exact (about an ulp), so |time - exact| <=
/// kTightening max(1, |hi|). Decisions never depend on it. Tighter costs exact root
/// isolations on ordinary events (gas-1024, 60,000 events: 0 tightenings at 2^-25, 220
/// at 2^-30, 4,969 at 2^-35, 18,915 at 2^-40, about 2.5 ms each; docs/certified.md).
inline constexpr double kTightening = 0x1p-25;

inline double next_down(double x) {
  if (x == 0) return -0x1p-1074;
  const auto bits = std::bit_cast<std::uint64_t>(x);
  return std::bit_cast<double>(x > 0 ? bits - 1 : bits + 1);
}
inline double next_up(double x) {
  if (x == 0) return 0x1p-1074;
  const auto bits = std::bit_cast<std::uint64_t>(x);
  return std::bit_cast<double>(x > 0 ? bits + 1 : bits - 1);
}

/// The engine's flip certificate of an interior edge, -power_polynomial(p, q, r, s) (valid
/// while positive), computed exactly as the plain engine does, with error bounds.
Ball power_ball(const CertDisc& p, const CertDisc& q, const CertDisc& r, const CertDisc& s);
/// The same when some of the discs move together exactly (comoving): one of them as the
/// reference row, and the exactly zero high coefficients dropped (the semi-static bound
/// cannot see that they vanish). nullopt when no two discs are co-moving.
std::optional<Ball> power_ball_comoving(const CertDisc& p, const CertDisc& q, const CertDisc& r, const CertDisc& s);
/// orient_polynomial(a, b, c) with error bounds (the hull certificates).
Ball orient_ball(const CertDisc& a, const CertDisc& b, const CertDisc& c);
/// The same lowered to degree 1 when the three discs' velocities along an axis are equal
/// and exact (the t^2 coefficient is then exactly 0, which the bound cannot see: discs
/// dropped from rest that bounce on a floor keep vx = 0 exactly); nullopt otherwise. Tried
/// only where orient_ball leaves the decision uncertain, so that every enclosure the
/// filter decides stays the one orient_ball gives.
std::optional<Ball> orient_ball_still(const CertDisc& a, const CertDisc& b, const CertDisc& c);

/// polynomial::collision_time of discs a and b decided for the exact state: none
/// (receding or missing), a root in (lo, hi), "now" (lo == hi == 0: approaching and in
/// contact or overlapping), or uncertain.
Failure contact(const CertDisc& a, const CertDisc& b);

/// kinetic::wall_contact_time of a disc and a static wall (0 left, 1 right, 2 bottom,
/// 3 top) at rest on its line, decided for the exact state. (Inline: four calls a
/// rescheduled disc, cheap ones on a scene without gravity.)
inline Failure static_wall(const CertDisc& cd, std::uint32_t wall, double width, double height, const Vec2<double>& g) {
  constexpr double u = polynomial::certified::kUnit;
  const MovingDisc<double>& d = cd.m;
  const DiscError& e = cd.e;
  // The plain engine's gap c0 + c1 t + c2 t^2 (schedule_wall), same operations.
  const bool x_axis = wall < 2;
  const double p = x_axis ? d.p.x : d.p.y, v = x_axis ? d.v.x : d.v.y, ga = x_axis ? g.x : g.y;
  const double dvel = x_axis ? e.dvx : e.dvy;
  double c0, c1, c2, e0;
  if (wall % 2 == 0) {
    c0 = p - d.r;
    c1 = v;
    c2 = ga * 0.5;
    e0 = polynomial::certified::kUp * (e.dp + u * std::fabs(c0));
  } else {
    const double far = (x_axis ? width : height) - d.r;
    c0 = far - p;
    c1 = -v;
    c2 = -ga * 0.5;
    e0 = polynomial::certified::kUp * (e.dp + u * (std::fabs(far) + std::fabs(c0)));
  }
  if (!(c0 > e0 + polynomial::certified::kTiny)) return {};  // touching or overlapping: the exact path decides
  if (c2 == 0) {
    // No gravity along this axis: the velocity is exact (dvel = 0) and the gap linear.
    if (dvel != 0) return {};
    if (c1 >= 0) return {Outcome::none};
    const double lo = (c0 - e0) / -c1 * (1 - 0x1p-50), hi = (c0 + e0) / -c1 * (1 + 0x1p-50);
    if (!(lo > 0) || !std::isfinite(hi)) return {};
    return {Outcome::root, lo, hi};
  }
  Ball gap;
  gap.n = 2;
  gap.c[0] = c0;
  gap.c[1] = c1;
  gap.c[2] = c2;
  gap.e[0] = e0;
  gap.e[1] = dvel;
  return polynomial::certified::first_failure(gap);
}

/// A time tau >= 0 with the exact certificate > 0 on [0, tau] (kinetic::no_root_before
/// applied to a lower bound of the exact polynomial); 0 when p(0) > 0 is not certain.
double no_root_before(const Ball& p);

/// The exact state at time t of a disc on its exact trajectory (rationals).
polynomial::MovingDisc<number::Rational> exact_moving(const Motion<double>& m, double r, const number::Rational& t,
                                                      const number::Rational& gx, const number::Rational& gy);

/// The exact counterparts (times relative to the state's time, from an origin t0: the
/// semantics are those of the double functions started at t0, a rational or an algebraic
/// time, which is refined).
std::optional<polynomial::ExactTime> exact_contact(const polynomial::MovingDisc<number::Rational>& a,
                                                   const polynomial::MovingDisc<number::Rational>& b,
                                                   polynomial::ExactTime& t0);
std::optional<polynomial::ExactTime> exact_static_wall(const polynomial::MovingDisc<number::Rational>& d,
                                                       std::uint32_t wall, double width, double height,
                                                       const number::Rational& gx, const number::Rational& gy,
                                                       polynomial::ExactTime& t0);
inline std::optional<polynomial::ExactTime> exact_contact(const polynomial::MovingDisc<number::Rational>& a,
                                                          const polynomial::MovingDisc<number::Rational>& b,
                                                          const number::Rational& t0) {
  polynomial::ExactTime t = polynomial::ExactTime::point(t0);
  return exact_contact(a, b, t);
}
inline std::optional<polynomial::ExactTime> exact_static_wall(const polynomial::MovingDisc<number::Rational>& d,
                                                              std::uint32_t wall, double width, double height,
                                                              const number::Rational& gx, const number::Rational& gy,
                                                              const number::Rational& t0) {
  polynomial::ExactTime t = polynomial::ExactTime::point(t0);
  return exact_static_wall(d, wall, width, height, gx, gy, t);
}

}  // namespace kinetri::kinetic::certified
