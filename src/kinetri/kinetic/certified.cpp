// Error bounds of the engine's certificates and their exact counterparts (certified.hpp).
// The bounds follow docs/certified.md, section "Coefficient bounds": inputs are the discs'
// computed states at now, each within DiscError of the exact state; every bound is a sum
// of nonnegative terms computed in double and multiplied by kUp.
#include "kinetri/kinetic/certified.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "kinetri/kinetic/certificates.hpp"

namespace kinetri::kinetic::certified {

using number::Rational;
using polynomial::certified::kTiny;
using polynomial::certified::kUp;

namespace {

constexpr double u = polynomial::certified::kUnit;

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
Ball orient_ball_rows(const CertDisc& ca, const CertDisc& cb, const CertDisc& cc);

/// Lowers the degree of a certificate whose high coefficients are exactly zero, both
/// computed (every contribution has a factor that is exactly 0) and exact; keeps it when a
/// computed coefficient above the claimed degree is not 0 (then nothing is claimed).
void lower_degree(Ball& b, int n) {
  for (int k = n + 1; k <= b.n; ++k)
    if (b.c[k] != 0) return;
  for (int k = n + 1; k <= b.n; ++k) b.e[k] = 0;
  b.n = n;
}
}  // namespace

std::optional<Ball> power_ball_comoving(const CertDisc& cp, const CertDisc& cq, const CertDisc& cr,
                                        const CertDisc& cs) {
  // Co-moving discs (free fall from rest, a rigid cluster): with one of them as the
  // reference row s, their rows have no velocity at all, exactly, and a product
  // X_a(t) Y_b(t) Z_c(t) has degree [a moves] + [b moves] + 2 [c moves]: with k moving rows
  // the certificate has degree 0, 2, 3 or 4 (k = 0 .. 3). The power determinant alternates
  // under permutations, so a reordering only changes its sign.
  const CertDisc* d[4] = {&cp, &cq, &cr, &cs};
  int best = 3, best_count = 0;
  for (int i = 0; i < 4; ++i) {
    int count = 0;
    for (int j = 0; j < 4; ++j) count += j != i && comoving(*d[i], *d[j]);
    if (count > best_count) {
      best = i;
      best_count = count;
    }
  }
  if (best_count == 0) return std::nullopt;
  // Move disc `best` to the reference position: the transposition (best, 3) flips the sign.
  std::swap(d[best], d[3]);
  Ball b = power_ball(*d[0], *d[1], *d[2], *d[3]);
  if (best != 3) b = polynomial::certified::negated(b);
  static constexpr int degree_for_moving[4] = {0, 2, 3, 4};
  lower_degree(b, degree_for_moving[3 - best_count]);
  return b;
}

Ball orient_ball(const CertDisc& ca, const CertDisc& cb, const CertDisc& cc) {
  // As power_ball: orient(a, b, c) relative to a; a row co-moving with the reference has no
  // velocity, and the degree is the number of moving rows. Transpositions flip the sign.
  const CertDisc* d[3] = {&ca, &cb, &cc};
  int best = -1, best_count = 0;
  for (int i = 0; i < 3; ++i) {
    int count = 0;
    for (int j = 0; j < 3; ++j) count += j != i && d[i]->m.v.x == d[j]->m.v.x && d[i]->m.v.y == d[j]->m.v.y &&
                                         comoving(*d[i], *d[j]);
    if (count > best_count) {
      best = i;
      best_count = count;
    }
  }
  if (best < 0) return orient_ball_rows(ca, cb, cc);
  std::swap(d[best], d[0]);
  Ball b = orient_ball_rows(*d[0], *d[1], *d[2]);
  if (best != 0) b = polynomial::certified::negated(b);
  lower_degree(b, 2 - best_count);
  return b;
}

std::optional<Ball> orient_ball_still(const CertDisc& ca, const CertDisc& cb, const CertDisc& cc) {
  // An axis along which the three velocities are equal and exact (zero velocity error: no
  // gravity along it, or no time elapsed) makes both relative velocities along it exactly
  // 0, computed and exact, so the t^2 coefficient U_b V_c - V_b U_c is exactly 0; the
  // computed one is 0 V_c - V_b 0 = 0, which lower_degree checks (it keeps the degree
  // otherwise). The other coefficients' bounds stand as they are.
  const bool x_still =
      ca.m.v.x == cb.m.v.x && cb.m.v.x == cc.m.v.x && ca.e.dvx == 0 && cb.e.dvx == 0 && cc.e.dvx == 0;
  const bool y_still =
      ca.m.v.y == cb.m.v.y && cb.m.v.y == cc.m.v.y && ca.e.dvy == 0 && cb.e.dvy == 0 && cc.e.dvy == 0;
  if (!x_still && !y_still) return std::nullopt;
  Ball b = orient_ball(ca, cb, cc);
  if (b.n <= 1) return std::nullopt;
  lower_degree(b, 1);
  if (b.n != 1) return std::nullopt;
  return b;
}

namespace {

// Two doubles side by side (SSE2 on x86-64, plain scalar code elsewhere): power_ball's
// bound runs its two sets of magnitudes through the same operations in lanes. Every lane
// operation is the IEEE operation the scalar code did, so the bounds are the same bit for
// bit (tests/certified: PowerBallBoundsAreTheScalarOnes compares them with a copy of the
// scalar formula).
typedef double Lanes2 __attribute__((vector_size(16)));
typedef long long Mask2 __attribute__((vector_size(16)));
inline Lanes2 load2(const double* p) {
  Lanes2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline Lanes2 abs2(Lanes2 v) {
  const Mask2 m = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  return reinterpret_cast<Lanes2>(reinterpret_cast<Mask2>(v) & m);
}
/// std::max per lane (a < b ? b : a; maxpd(b, a) on SSE2, the same for NaN and zeros).
inline Lanes2 max2(Lanes2 a, Lanes2 b) { return a < b ? b : a; }

}  // namespace

namespace {

/// The bound's second half, shared by both paths: from the majorants' inputs P, V, W (the
/// largest |X|, |Y|; |U|, |V|; |W| over the three rows relative to s) and the discs'
/// error bounds to the five e_k, stored into out.e (docs/certified.md, section 3).
[[gnu::always_inline]] inline void power_bounds(double P, double V, double W, const CertDisc& cp, const CertDisc& cq,
                                                const CertDisc& cr, const CertDisc& cs, Ball& out) {
  // dp = max dp + dp_s, dv = max (dvx, dvy) + dv_s: lanes (dp, dvx) and (dvx, dvy).
  const Lanes2 e0 = max2(max2(load2(&cp.e.dp), load2(&cq.e.dp)), load2(&cr.e.dp));
  const Lanes2 e1 = max2(max2(load2(&cp.e.dvx), load2(&cq.e.dvx)), load2(&cr.e.dvx));
  const double dp = e0[0] + cs.e.dp;
  const double dv = std::max(e1[0], e1[1]) + dv_of(cs.e);
  // Upper bounds of P + dP, V + dV, W + dW (dP = dp + u P: the subtraction's rounding).
  const Lanes2 pv = {P, V}, dpv = {dp, dv};
  const Lanes2 pv1 = kUp * (pv * (1 + 2 * u) + dpv);
  const double W1 = kUp * W * (1 + 8 * u);
  // The coefficients of 2 L(t)^2 + W L(t), L(t) = (P + V t)^2: the majorant of one product
  // X_i(t) Y_j(t) Z_k(t) of the power determinant (Z = X^2 + Y^2 - W + 2(XU + YV) t +
  // (U^2 + V^2) t^2 is majorized by 2 L(t) + W); at (P, V, W) in lane 0 (m0), at (P1, V1,
  // W1) in lane 1 (m1).
  const Lanes2 Pl = {P, pv1[0]}, Vl = {V, pv1[1]}, Wl = {W, W1};
  const Lanes2 a = Pl * Pl, b = Pl * Vl, c = Vl * Vl;
  const Lanes2 m[5] = {a * (2 * a + Wl), 2 * b * (4 * a + Wl), c * (12 * a + Wl), 8 * b * c, 2 * c * c};
  // Six products, each majorized by the majorant: the inputs are within dP, dV, dW of
  // the exact ones, so the exact coefficient is within 6 (m1 - m0) of the value at the
  // computed inputs, and the rounding adds 6 16u m0. The majorants carry about gamma_6
  // each and the difference rounds: 6 kUp (m1 (1 + 64u) - m0) covers all of it.
  constexpr double k1 = 6 * kUp * (1 + 64 * u), k0 = 6 * kUp;
  const Lanes2 k = {k0, k1};
  // Two coefficients a step: e_j = q_j[1] - q_j[0] with the lanes regrouped by coefficient
  // (the same products and differences; the scalar loop spent about 40 instructions a
  // ball moving single lanes).
  const Lanes2 q[5] = {k * m[0], k * m[1], k * m[2], k * m[3], k * m[4]};
  for (int j = 0; j < 4; j += 2) {
    const Lanes2 hi = {q[j][1], q[j + 1][1]}, lo = {q[j][0], q[j + 1][0]};
    const Lanes2 e2 = hi - lo;
    std::memcpy(&out.e[j], &e2, sizeof e2);
  }
  out.e[4] = q[4][1] - q[4][0];
}

#ifdef KINETRI_POWER_AVX2
typedef double Lanes4 __attribute__((vector_size(32)));
typedef long long Mask4 __attribute__((vector_size(32)));

/// power_ball on AVX2 in one function: detail::power_coefficients_avx2's operations for
/// the coefficients (each lane the same IEEE operations in the same order, so the same
/// doubles; no FMA: the target is avx2 alone), and the majorants' inputs P, V, W read from
/// its row vectors X, Y, U, V and W = (r - r_s)(r + r_s) instead of recomputing them from
/// the discs: the same differences and products, and a maximum of the same finite doubles
/// (the order of a maximum does not change its value; NaN inputs make the coefficients NaN,
/// which no decision trusts). About 40 instructions fewer than the kernel's call followed
/// by the bound (the call, its result through memory, 14 subtractions and products again).
/// CertifiedBitIdentity.PowerBallBoundsAreTheScalarOnes compares c and e with the kernel and
/// the scalar bound.
__attribute__((target("avx2"))) Ball power_ball_avx2(const CertDisc& cp, const CertDisc& cq, const CertDisc& cr,
                                                     const CertDisc& cs) {
  using V4 = Lanes4;
  using I4 = Mask4;
  const MovingDisc<double>&p = cp.m, &q = cq.m, &r = cr.m, &s = cs.m;
  // Lanes 0-2: the rows of p, q, r relative to s (lane 3 is unused), as the kernel.
  const V4 px = {p.p.x, q.p.x, r.p.x, 0}, py = {p.p.y, q.p.y, r.p.y, 0};
  const V4 vx = {p.v.x, q.v.x, r.v.x, 0}, vy = {p.v.y, q.v.y, r.v.y, 0};
  const V4 rr = {p.r, q.r, r.r, 0};
  const V4 x = px - s.p.x, uu = vx - s.v.x, y = py - s.p.y, v = vy - s.v.y;
  const V4 w = (rr - s.r) * (rr + s.r);
  const V4 z0 = x * x + y * y - w;
  const V4 z1 = 2.0 * (x * uu + y * v);
  const V4 z2 = uu * uu + v * v;
  const I4 jm = {1, 0, 0, 3}, km = {2, 2, 1, 3};
  const V4 jy = __builtin_shuffle(y, jm), jv = __builtin_shuffle(v, jm), jz0 = __builtin_shuffle(z0, jm),
           jz1 = __builtin_shuffle(z1, jm), jz2 = __builtin_shuffle(z2, jm);
  const V4 ky = __builtin_shuffle(y, km), kv = __builtin_shuffle(v, km), kz0 = __builtin_shuffle(z0, km),
           kz1 = __builtin_shuffle(z1, km), kz2 = __builtin_shuffle(z2, km);
  const V4 m0 = jy * kz0 - ky * jz0;
  const V4 m1 = jy * kz1 + jv * kz0 - ky * jz1 - kv * jz0;
  const V4 m2 = jy * kz2 + jv * kz1 - ky * jz2 - kv * jz1;
  const V4 m3 = jv * kz2 - kv * jz2;
  const V4 t0 = x * m0, t1 = x * m1 + uu * m0, t2 = x * m2 + uu * m1, t3 = x * m3 + uu * m2, t4 = uu * m3;
  const V4 a01 = __builtin_shuffle(t0, t1, I4{0, 4, 2, 6}), b01 = __builtin_shuffle(t0, t1, I4{1, 5, 3, 7});
  const V4 a23 = __builtin_shuffle(t2, t3, I4{0, 4, 2, 6}), b23 = __builtin_shuffle(t2, t3, I4{1, 5, 3, 7});
  const V4 l0 = __builtin_shuffle(a01, a23, I4{0, 1, 4, 5}), l1 = __builtin_shuffle(b01, b23, I4{0, 1, 4, 5});
  const V4 l2 = __builtin_shuffle(a01, a23, I4{2, 3, 6, 7});
  const V4 zero = {0, 0, 0, 0};
  const V4 sum = ((zero + l0) - l1) + l2;  // d = 0, then + term a, - term b, + term c
  const double d4 = ((0.0 + t4[0]) - t4[1]) + t4[2];
  Ball out;
  out.n = 4;
  const V4 c4 = -sum;  // c = -d, exact
  std::memcpy(&out.c[0], &c4, sizeof c4);
  out.c[4] = -d4;
  // The majorants' inputs from lanes 0-2 (lane 3 holds -s, not a row).
  const I4 mask = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  // (No lambdas here: they would not inherit the target attribute.)
  const V4 ax = reinterpret_cast<V4>(reinterpret_cast<I4>(x) & mask),
           ay = reinterpret_cast<V4>(reinterpret_cast<I4>(y) & mask),
           au = reinterpret_cast<V4>(reinterpret_cast<I4>(uu) & mask),
           av = reinterpret_cast<V4>(reinterpret_cast<I4>(v) & mask),
           mw = reinterpret_cast<V4>(reinterpret_cast<I4>(w) & mask);
  const V4 mp = ax < ay ? ay : ax, mv = au < av ? av : au;
  const double P = std::max(std::max(mp[0], mp[1]), mp[2]);
  const double V = std::max(std::max(mv[0], mv[1]), mv[2]);
  const double W = std::max(std::max(mw[0], mw[1]), mw[2]);
  power_bounds(P, V, W, cp, cq, cr, cs, out);
  return out;
}
#endif

}  // namespace

Ball power_ball(const CertDisc& cp, const CertDisc& cq, const CertDisc& cr, const CertDisc& cs) {
#ifdef KINETRI_POWER_AVX2
  if (detail::have_avx2()) return power_ball_avx2(cp, cq, cr, cs);
#endif
  const MovingDisc<double>& s = cs.m;
  // The operations of polynomial::power_coefficients in the same order (flip_coefficients;
  // the rounding analysis is that of its longest path: 11 roundings), negated below.
  double d[5];
  flip_coefficients(cp.m, cq.m, cr.m, cs.m, d);
  // Semi-static majorants over the three rows relative to s: |X|, |Y| <= P, |U|, |V| <= V,
  // |W| <= W (each the largest of its magnitudes; a maximum of finite doubles is the same
  // whatever the order, so lanes (x, y) are reduced first).
  const Lanes2 sp = load2(&s.p.x), sv = load2(&s.v.x);
  Lanes2 mp = abs2(load2(&cp.m.p.x) - sp), mv = abs2(load2(&cp.m.v.x) - sv);
  mp = max2(max2(mp, abs2(load2(&cq.m.p.x) - sp)), abs2(load2(&cr.m.p.x) - sp));
  mv = max2(max2(mv, abs2(load2(&cq.m.v.x) - sv)), abs2(load2(&cr.m.v.x) - sv));
  const Lanes2 rr = {cp.m.r, cq.m.r};
  const Lanes2 wpq = abs2((rr - s.r) * (rr + s.r));
  const double P = std::max(mp[0], mp[1]), V = std::max(mv[0], mv[1]);
  const double W = std::max(std::max(wpq[0], wpq[1]), std::fabs((cr.m.r - s.r) * (cr.m.r + s.r)));
  // The ball is filled only now, every field at once: declared before the kernel's call,
  // its zero initialization was stored and then overwritten (a dozen stores a call).
  Ball out;
  out.n = 4;
  for (int k = 0; k <= 4; ++k) out.c[k] = -d[k];
  power_bounds(P, V, W, cp, cq, cr, cs, out);
  return out;
}

namespace {

Ball orient_ball_rows(const CertDisc& ca, const CertDisc& cb, const CertDisc& cc) {
  const MovingDisc<double>&a = ca.m, &b = cb.m, &c = cc.m;
  // orient_certificate(a, b, c) = X_b Y_c - Y_b X_c over Polynomial<double>, spelled out
  // (the generic products and their degree bookkeeping cost about as much as the bound):
  // a product's coefficient k is 0 + the sum of its terms x_i y_j (i + j = k) in the order
  // of i, each term present or, when its factor was trimmed away as an exact zero, a
  // signed zero that leaves the sum as it is (0 + -0 = +0 under round to nearest). So the
  // doubles are the same bit for bit (tests/certified/bit_identity_test.cpp).
  const double xb0 = b.p.x - a.p.x, xb1 = b.v.x - a.v.x, yb0 = b.p.y - a.p.y, yb1 = b.v.y - a.v.y;
  const double xc0 = c.p.x - a.p.x, xc1 = c.v.x - a.v.x, yc0 = c.p.y - a.p.y, yc1 = c.v.y - a.v.y;
  Ball out;
  out.n = 2;
  out.c[0] = (0.0 + xb0 * yc0) - (0.0 + yb0 * xc0);
  out.c[1] = ((0.0 + xb0 * yc1) + xb1 * yc0) - ((0.0 + yb0 * xc1) + yb1 * xc0);
  out.c[2] = (0.0 + xb1 * yc1) - (0.0 + yb1 * xc1);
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

}  // namespace

Failure contact(const CertDisc& ca, const CertDisc& cb) {
  const MovingDisc<double>&a = ca.m, &b = cb.m;
  const DiscError &ea = ca.e, &eb = cb.e;
  // The same operations as polynomial::collision_time, each with its bound.
  const double dx = a.p.x - b.p.x, dy = a.p.y - b.p.y, dvx = a.v.x - b.v.x, dvy = a.v.y - b.v.y;
  const double P = std::max(std::fabs(dx), std::fabs(dy)), V = std::max(std::fabs(dvx), std::fabs(dvy));
  const double dP = kUp * (ea.dp + eb.dp + u * P), dV = kUp * (dv_of(ea) + dv_of(eb) + u * V);
  const double bb = dx * dvx + dy * dvy;
  const double eb_ = kUp * (6 * u * P * V + 2 * (dP * V + P * dV + dP * dV));
  // b >= 0: receding. An exactly zero relative velocity (V = dV = 0) is exact.
  if (bb >= eb_ && (eb_ > kTiny || (V == 0 && dV == 0))) return {Outcome::none};
  // Co-moving discs: relative velocity exactly 0, so b = 0 and the pair is "receding" (no
  // event), exactly. Their computed velocities are the same doubles (the same motion, time
  // and gravity: cert_disc), so dvx = dvy = 0 and V = 0; only then is the test (two loads
  // through the motions' pointers) run. The answer is the one of testing it first.
  if (V == 0 && comoving(ca, cb)) return {Outcome::none};
  if (!(-bb > eb_ + kTiny)) return {};
  const double sigma = a.r + b.r;
  const double c = dx * dx + dy * dy - sigma * sigma;
  const double ec = kUp * (8 * u * P * P + 7 * u * sigma * sigma + 2 * dP * (2 * P + dP));
  if (c <= -(ec + kTiny)) return {Outcome::root, 0, 0};  // approaching and touching: now
  if (!(c > ec + kTiny)) return {};
  const double aa = dvx * dvx + dvy * dvy;
  const double ea_ = kUp * (6 * u * V * V + 2 * dV * (2 * V + dV));
  {
    // The contact time from the corners of the coefficients' box (docs/certified.md,
    // "Contact enclosures from the corners"): the exact b, c, a lie in [bb -+ eb_],
    // [c -+ ec], [max(aa - ea_, 0), aa + ea_], so for t >= 0 the exact contact polynomial
    // lies between the lower corner's gL and the upper corner's gH, and (c > 0, b < 0) its
    // first root lies between theirs: tL <= F <= tH. Lane 0 is the lower corner, lane 1 the
    // upper one. E bounds the rounding of the discriminants (with kTiny for underflow), so
    // sl >= the lower corner's discriminant and sh <= the upper one's: sl < 0 means gL (and
    // the exact polynomial above it) never reaches 0, a miss; sh > 0 that gH dips below 0
    // after tH, so the exact one does: a contact in [tL, tH]. Then tL >= q0 (1 - 4.6u) and
    // tH <= q1 (1 + 4.6u) (every other step rounds relatively: the operands are normal), so
    // lo = q0 (1 - 2^-50) < tL and hi = q1 (1 + 2^-50) > tH.
    const Lanes2 C = {c - ec, c + ec}, B = {bb - eb_, bb + eb_}, A = {std::max(aa - ea_, 0.0), aa + ea_};
    const Lanes2 X = B * B, Y = A * C, D = X - Y, E = 5 * u * (X + Y) + kTiny;
    const double sl = D[0] + E[0], sh = D[1] - E[1];
    if (sl < 0) return {Outcome::none};  // missing
    if (sh > 0) {
      const Lanes2 S = {std::sqrt(sl), std::sqrt(sh)};
      const Lanes2 q = C / (S - B);
      const double lo = q[0] * (1 - 0x1p-50), hi = q[1] * (1 + 0x1p-50);
      if (lo >= 0x1p-1000 && q[1] >= 0x1p-1000 && hi < std::numeric_limits<double>::infinity())
        return {Outcome::root, lo, hi};
    }
    // A graze within the bounds, or extreme magnitudes: the signs at both ends decide.
  }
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
  // value and bound are templates: lo and hi are evaluated side by side in two lanes (the
  // same operations per lane as on one double).
  const auto value = [&](auto x) { return c + x * (b2 + x * aa); };
  const auto bound = [&](auto x) {
    return kUp * (ec + x * (eb2 + x * ea_) + 5 * u * (ac + x * (abb + x * aaa))) + kTiny;
  };
  const double slope = std::fabs(b2 + 2 * aa * t);
  double delta = std::max(t * 0x1p-50, slope > 0 ? 2 * bound(t) / slope : 0.0);
  for (int attempt = 0; attempt < 4; ++attempt, delta *= 16) {
    const double lo = t - delta, hi = t + delta;
    if (!(lo > 0) || !std::isfinite(hi)) return {};
    const Lanes2 x = {lo, hi};
    const Lanes2 v = value(x), e = bound(x);
    if (v[0] > e[0] && -v[1] > e[1]) return {Outcome::root, lo, hi};
  }
  return {};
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
                                                   const polynomial::MovingDisc<Rational>& b, polynomial::ExactTime& t0) {
  using polynomial::ExactTime;
  const Rational dvx = a.vx - b.vx, dvy = a.vy - b.vy;
  const Rational dx = a.x - b.x, dy = a.y - b.y;
  const Rational sigma = a.r + b.r;
  const Rational aa = dvx * dvx + dvy * dvy;
  // The gap |dx + dv t|^2 - sigma^2 and its half slope (dx + dv t).dv, at t0.
  const polynomial::RationalPolynomial gap{dx * dx + dy * dy - sigma * sigma, 2 * (dx * dvx + dy * dvy), aa};
  const polynomial::RationalPolynomial slope{dx * dvx + dy * dvy, aa};
  if (polynomial::exact_sign_at(slope, t0) != Sign::negative) return std::nullopt;  // receding
  if (polynomial::exact_sign_at(gap, t0) != Sign::positive) return t0;  // approaching and touching: now
  const Rational b0 = dx * dvx + dy * dvy;
  const Rational disc = b0 * b0 - aa * gap[0];  // invariant under a shift of time
  if (disc < 0) return std::nullopt;
  const Rational vertex = -b0 / aa;  // the minimum of the gap, after t0
  if (disc == 0) return ExactTime::point(vertex);  // a graze: its touching time
  // The smaller root: the gap is > 0 at t0's upper end (no root of it in t0's interval
  // after exact_sign_at) and < 0 at the vertex.
  ExactTime t;
  t.is_point = false;
  t.lo = t0.hi;
  t.hi = vertex;
  t.s = gap;
  return t;
}

std::optional<polynomial::ExactTime> exact_static_wall(const polynomial::MovingDisc<Rational>& d, std::uint32_t wall,
                                                       double width, double height, const Rational& gx,
                                                       const Rational& gy, polynomial::ExactTime& t0) {
  using polynomial::ExactTime;
  const bool x_axis = wall < 2;
  const Rational& p = x_axis ? d.x : d.y;
  const Rational& v = x_axis ? d.vx : d.vy;
  const Rational half_g = (x_axis ? gx : gy) / 2;
  polynomial::RationalPolynomial gap;
  if (wall % 2 == 0) gap = polynomial::RationalPolynomial{p - d.r, v, half_g};
  else gap = polynomial::RationalPolynomial{Rational(x_axis ? width : height) - d.r - p, -v, -half_g};
  const polynomial::RationalPolynomial slope = gap.derivative();
  const Sign s0 = polynomial::exact_sign_at(gap, t0);
  if (number::sign_of(half_g) == Sign::zero && s0 == Sign::positive) {
    // Linear: closing iff the (constant) slope is negative; its root is rational.
    if (!(gap[1] < 0)) return std::nullopt;
    return ExactTime::point(gap[0] / -gap[1]);
  }
  if (s0 == Sign::positive) return polynomial::exact_failure_after(gap, t0, false);
  // Touching or overlapping: approaching collides now, else the first failure after the
  // gap turns positive.
  if (polynomial::exact_sign_after(slope, t0) == Sign::negative) return t0;
  return polynomial::exact_failure_after(gap, t0, true);
}

}  // namespace kinetri::kinetic::certified
