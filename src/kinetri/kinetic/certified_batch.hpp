// Certified mode's filter for many interior edges at once, on AVX2: one edge per lane of a
// 256-bit vector, as flip_batch.hpp does for plain double. At a collision or a flip the
// engine reschedules about 18 edges; certified mode computes for each interior one its
// power ball (certified::power_ball: the flip certificate's coefficients and their error
// bounds), the tentative bound of that ball (certified::no_root_before, i.e.
// polynomial::certified::positive_until) and the contact enclosure of its endpoints
// (certified::contact). Here four edges side by side run the scalar operations in the
// scalar order, each IEEE-rounded (target avx2 alone: GCC contracts to FMA only with fma),
// so every lane's doubles are the scalar ones bit for bit (tests/kinetic/
// certified_batch_test.cpp) and certified event times and hashes cannot move. The
// contact's rare branches (a co-moving pair's test through the motions, a graze or extreme
// magnitudes that need the sign enclosures) are left to the scalar function: the lane says
// so and the caller runs certified::contact for that edge. Other CPUs, compilers and the
// torus keep the scalar path.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>

#include "kinetri/kinetic/certified.hpp"
#include "kinetri/kinetic/flip_batch.hpp"

namespace kinetri::kinetic::detail {

/// Field f of edge i of certified_bounds_avx2's output at certified_batch_index(i, f):
/// f = 0..4 the ball's coefficients c[k], 5..9 its bounds e[k] (n = 4), 10 the ball's
/// positive_until, 11 the contact's outcome code (kContactNone, kContactRoot,
/// kContactUncertain, or kContactScalar: run certified::contact), 12 and 13 its lo and hi
/// (0 unless a root). Groups of four edges, field-major within a group.
inline constexpr std::size_t kCertBatchFields = 14;
inline constexpr double kContactNone = 0, kContactRoot = 1, kContactUncertain = 2, kContactScalar = 3;
inline std::size_t certified_batch_index(std::size_t edge, std::size_t field) {
  return 4 * kCertBatchFields * (edge / 4) + 4 * field + edge % 4;
}
/// The doubles certified_bounds_avx2 writes for n edges.
inline std::size_t certified_batch_size(std::size_t n) { return 4 * kCertBatchFields * ((n + 3) / 4); }

/// The ball of field-major record r (r = &out[certified_batch_index(i, 0)]).
inline certified::Ball certified_batch_ball(const double* r) {
  certified::Ball b;
  for (int k = 0; k < 5; ++k) {
    b.c[k] = r[4 * k];
    b.e[k] = r[4 * (5 + k)];
  }
  b.n = 4;
  return b;
}

}  // namespace kinetri::kinetic::detail

#ifdef KINETRI_POWER_AVX2
#include <immintrin.h>

namespace kinetri::kinetic::detail {

/// The discs of four edges in lanes: g[disc][field], fields x, y, vx, vy, r, dp, dvx, dvy
/// (a CertDisc's first eight doubles: two 32-byte loads and two 4 x 4 transposes, moves only).
__attribute__((target("avx2"), always_inline)) inline void cert_gather_x4(const certified::CertDisc* const* const e[4],
                                                                         __m256d g[4][8]) {
  static_assert(offsetof(certified::CertDisc, m) == 0 && offsetof(MovingDisc<double>, r) == 32 &&
                    offsetof(certified::CertDisc, e) == 40 && sizeof(certified::DiscError) == 24,
                "a CertDisc's x, y, vx, vy, r, dp, dvx, dvy are consecutive doubles");
  for (int disc = 0; disc < 4; ++disc) {
    for (int half = 0; half < 2; ++half) {
      const double* p0 = &e[0][disc]->m.p.x + 4 * half;
      const double* p1 = &e[1][disc]->m.p.x + 4 * half;
      const double* p2 = &e[2][disc]->m.p.x + 4 * half;
      const double* p3 = &e[3][disc]->m.p.x + 4 * half;
      const __m256d r0 = _mm256_loadu_pd(p0), r1 = _mm256_loadu_pd(p1);
      const __m256d r2 = _mm256_loadu_pd(p2), r3 = _mm256_loadu_pd(p3);
      const __m256d x01 = _mm256_unpacklo_pd(r0, r1), y01 = _mm256_unpackhi_pd(r0, r1);
      const __m256d x23 = _mm256_unpacklo_pd(r2, r3), y23 = _mm256_unpackhi_pd(r2, r3);
      g[disc][4 * half + 0] = _mm256_permute2f128_pd(x01, x23, 0x20);
      g[disc][4 * half + 1] = _mm256_permute2f128_pd(y01, y23, 0x20);
      g[disc][4 * half + 2] = _mm256_permute2f128_pd(x01, x23, 0x31);
      g[disc][4 * half + 3] = _mm256_permute2f128_pd(y01, y23, 0x31);
    }
  }
}

/// std::max(a, b) = (a < b) ? b : a per lane: maxpd(b, a) (b > a ? b : a), NaNs and zeros alike.
__attribute__((target("avx2"), always_inline)) inline __m256d std_max_x4(__m256d a, __m256d b) {
  return _mm256_max_pd(b, a);
}
/// std::min(a, b) = (b < a) ? b : a per lane: minpd(b, a).
__attribute__((target("avx2"), always_inline)) inline __m256d std_min_x4(__m256d a, __m256d b) {
  return _mm256_min_pd(b, a);
}
__attribute__((target("avx2"), always_inline)) inline __m256d abs_x4(__m256d v) {
  return _mm256_andnot_pd(_mm256_set1_pd(-0.0), v);
}
__attribute__((target("avx2"), always_inline)) inline __m256d set1(double x) { return _mm256_set1_pd(x); }

/// certified::power_ball(p, q, r, s) of four edges (g's discs 0..3): c[k] and e[k] per lane.
/// The coefficients as power_coefficients_x4 (flip_coefficients' bits, negated exactly); the
/// bound as power_bounds in certified.cpp, from P, V, W over the three rows relative to s.
__attribute__((target("avx2"), always_inline)) inline void power_ball_x4(const __m256d g[4][8], __m256d c[5],
                                                                        __m256d e[5]) {
  constexpr double u = polynomial::certified::kUnit, up = polynomial::certified::kUp;
  __m256d in[3][5], s[5];
  for (int f = 0; f < 5; ++f) {
    s[f] = g[3][f];
    for (int k = 0; k < 3; ++k) in[k][f] = g[k][f];
  }
  const PowerRowX4 a = power_row_x4(in[0], s), b = power_row_x4(in[1], s), cc = power_row_x4(in[2], s);
  __m256d d[5];
  for (int n = 0; n < 5; ++n) d[n] = _mm256_setzero_pd();
  power_term_x4(a, b, cc, false, d);
  power_term_x4(b, a, cc, true, d);
  power_term_x4(cc, a, b, false, d);
  for (int n = 0; n < 5; ++n) c[n] = _mm256_xor_pd(d[n], set1(-0.0));
  // P = max(max(mp_p, mp_q), mp_r) with mp = (|X| < |Y|) ? |Y| : |X|, V alike; W the
  // largest |(r - r_s)(r + r_s)| (power_ball_avx2's order).
  const PowerRowX4* rows[3] = {&a, &b, &cc};
  __m256d mp[3], mv[3], mw[3];
  for (int k = 0; k < 3; ++k) {
    mp[k] = std_max_x4(abs_x4(rows[k]->x), abs_x4(rows[k]->y));
    mv[k] = std_max_x4(abs_x4(rows[k]->u), abs_x4(rows[k]->v));
    mw[k] = abs_x4(_mm256_mul_pd(_mm256_sub_pd(in[k][4], s[4]), _mm256_add_pd(in[k][4], s[4])));
  }
  const __m256d P = std_max_x4(std_max_x4(mp[0], mp[1]), mp[2]);
  const __m256d V = std_max_x4(std_max_x4(mv[0], mv[1]), mv[2]);
  const __m256d W = std_max_x4(std_max_x4(mw[0], mw[1]), mw[2]);
  // dp = max(max(dp_p, dp_q), dp_r) + dp_s; dv = max(dvx max, dvy max) + max(dvx_s, dvy_s).
  const __m256d dp = _mm256_add_pd(std_max_x4(std_max_x4(g[0][5], g[1][5]), g[2][5]), g[3][5]);
  const __m256d ex = std_max_x4(std_max_x4(g[0][6], g[1][6]), g[2][6]);
  const __m256d ey = std_max_x4(std_max_x4(g[0][7], g[1][7]), g[2][7]);
  const __m256d dv = _mm256_add_pd(std_max_x4(ex, ey), std_max_x4(g[3][6], g[3][7]));
  const __m256d kup = set1(up);
  const __m256d P1 = _mm256_mul_pd(kup, _mm256_add_pd(_mm256_mul_pd(P, set1(1 + 2 * u)), dp));
  const __m256d V1 = _mm256_mul_pd(kup, _mm256_add_pd(_mm256_mul_pd(V, set1(1 + 2 * u)), dv));
  const __m256d W1 = _mm256_mul_pd(_mm256_mul_pd(kup, W), set1(1 + 8 * u));
  // The majorant's coefficients at (P, V, W) (m0) and at (P1, V1, W1) (m1).
  __m256d m[2][5];
  const __m256d Ps[2] = {P, P1}, Vs[2] = {V, V1}, Ws[2] = {W, W1};
  for (int l = 0; l < 2; ++l) {
    const __m256d pa = _mm256_mul_pd(Ps[l], Ps[l]), pb = _mm256_mul_pd(Ps[l], Vs[l]), pc = _mm256_mul_pd(Vs[l], Vs[l]);
    m[l][0] = _mm256_mul_pd(pa, _mm256_add_pd(_mm256_mul_pd(set1(2), pa), Ws[l]));
    m[l][1] = _mm256_mul_pd(_mm256_mul_pd(set1(2), pb), _mm256_add_pd(_mm256_mul_pd(set1(4), pa), Ws[l]));
    m[l][2] = _mm256_mul_pd(pc, _mm256_add_pd(_mm256_mul_pd(set1(12), pa), Ws[l]));
    m[l][3] = _mm256_mul_pd(_mm256_mul_pd(set1(8), pb), pc);
    m[l][4] = _mm256_mul_pd(_mm256_mul_pd(set1(2), pc), pc);
  }
  constexpr double k1 = 6 * up * (1 + 64 * u), k0 = 6 * up;
  for (int j = 0; j < 5; ++j)
    e[j] = _mm256_sub_pd(_mm256_mul_pd(set1(k1), m[1][j]), _mm256_mul_pd(set1(k0), m[0][j]));
}

/// polynomial::certified::positive_until of four balls of degree 4 (c[k], e[k] per lane), its
/// operations in its order; its early returns are masks applied at the end. The cube root
/// stays scalar, in the lanes that need it.
__attribute__((target("avx2"), always_inline)) inline __m256d positive_until_x4(const __m256d c[5], const __m256d e[5]) {
  constexpr double tiny = polynomial::certified::kTiny;
  const __m256d zero = _mm256_setzero_pd(), inf = set1(std::numeric_limits<double>::infinity());
  const __m256d c0 = _mm256_mul_pd(_mm256_sub_pd(c[0], e[0]), set1(1 - 0x1p-52));
  // !(c0 > kTiny) || !isfinite(c0) (c0 > kTiny: then not finite is c0 == inf; NaN is caught first).
  __m256d bad = _mm256_or_pd(_mm256_cmp_pd(c0, set1(tiny), _CMP_NGT_UQ), _mm256_cmp_pd(c0, inf, _CMP_EQ_OQ));
  __m256d neg[5], m = zero;
  for (int k = 1; k <= 4; ++k) {
    const __m256d v = _mm256_sub_pd(e[k], c[k]);
    const __m256d has = _mm256_cmp_pd(v, zero, _CMP_NLE_UQ);  // !(v <= 0)
    const __m256d nk = _mm256_mul_pd(v, set1(1 + 0x1p-51));
    // !isfinite(neg[k]) in a lane that has the term: |nk| is not below infinity (NaN too).
    bad = _mm256_or_pd(bad, _mm256_and_pd(has, _mm256_cmp_pd(abs_x4(nk), inf, _CMP_NLT_UQ)));
    neg[k] = _mm256_and_pd(has, nk);
    m = _mm256_add_pd(m, _mm256_and_pd(has, set1(1.0)));
  }
  const __m256d none = _mm256_cmp_pd(m, zero, _CMP_EQ_OQ);
  const __m256d quarter = _mm256_div_pd(c0, _mm256_mul_pd(set1(4.0), m));
  __m256d bound = inf;
  for (int k : {1, 2, 4}) {
    const __m256d has = _mm256_cmp_pd(neg[k], zero, _CMP_GT_OQ);
    const __m256d x = _mm256_div_pd(quarter, neg[k]);
    const __m256d root = k == 1 ? x : k == 2 ? _mm256_sqrt_pd(x) : _mm256_sqrt_pd(_mm256_sqrt_pd(x));
    bound = _mm256_blendv_pd(bound, std_min_x4(bound, root), has);
  }
  {
    const __m256d has = _mm256_cmp_pd(neg[3], zero, _CMP_GT_OQ);
    const __m256d x = _mm256_div_pd(quarter, neg[3]);
    const __m256d cube = _mm256_mul_pd(_mm256_mul_pd(bound, bound), bound);
    // !(cube >= 2^-1000 && x > 1.0001 cube), in lanes that have the term and are not returned early.
    const __m256d skip = _mm256_and_pd(_mm256_cmp_pd(cube, set1(0x1p-1000), _CMP_GE_OQ),
                                       _mm256_cmp_pd(x, _mm256_mul_pd(set1(1.0001), cube), _CMP_GT_OQ));
    const __m256d need = _mm256_andnot_pd(_mm256_or_pd(bad, none), _mm256_andnot_pd(skip, has));
    const int lanes = _mm256_movemask_pd(need);
    if (lanes != 0) {
      alignas(32) double b[4], xs[4];
      _mm256_store_pd(b, bound);
      _mm256_store_pd(xs, x);
      for (int l = 0; l < 4; ++l)
        if (lanes & (1 << l)) b[l] = std::min(b[l], std::cbrt(xs[l]));
      bound = _mm256_load_pd(b);
    }
  }
  bound = _mm256_mul_pd(bound, set1(1 - 0x1p-40));
  // Double while q(2 bound) > c0 / 4, then the early returns (flip_batch.hpp's double_bound_x4).
  return double_bound_x4(c0, neg, bad, none, bound);
}

/// positive_until_x4 on arrays (c[k][lane], e[k][lane] in, out[lane] out), for the tests.
__attribute__((target("avx2"), noinline)) inline void positive_until_x4(const double c[5][4], const double e[5][4],
                                                                       double out[4]) {
  __m256d vc[5], ve[5];
  for (int k = 0; k < 5; ++k) {
    vc[k] = _mm256_loadu_pd(c[k]);
    ve[k] = _mm256_loadu_pd(e[k]);
  }
  _mm256_storeu_pd(out, positive_until_x4(vc, ve));
}

/// certified::contact of discs 0 and 1 (the edge's endpoints) of four edges: the outcome
/// code and lo, hi per lane, the scalar tests in the scalar order. Lanes whose answer needs
/// the co-moving test (V = 0 after the receding test) or the sign enclosures (a graze within
/// the bounds, extreme magnitudes) get kContactScalar.
__attribute__((target("avx2"), always_inline)) inline void contact_x4(const __m256d g[4][8], __m256d& code,
                                                                     __m256d& lo_out, __m256d& hi_out) {
  constexpr double u = polynomial::certified::kUnit, up = polynomial::certified::kUp;
  constexpr double tiny = polynomial::certified::kTiny;
  const __m256d zero = _mm256_setzero_pd(), kup = set1(up);
  const __m256d dx = _mm256_sub_pd(g[0][0], g[1][0]), dy = _mm256_sub_pd(g[0][1], g[1][1]);
  const __m256d dvx = _mm256_sub_pd(g[0][2], g[1][2]), dvy = _mm256_sub_pd(g[0][3], g[1][3]);
  const __m256d P = std_max_x4(abs_x4(dx), abs_x4(dy)), V = std_max_x4(abs_x4(dvx), abs_x4(dvy));
  const __m256d dP = _mm256_mul_pd(kup, _mm256_add_pd(_mm256_add_pd(g[0][5], g[1][5]), _mm256_mul_pd(set1(u), P)));
  const __m256d dva = std_max_x4(g[0][6], g[0][7]), dvb = std_max_x4(g[1][6], g[1][7]);
  const __m256d dV = _mm256_mul_pd(kup, _mm256_add_pd(_mm256_add_pd(dva, dvb), _mm256_mul_pd(set1(u), V)));
  const __m256d bb = _mm256_add_pd(_mm256_mul_pd(dx, dvx), _mm256_mul_pd(dy, dvy));
  // kUp * (6u P V + 2 ((dP V + P dV) + dP dV))
  const __m256d eb = _mm256_mul_pd(
      kup, _mm256_add_pd(_mm256_mul_pd(_mm256_mul_pd(set1(6 * u), P), V),
                         _mm256_mul_pd(set1(2), _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dP, V), _mm256_mul_pd(P, dV)),
                                                              _mm256_mul_pd(dP, dV)))));
  const __m256d v_zero = _mm256_cmp_pd(V, zero, _CMP_EQ_OQ);
  const __m256d receding = _mm256_and_pd(
      _mm256_cmp_pd(bb, eb, _CMP_GE_OQ),
      _mm256_or_pd(_mm256_cmp_pd(eb, set1(tiny), _CMP_GT_OQ), _mm256_and_pd(v_zero, _mm256_cmp_pd(dV, zero, _CMP_EQ_OQ))));
  const __m256d minus_bb = _mm256_xor_pd(bb, set1(-0.0));
  const __m256d not_approaching = _mm256_cmp_pd(minus_bb, _mm256_add_pd(eb, set1(tiny)), _CMP_NGT_UQ);
  const __m256d sigma = _mm256_add_pd(g[0][4], g[1][4]);
  const __m256d c = _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(sigma, sigma));
  // kUp * ((8u P P + 7u sigma sigma) + 2 dP (2 P + dP))
  const __m256d ec = _mm256_mul_pd(
      kup, _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_mul_pd(set1(8 * u), P), P),
                                       _mm256_mul_pd(_mm256_mul_pd(set1(7 * u), sigma), sigma)),
                         _mm256_mul_pd(_mm256_mul_pd(set1(2), dP), _mm256_add_pd(_mm256_mul_pd(set1(2), P), dP))));
  const __m256d ec_tiny = _mm256_add_pd(ec, set1(tiny));
  const __m256d touching = _mm256_cmp_pd(c, _mm256_xor_pd(ec_tiny, set1(-0.0)), _CMP_LE_OQ);
  const __m256d not_apart = _mm256_cmp_pd(c, ec_tiny, _CMP_NGT_UQ);
  const __m256d aa = _mm256_add_pd(_mm256_mul_pd(dvx, dvx), _mm256_mul_pd(dvy, dvy));
  // kUp * (6u V V + 2 dV (2 V + dV))
  const __m256d ea = _mm256_mul_pd(
      kup, _mm256_add_pd(_mm256_mul_pd(_mm256_mul_pd(set1(6 * u), V), V),
                         _mm256_mul_pd(_mm256_mul_pd(set1(2), dV), _mm256_add_pd(_mm256_mul_pd(set1(2), V), dV))));
  // The corners: lane set 0 the lower corner, 1 the upper one.
  const __m256d C0 = _mm256_sub_pd(c, ec), C1 = _mm256_add_pd(c, ec);
  const __m256d B0 = _mm256_sub_pd(bb, eb), B1 = _mm256_add_pd(bb, eb);
  const __m256d A0 = std_max_x4(_mm256_sub_pd(aa, ea), zero), A1 = _mm256_add_pd(aa, ea);
  const __m256d X0 = _mm256_mul_pd(B0, B0), X1 = _mm256_mul_pd(B1, B1);
  const __m256d Y0 = _mm256_mul_pd(A0, C0), Y1 = _mm256_mul_pd(A1, C1);
  const __m256d D0 = _mm256_sub_pd(X0, Y0), D1 = _mm256_sub_pd(X1, Y1);
  const __m256d E0 = _mm256_add_pd(_mm256_mul_pd(set1(5 * u), _mm256_add_pd(X0, Y0)), set1(tiny));
  const __m256d E1 = _mm256_add_pd(_mm256_mul_pd(set1(5 * u), _mm256_add_pd(X1, Y1)), set1(tiny));
  const __m256d sl = _mm256_add_pd(D0, E0), sh = _mm256_sub_pd(D1, E1);
  const __m256d missing = _mm256_cmp_pd(sl, zero, _CMP_LT_OQ);
  const __m256d q0 = _mm256_div_pd(C0, _mm256_sub_pd(_mm256_sqrt_pd(sl), B0));
  const __m256d q1 = _mm256_div_pd(C1, _mm256_sub_pd(_mm256_sqrt_pd(sh), B1));
  const __m256d lo = _mm256_mul_pd(q0, set1(1 - 0x1p-50)), hi = _mm256_mul_pd(q1, set1(1 + 0x1p-50));
  const __m256d enclosed = _mm256_and_pd(
      _mm256_and_pd(_mm256_cmp_pd(sh, zero, _CMP_GT_OQ), _mm256_cmp_pd(lo, set1(0x1p-1000), _CMP_GE_OQ)),
      _mm256_and_pd(_mm256_cmp_pd(q1, set1(0x1p-1000), _CMP_GE_OQ),
                    _mm256_cmp_pd(hi, set1(std::numeric_limits<double>::infinity()), _CMP_LT_OQ)));
  // The scalar function's returns, the last one first, each overridden by the earlier ones.
  __m256d k = _mm256_blendv_pd(set1(kContactScalar), set1(kContactRoot), enclosed);
  __m256d l = _mm256_and_pd(enclosed, lo), h = _mm256_and_pd(enclosed, hi);
  k = _mm256_blendv_pd(k, set1(kContactNone), missing);
  l = _mm256_andnot_pd(missing, l);
  h = _mm256_andnot_pd(missing, h);
  const __m256d uncertain = _mm256_or_pd(not_approaching, _mm256_andnot_pd(touching, not_apart));
  const __m256d early = _mm256_or_pd(uncertain, touching);  // uncertain, or a root at 0
  k = _mm256_blendv_pd(k, _mm256_blendv_pd(set1(kContactRoot), set1(kContactUncertain), uncertain), early);
  l = _mm256_andnot_pd(early, l);
  h = _mm256_andnot_pd(early, h);
  k = _mm256_blendv_pd(k, set1(kContactScalar), v_zero);
  k = _mm256_blendv_pd(k, set1(kContactNone), receding);
  const __m256d decided = _mm256_or_pd(v_zero, receding);
  lo_out = _mm256_andnot_pd(decided, l);
  hi_out = _mm256_andnot_pd(decided, h);
  code = k;
}

/// For n interior edges (edge i: discs e[4 i .. 4 i + 3], power_ball's p, q, r, s, with p
/// and q the edge's endpoints): out as certified_batch_index says, bit for bit the scalar
/// results. Four edges at a time; the last group repeats its last edge in the unused lanes.
__attribute__((target("avx2"), noinline)) inline void certified_bounds_avx2(const certified::CertDisc* const* e,
                                                                           std::size_t n, double* out) {
  for (std::size_t i = 0; i < n; i += 4, out += 4 * kCertBatchFields) {
    const certified::CertDisc* const* q[4];
    for (std::size_t l = 0; l < 4; ++l) q[l] = e + 4 * (i + l < n ? i + l : n - 1);
    __m256d g[4][8];
    cert_gather_x4(q, g);
    __m256d c[5], err[5];
    power_ball_x4(g, c, err);
    for (int k = 0; k < 5; ++k) {
      _mm256_storeu_pd(out + 4 * k, c[k]);
      _mm256_storeu_pd(out + 4 * (5 + k), err[k]);
    }
    _mm256_storeu_pd(out + 40, positive_until_x4(c, err));
    __m256d code, lo, hi;
    contact_x4(g, code, lo, hi);
    _mm256_storeu_pd(out + 44, code);
    _mm256_storeu_pd(out + 48, lo);
    _mm256_storeu_pd(out + 52, hi);
  }
}

}  // namespace kinetri::kinetic::detail
#endif
