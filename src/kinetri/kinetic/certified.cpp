// Error bounds of the engine's certificates and their exact counterparts (certified.hpp).
// The bounds follow docs/certified.md, section "Coefficient bounds": inputs are the discs'
// computed states at now, each within DiscError of the exact state; every bound is a sum
// of nonnegative terms computed in double and multiplied by kUp.
#include "kinetri/kinetic/certified.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kinetri/kinetic/certificates.hpp"

namespace kinetri::kinetic::certified {

using number::Rational;
using polynomial::certified::kTiny;
using polynomial::certified::kUp;

namespace {

constexpr double u = polynomial::certified::kUnit;

/// A magnitude and how far it may grow when its inputs move by their error bounds:
/// products follow (a + da)(b + db) - ab = a db + da b + da db (no cancellation).
struct Dev {
  double v, d;
};
Dev mul(const Dev& a, const Dev& b) { return {a.v * b.v, a.v * b.d + a.d * b.v + a.d * b.d}; }
Dev add(const Dev& a, const Dev& b) { return {a.v + b.v, a.d + b.d}; }
Dev twice(const Dev& a) { return {2 * a.v, 2 * a.d}; }

double dv_of(const DiscError& e) { return std::max(e.dvx, e.dvy); }

}  // namespace

DiscError disc_error(const Motion<double>& m, double t, const Vec2<double>& g) {
  // position_at: dt = t - t_ref, x + vx dt + gx (dt dt / 2): at most six roundings on a
  // path, relative to |x| + |vx dt| + |gx| dt^2 / 2 (7u covers gamma_6 and the rounding of
  // dt in the terms themselves). velocity_at: vx + gx dt, exact when gx = 0.
  const double dt = t - m.t_ref;
  if (dt == 0) return {};
  const double half = dt * dt / 2;
  const double px = std::fabs(m.x) + std::fabs(m.vx * dt) + std::fabs(g.x * half);
  const double py = std::fabs(m.y) + std::fabs(m.vy * dt) + std::fabs(g.y * half);
  DiscError e;
  e.dp = kUp * 7 * u * std::max(px, py);
  e.dvx = g.x == 0 ? 0 : kUp * 4 * u * (std::fabs(m.vx) + std::fabs(g.x * dt));
  e.dvy = g.y == 0 ? 0 : kUp * 4 * u * (std::fabs(m.vy) + std::fabs(g.y * dt));
  return e;
}

namespace {

/// Coefficients of 2 L(t)^2 + W L(t), L(t) = (P + V t)^2: the majorant of one product
/// X_i(t) Y_j(t) Z_k(t) of the power determinant (Z = X^2 + Y^2 - W + 2(XU + YV) t +
/// (U^2 + V^2) t^2 is majorized by 2 L(t) + W).
void power_majorant(double P, double V, double W, double m[5]) {
  const double a = P * P, b = P * V, c = V * V;
  m[0] = a * (2 * a + W);
  m[1] = 2 * b * (4 * a + W);
  m[2] = c * (12 * a + W);
  m[3] = 8 * b * c;
  m[4] = 2 * c * c;
}

}  // namespace

Ball power_ball(const CertDisc& cp, const CertDisc& cq, const CertDisc& cr, const CertDisc& cs) {
  const MovingDisc<double>& s = cs.m;
  Ball out;
  out.n = 4;
  {
    // The operations of polynomial::power_polynomial in the same order (the rounding
    // analysis is that of its longest path: 11 roundings), negated.
    struct Row {
      double x, u, y, v, z0, z1, z2;
    };
    const auto row = [&](const MovingDisc<double>& d) {
      Row o{d.p.x - s.p.x, d.v.x - s.v.x, d.p.y - s.p.y, d.v.y - s.v.y, 0, 0, 0};
      o.z0 = o.x * o.x + o.y * o.y - (d.r - s.r) * (d.r + s.r);
      o.z1 = 2 * (o.x * o.u + o.y * o.v);
      o.z2 = o.u * o.u + o.v * o.v;
      return o;
    };
    const Row a = row(cp.m), b = row(cq.m), c = row(cr.m);
    double d[5] = {0, 0, 0, 0, 0};
    const auto term = [&d](const Row& i, const Row& j, const Row& k, bool negate) {
      const double m0 = j.y * k.z0 - k.y * j.z0;
      const double m1 = j.y * k.z1 + j.v * k.z0 - k.y * j.z1 - k.v * j.z0;
      const double m2 = j.y * k.z2 + j.v * k.z1 - k.y * j.z2 - k.v * j.z1;
      const double m3 = j.v * k.z2 - k.v * j.z2;
      const double t[5] = {i.x * m0, i.x * m1 + i.u * m0, i.x * m2 + i.u * m1, i.x * m3 + i.u * m2, i.u * m3};
      for (int n = 0; n < 5; ++n) d[n] = negate ? d[n] - t[n] : d[n] + t[n];
    };
    term(a, b, c, false);
    term(b, a, c, true);
    term(c, a, b, false);
    for (int k = 0; k <= 4; ++k) out.c[k] = -d[k];
  }
  // Semi-static majorants over the three rows relative to s (a second pass: fewer live
  // registers than gathering them above): |X|, |Y| <= P, |U|, |V| <= V, |W| <= W.
  double P = 0, V = 0, W = 0;
  for (const MovingDisc<double>* d : {&cp.m, &cq.m, &cr.m}) {
    P = std::max(P, std::max(std::fabs(d->p.x - s.p.x), std::fabs(d->p.y - s.p.y)));
    V = std::max(V, std::max(std::fabs(d->v.x - s.v.x), std::fabs(d->v.y - s.v.y)));
    W = std::max(W, std::fabs((d->r - s.r) * (d->r + s.r)));
  }
  const double dp = std::max(std::max(cp.e.dp, cq.e.dp), cr.e.dp) + cs.e.dp;
  const double dv = std::max(std::max(dv_of(cp.e), dv_of(cq.e)), dv_of(cr.e)) + dv_of(cs.e);
  // Upper bounds of P + dP, V + dV, W + dW (dP = dp + u P: the subtraction's rounding).
  const double P1 = kUp * (P * (1 + 2 * u) + dp), V1 = kUp * (V * (1 + 2 * u) + dv), W1 = kUp * W * (1 + 8 * u);
  double m0[5], m1[5];
  power_majorant(P, V, W, m0);
  power_majorant(P1, V1, W1, m1);
  // Six products, each majorized by power_majorant: the inputs are within dP, dV, dW of
  // the exact ones, so the exact coefficient is within 6 (m1 - m0) of the value at the
  // computed inputs, and the rounding adds 6 16u m0. The majorants carry about gamma_6
  // each and the difference rounds: 6 kUp (m1 (1 + 64u) - m0) covers all of it.
  constexpr double k1 = 6 * kUp * (1 + 64 * u), k0 = 6 * kUp;
  for (int k = 0; k <= 4; ++k) out.e[k] = k1 * m1[k] - k0 * m0[k];
  return out;
}

Ball orient_ball(const CertDisc& ca, const CertDisc& cb, const CertDisc& cc) {
  const MovingDisc<double>&a = ca.m, &b = cb.m, &c = cc.m;
  const polynomial::Polynomial<double> o = orient_certificate(a, b, c);
  Ball out;
  out.n = 2;
  for (int k = 0; k <= 2; ++k) out.c[k] = o[k];
  const double P = std::max(std::max(std::fabs(b.p.x - a.p.x), std::fabs(b.p.y - a.p.y)),
                            std::max(std::fabs(c.p.x - a.p.x), std::fabs(c.p.y - a.p.y)));
  const double V = std::max(std::max(std::fabs(b.v.x - a.v.x), std::fabs(b.v.y - a.v.y)),
                            std::max(std::fabs(c.v.x - a.v.x), std::fabs(c.v.y - a.v.y)));
  const double dp = std::max(cb.e.dp, cc.e.dp) + ca.e.dp;
  const double dv = std::max(dv_of(cb.e), dv_of(cc.e)) + dv_of(ca.e);
  const double P1 = kUp * (P * (1 + 2 * u) + dp), V1 = kUp * (V * (1 + 2 * u) + dv);
  // Two products of (P + V t)^2; three roundings on the longest path.
  const double m0[3] = {2 * P * P, 4 * P * V, 2 * V * V}, m1[3] = {2 * P1 * P1, 4 * P1 * V1, 2 * V1 * V1};
  for (int k = 0; k <= 2; ++k) out.e[k] = kUp * ((m1[k] - m0[k]) + 20 * u * m1[k]);
  return out;
}

Failure contact(const CertDisc& ca, const CertDisc& cb) {
  const MovingDisc<double>&a = ca.m, &b = cb.m;
  const DiscError &ea = ca.e, &eb = cb.e;
  // The same operations as polynomial::collision_time, each with its bound.
  const double dx = a.p.x - b.p.x, dy = a.p.y - b.p.y, dvx = a.v.x - b.v.x, dvy = a.v.y - b.v.y;
  const double sigma = a.r + b.r;
  const double P = std::max(std::fabs(dx), std::fabs(dy)), V = std::max(std::fabs(dvx), std::fabs(dvy));
  const double dP = kUp * (ea.dp + eb.dp + u * P), dV = kUp * (dv_of(ea) + dv_of(eb) + u * V);
  const double bb = dx * dvx + dy * dvy;
  const double eb_ = kUp * (6 * u * P * V + 2 * (dP * V + P * dV + dP * dV));
  // b >= 0: receding. An exactly zero relative velocity (V = dV = 0) is exact.
  if (bb >= eb_ && (eb_ > kTiny || (V == 0 && dV == 0))) return {Outcome::none};
  if (!(-bb > eb_ + kTiny)) return {};
  const double c = dx * dx + dy * dy - sigma * sigma;
  const double ec = kUp * (8 * u * P * P + 7 * u * sigma * sigma + 2 * dP * (2 * P + dP));
  if (c <= -(ec + kTiny)) return {Outcome::root, 0, 0};  // approaching and touching: now
  if (!(c > ec + kTiny)) return {};
  const double aa = dvx * dvx + dvy * dvy;
  const double ea_ = kUp * (6 * u * V * V + 2 * dV * (2 * V + dV));
  const double disc = bb * bb - aa * c;
  const double ed = kUp * ((2 * std::fabs(bb) + eb_) * eb_ + ea_ * std::fabs(c) + (std::fabs(aa) + ea_) * ec +
                           3 * u * (bb * bb + std::fabs(aa * c)));
  if (disc < -(ed + kTiny)) return {Outcome::none};  // missing
  if (!(disc > ed + kTiny)) return {};                // grazing, within the bound
  const double t = c / (-bb + std::sqrt(disc));
  // The contact polynomial c + 2b t + a t^2: c > 0, and certain signs + at lo, - at hi
  // put its smaller root in (lo, hi) (a quadratic has no room for two more). Horner's
  // rounding on a quadratic: gamma_4 times the sum on absolute values (5u kept).
  const double b2 = 2 * bb, eb2 = 2 * eb_, abb = std::fabs(b2), aaa = std::fabs(aa), ac = std::fabs(c);
  const auto value = [&](double x) { return c + x * (b2 + x * aa); };
  const auto bound = [&](double x) {
    return kUp * (ec + x * (eb2 + x * ea_) + 5 * u * (ac + x * (abb + x * aaa))) + kTiny;
  };
  const double slope = std::fabs(b2 + 2 * aa * t);
  double delta = std::max(t * 0x1p-50, slope > 0 ? 2 * bound(t) / slope : 0.0);
  for (int attempt = 0; attempt < 4; ++attempt, delta *= 16) {
    const double lo = t - delta, hi = t + delta;
    if (!(lo > 0) || !std::isfinite(hi)) return {};
    if (value(lo) > bound(lo) && -value(hi) > bound(hi)) return {Outcome::root, lo, hi};
  }
  return {};
}

Failure static_wall(const CertDisc& cd, std::uint32_t wall, double width, double height, const Vec2<double>& g) {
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
    e0 = kUp * (e.dp + u * std::fabs(c0));
  } else {
    const double far = (x_axis ? width : height) - d.r;
    c0 = far - p;
    c1 = -v;
    c2 = -ga * 0.5;
    e0 = kUp * (e.dp + u * (std::fabs(far) + std::fabs(c0)));
  }
  if (!(c0 > e0 + kTiny)) return {};  // touching or overlapping: the exact path decides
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

double no_root_before(const Ball& p) { return polynomial::certified::positive_until(p); }

polynomial::MovingDisc<Rational> exact_moving(const Motion<double>& m, double r, const Rational& t, const Rational& gx,
                                              const Rational& gy) {
  const Rational dt = t - Rational(m.t_ref);
  const Rational half = dt * dt / 2;
  const Rational vx(m.vx), vy(m.vy);
  return {Rational(m.x) + vx * dt + gx * half, Rational(m.y) + vy * dt + gy * half, vx + gx * dt, vy + gy * dt,
          Rational(r)};
}

std::optional<polynomial::ExactTime> exact_contact(const polynomial::MovingDisc<Rational>& a,
                                                   const polynomial::MovingDisc<Rational>& b, const Rational& t0) {
  using polynomial::ExactTime;
  const Rational dvx = a.vx - b.vx, dvy = a.vy - b.vy;
  const Rational dx = a.x - b.x, dy = a.y - b.y;
  const Rational dx0 = dx + dvx * t0, dy0 = dy + dvy * t0;
  const Rational bq = dx0 * dvx + dy0 * dvy;
  if (!(bq < 0)) return std::nullopt;  // receding (or no relative motion)
  const Rational sigma = a.r + b.r;
  const Rational c = dx0 * dx0 + dy0 * dy0 - sigma * sigma;
  if (!(c > 0)) return ExactTime::point(t0);  // approaching and touching: now
  const Rational aa = dvx * dvx + dvy * dvy;
  const Rational disc = bq * bq - aa * c;
  if (disc < 0) return std::nullopt;
  const Rational vertex = t0 - bq / aa;  // the minimum of the gap, after t0
  if (disc == 0) return ExactTime::point(vertex);  // a graze: its touching time
  // The smaller root: the gap is > 0 at t0 and < 0 at the vertex.
  ExactTime t;
  t.is_point = false;
  t.lo = t0;
  t.hi = vertex;
  t.s = polynomial::RationalPolynomial{dx * dx + dy * dy - sigma * sigma, 2 * (dx * dvx + dy * dvy), aa};
  return t;
}

std::optional<polynomial::ExactTime> exact_static_wall(const polynomial::MovingDisc<Rational>& d, std::uint32_t wall,
                                                       double width, double height, const Rational& gx,
                                                       const Rational& gy, const Rational& t0) {
  using polynomial::ExactTime;
  const bool x_axis = wall < 2;
  const Rational& p = x_axis ? d.x : d.y;
  const Rational& v = x_axis ? d.vx : d.vy;
  const Rational half_g = (x_axis ? gx : gy) / 2;
  polynomial::RationalPolynomial gap;
  if (wall % 2 == 0) gap = polynomial::RationalPolynomial{p - d.r, v, half_g};
  else gap = polynomial::RationalPolynomial{Rational(x_axis ? width : height) - d.r - p, -v, -half_g};
  const Rational c0 = gap(t0), c1 = gap.derivative()(t0);
  if (number::sign_of(half_g) == Sign::zero && c0 > 0) {
    if (!(c1 < 0)) return std::nullopt;
    return ExactTime::point(t0 + c0 / -c1);
  }
  if (c0 > 0) return polynomial::exact_failure(gap, t0, false);
  // Touching or overlapping: approaching collides now, else the first failure after the
  // gap turns positive.
  if (polynomial::sign_after(gap.derivative(), t0) == Sign::negative) return ExactTime::point(t0);
  return polynomial::exact_failure(gap, t0, true);
}

}  // namespace kinetri::kinetic::certified
