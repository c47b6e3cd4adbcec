// Flip certificates of many edges at once, for double on AVX2: one edge per lane of a
// 256-bit vector. At a collision the engine reschedules about 18 edges; each builds its
// quartic (flip_coefficients) and bounds its first root (no_root_before), scalar code full
// of divisions and square roots whose latencies one edge cannot hide. Four edges side by
// side run the same operations in the same order, each IEEE-rounded (the target is avx2
// alone: GCC contracts to FMA only with fma), so every lane's result is the scalar one bit
// for bit, signs of zeros included (tests/kinetic/flip_batch_test.cpp), and the engine's
// event sequence cannot move. Where the CPU has AVX-512 the engine runs the same kernel eight
// edges a vector (flip_bounds_avx512, flip_batch_avx512.cpp, the same bits and layout). Other
// CPUs and compilers keep the scalar path.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "kinetri/kinetic/certificates.hpp"

#ifdef KINETRI_POWER_AVX2
#include <immintrin.h>

namespace kinetri::kinetic::detail {

/// The end that no_root_before_x4 and certified_batch.hpp's positive_until_x4 share (their
/// scalar functions end alike): double the tentative bound while q(2 bound) > c0 / 4, at most
/// six times, lane by lane, in the lanes not returned early (neg[k]: the magnitudes of the
/// negative terms, 0 where none); then isfinite(bound) ? bound : 0 (bound >= 0 or NaN), and
/// the early returns: 0 in the `bad` lanes, infinity in the `none` lanes (m == 0).
__attribute__((target("avx2"), always_inline)) inline __m256d double_bound_x4(__m256d c0, const __m256d neg[5],
                                                                             __m256d bad, __m256d none, __m256d bound) {
  const __m256d inf = _mm256_set1_pd(std::numeric_limits<double>::infinity());
  const __m256d two = _mm256_set1_pd(2.0), quarter_c0 = _mm256_div_pd(c0, _mm256_set1_pd(4.0));
  __m256d active = _mm256_andnot_pd(_mm256_or_pd(bad, none), _mm256_castsi256_pd(_mm256_set1_epi64x(-1)));
  for (int step = 0; step < 6 && _mm256_movemask_pd(active) != 0; ++step) {
    const __m256d t = _mm256_mul_pd(two, bound);
    // q(t) = c0 - t * (neg1 + t * (neg2 + t * (neg3 + t * neg4)))
    const __m256d h = _mm256_add_pd(neg[1], _mm256_mul_pd(t, _mm256_add_pd(neg[2], _mm256_mul_pd(t, _mm256_add_pd(neg[3], _mm256_mul_pd(t, neg[4]))))));
    const __m256d q = _mm256_sub_pd(c0, _mm256_mul_pd(t, h));
    active = _mm256_and_pd(active, _mm256_cmp_pd(q, quarter_c0, _CMP_GT_OQ));
    bound = _mm256_blendv_pd(bound, _mm256_mul_pd(bound, two), active);
  }
  bound = _mm256_and_pd(_mm256_cmp_pd(bound, inf, _CMP_LT_OQ), bound);
  bound = _mm256_blendv_pd(bound, inf, none);
  return _mm256_andnot_pd(bad, bound);
}

/// no_root_before(Polynomial::negated(d)) in each lane, from the determinant's coefficients
/// d[k] (k = 0..4) of four certificates: the certificate's c_k is -d[k] (+0 above its degree,
/// where d[k] is zero or NaN: negated() trims those, and they are never negative), so c0 =
/// -d[0] and the negative terms are those with d[k] > 0, |c_k| = d[k] exactly. Each lane
/// computes no_root_before's operations in its order; its early returns are masks applied at
/// the end (a masked-out lane computes garbage, never used). The cube root stays scalar, for
/// the lanes whose argument does not exceed 1.0001 bound^3 (the rare ones).
__attribute__((target("avx2"), always_inline)) inline __m256d no_root_before_x4(const __m256d d[5]) {
  const __m256d zero = _mm256_setzero_pd(), inf = _mm256_set1_pd(std::numeric_limits<double>::infinity());
  const __m256d sign = _mm256_set1_pd(-0.0);
  const __m256d c0 = _mm256_xor_pd(d[0], sign);  // -d[0]
  // !(c0 > 0) || !isfinite(c0): the certificate is not valid now (or double cannot say).
  __m256d bad = _mm256_or_pd(_mm256_cmp_pd(c0, zero, _CMP_NGT_UQ), _mm256_cmp_pd(c0, inf, _CMP_NLT_UQ));
  __m256d neg[5], m = zero;
  const __m256d one = _mm256_set1_pd(1.0);
  for (int k = 1; k <= 4; ++k) {
    const __m256d is_neg = _mm256_cmp_pd(d[k], zero, _CMP_GT_OQ);  // c_k < 0
    neg[k] = _mm256_and_pd(is_neg, d[k]);
    bad = _mm256_or_pd(bad, _mm256_cmp_pd(neg[k], inf, _CMP_EQ_OQ));  // !isfinite(neg[k])
    m = _mm256_add_pd(m, _mm256_and_pd(is_neg, one));                 // ++m (exact small integers)
  }
  const __m256d none = _mm256_cmp_pd(m, zero, _CMP_EQ_OQ);
  const __m256d four_m = _mm256_mul_pd(_mm256_set1_pd(4.0), m);  // 4.0 * m
  const __m256d shrink = _mm256_set1_pd(1 - 0x1p-40);
  __m256d bound = inf;
  // The least of the per-term roots, in no_root_before's order: k = 1, 2, 4, then the cube.
  for (int k : {1, 2, 4}) {
    const __m256d has = _mm256_cmp_pd(neg[k], zero, _CMP_NEQ_UQ);
    const __m256d x = _mm256_div_pd(c0, _mm256_mul_pd(four_m, neg[k]));
    const __m256d root = k == 1 ? x : k == 2 ? _mm256_sqrt_pd(x) : _mm256_sqrt_pd(_mm256_sqrt_pd(x));
    const __m256d r = _mm256_mul_pd(root, shrink);
    // std::min(bound, r) is (r < bound) ? r : bound.
    const __m256d take = _mm256_and_pd(has, _mm256_cmp_pd(r, bound, _CMP_LT_OQ));
    bound = _mm256_blendv_pd(bound, r, take);
  }
  {
    const __m256d has = _mm256_cmp_pd(neg[3], zero, _CMP_NEQ_UQ);
    const __m256d x = _mm256_div_pd(c0, _mm256_mul_pd(four_m, neg[3]));
    const __m256d cube = _mm256_mul_pd(_mm256_mul_pd(bound, bound), bound);
    // !(x > 1.0001 * bound^3), in lanes that have the term and are not returned early.
    const __m256d need = _mm256_andnot_pd(
        _mm256_or_pd(bad, none),
        _mm256_and_pd(has, _mm256_cmp_pd(x, _mm256_mul_pd(_mm256_set1_pd(1.0001), cube), _CMP_NGT_UQ)));
    const int lanes = _mm256_movemask_pd(need);
    if (lanes != 0) {
      alignas(32) double b[4], xs[4];
      _mm256_store_pd(b, bound);
      _mm256_store_pd(xs, x);
      for (int l = 0; l < 4; ++l)
        if (lanes & (1 << l)) {
          const double r = std::cbrt(xs[l]) * (1 - 0x1p-40);
          if (r < b[l]) b[l] = r;
        }
      bound = _mm256_load_pd(b);
    }
  }
  // Double while q(2 bound) > c0 / 4, then the early returns.
  return double_bound_x4(c0, neg, bad, none, bound);
}

/// no_root_before_x4 on arrays (d[k][lane] in, out[lane] out), for the tests.
__attribute__((target("avx2"), noinline)) inline void no_root_before_x4(const double d[5][4], double out[4]) {
  __m256d v[5];
  for (int k = 0; k < 5; ++k) v[k] = _mm256_loadu_pd(d[k]);
  _mm256_storeu_pd(out, no_root_before_x4(v));
}

/// Four rows of four consecutive doubles (x, y, vx, vy of four discs) as four columns:
/// out[k] lane l is row l's double k. One 32-byte load a row, then moves only.
__attribute__((target("avx2"), always_inline)) inline void transpose_x4(const double* a, const double* b,
                                                                        const double* c, const double* d,
                                                                        __m256d out[4]) {
  const __m256d r0 = _mm256_loadu_pd(a), r1 = _mm256_loadu_pd(b), r2 = _mm256_loadu_pd(c), r3 = _mm256_loadu_pd(d);
  const __m256d x01 = _mm256_unpacklo_pd(r0, r1), y01 = _mm256_unpackhi_pd(r0, r1);  // x0 x1 vx0 vx1
  const __m256d x23 = _mm256_unpacklo_pd(r2, r3), y23 = _mm256_unpackhi_pd(r2, r3);
  out[0] = _mm256_permute2f128_pd(x01, x23, 0x20);
  out[1] = _mm256_permute2f128_pd(y01, y23, 0x20);
  out[2] = _mm256_permute2f128_pd(x01, x23, 0x31);
  out[3] = _mm256_permute2f128_pd(y01, y23, 0x31);
}

/// The discs of four edges in lanes: g[disc][field], lane l from edge l's discs e[l][0..3]
/// (flip_coefficients' p, q, r, s), fields x, y, vx, vy, r. A disc's x, y, vx, vy are one
/// 32-byte load, then a 4 x 4 transpose (moves only: the values are not touched).
__attribute__((target("avx2"), always_inline)) inline void gather_x4(const MovingDisc<double>* const* const e[4], __m256d g[4][5]) {
  static_assert(sizeof(Vec2<double>) == 16 && offsetof(MovingDisc<double>, v) == 16 &&
                offsetof(MovingDisc<double>, r) == 32, "a disc's x, y, vx, vy, r are consecutive doubles");
  for (int disc = 0; disc < 4; ++disc) {
    const MovingDisc<double>&m0 = *e[0][disc], &m1 = *e[1][disc], &m2 = *e[2][disc], &m3 = *e[3][disc];
    transpose_x4(&m0.p.x, &m1.p.x, &m2.p.x, &m3.p.x, g[disc]);
    g[disc][4] = _mm256_set_pd(m3.r, m2.r, m1.r, m0.r);
  }
}

/// gather_x4 from the discs' records: lane l's disc of edge e[l] at `now` under gravity g,
/// Motion::position_at and velocity_at in their order in each lane (dt = now - t_ref,
/// half = dt dt / 2, x + vx dt + gx half, vx + gx dt: the scalar bits, as no lane contracts to
/// FMA), then the radius. A record's x, y, vx, vy are one 32-byte load and a 4 x 4 transpose.
__attribute__((target("avx2"), always_inline)) inline void gather_free_x4(const FreeDisc<double>* const* const e[4],
                                                                          __m256d now, __m256d gx, __m256d gy,
                                                                          __m256d g[4][5]) {
  static_assert(offsetof(FreeDisc<double>, motion) == 0 && offsetof(Motion<double>, vx) == 16 &&
                    offsetof(Motion<double>, t_ref) == 32 && offsetof(FreeDisc<double>, r) == 40,
                "a record's x, y, vx, vy, t_ref, r are consecutive doubles");
  const __m256d two = _mm256_set1_pd(2.0);
  for (int disc = 0; disc < 4; ++disc) {
    const FreeDisc<double>&m0 = *e[0][disc], &m1 = *e[1][disc], &m2 = *e[2][disc], &m3 = *e[3][disc];
    __m256d c[4];
    transpose_x4(&m0.motion.x, &m1.motion.x, &m2.motion.x, &m3.motion.x, c);
    const __m256d x = c[0], y = c[1], vx = c[2], vy = c[3];
    const __m256d t_ref = _mm256_set_pd(m3.motion.t_ref, m2.motion.t_ref, m1.motion.t_ref, m0.motion.t_ref);
    const __m256d dt = _mm256_sub_pd(now, t_ref);
    const __m256d half = _mm256_div_pd(_mm256_mul_pd(dt, dt), two);
    g[disc][0] = _mm256_add_pd(_mm256_add_pd(x, _mm256_mul_pd(vx, dt)), _mm256_mul_pd(gx, half));
    g[disc][1] = _mm256_add_pd(_mm256_add_pd(y, _mm256_mul_pd(vy, dt)), _mm256_mul_pd(gy, half));
    g[disc][2] = _mm256_add_pd(vx, _mm256_mul_pd(gx, dt));
    g[disc][3] = _mm256_add_pd(vy, _mm256_mul_pd(gy, dt));
    g[disc][4] = _mm256_set_pd(m3.r, m2.r, m1.r, m0.r);
  }
}

/// A row of the power determinant in four lanes: X = x + u t, Y = y + v t, Z = z0 + z1 t + z2 t^2.
struct PowerRowX4 {
  __m256d x, u, y, v, z0, z1, z2;
};

// (Functions, not lambdas: a lambda does not inherit the target attribute, so the
// intrinsics could not be inlined into it.)
__attribute__((target("avx2"), always_inline)) inline PowerRowX4 power_row_x4(const __m256d e[5], const __m256d s[5]) {
  PowerRowX4 o;
  o.x = _mm256_sub_pd(e[0], s[0]);
  o.u = _mm256_sub_pd(e[2], s[2]);
  o.y = _mm256_sub_pd(e[1], s[1]);
  o.v = _mm256_sub_pd(e[3], s[3]);
  // z0 = x x + y y - (r - r_s)(r + r_s)
  o.z0 = _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(o.x, o.x), _mm256_mul_pd(o.y, o.y)),
                       _mm256_mul_pd(_mm256_sub_pd(e[4], s[4]), _mm256_add_pd(e[4], s[4])));
  o.z1 = _mm256_mul_pd(_mm256_set1_pd(2.0), _mm256_add_pd(_mm256_mul_pd(o.x, o.u), _mm256_mul_pd(o.y, o.v)));
  o.z2 = _mm256_add_pd(_mm256_mul_pd(o.u, o.u), _mm256_mul_pd(o.v, o.v));
  return o;
}

/// d -/+= X_i (Y_j Z_k - Y_k Z_j), power_coefficients' term.
__attribute__((target("avx2"), always_inline)) inline void power_term_x4(const PowerRowX4& i, const PowerRowX4& j,
                                                                        const PowerRowX4& k, bool negate,
                                                                        __m256d d[5]) {
  const __m256d m0 = _mm256_sub_pd(_mm256_mul_pd(j.y, k.z0), _mm256_mul_pd(k.y, j.z0));
  // ((j.y k.z1 + j.v k.z0) - k.y j.z1) - k.v j.z0, and m2 alike
  const __m256d m1 = _mm256_sub_pd(
      _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(j.y, k.z1), _mm256_mul_pd(j.v, k.z0)), _mm256_mul_pd(k.y, j.z1)),
      _mm256_mul_pd(k.v, j.z0));
  const __m256d m2 = _mm256_sub_pd(
      _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(j.y, k.z2), _mm256_mul_pd(j.v, k.z1)), _mm256_mul_pd(k.y, j.z2)),
      _mm256_mul_pd(k.v, j.z1));
  const __m256d m3 = _mm256_sub_pd(_mm256_mul_pd(j.v, k.z2), _mm256_mul_pd(k.v, j.z2));
  const __m256d t[5] = {_mm256_mul_pd(i.x, m0), _mm256_add_pd(_mm256_mul_pd(i.x, m1), _mm256_mul_pd(i.u, m0)),
                        _mm256_add_pd(_mm256_mul_pd(i.x, m2), _mm256_mul_pd(i.u, m1)),
                        _mm256_add_pd(_mm256_mul_pd(i.x, m3), _mm256_mul_pd(i.u, m2)), _mm256_mul_pd(i.u, m3)};
  for (int n = 0; n < 5; ++n) d[n] = negate ? _mm256_sub_pd(d[n], t[n]) : _mm256_add_pd(d[n], t[n]);
}

/// power_coefficients' determinant coefficients of four edges (gather_x4's lanes): the rows of
/// p, q, r relative to s, then the terms (a, b, c), (b, a, c), (c, a, b) into d from +0, with
/// the scalar expressions in the scalar order (flip_coefficients computes the same bits).
__attribute__((target("avx2"), always_inline)) inline void power_coefficients_x4(const __m256d g[4][5],
                                                                                __m256d d[5]) {
  const PowerRowX4 a = power_row_x4(g[0], g[3]), b = power_row_x4(g[1], g[3]), c = power_row_x4(g[2], g[3]);
  for (int n = 0; n < 5; ++n) d[n] = _mm256_setzero_pd();
  power_term_x4(a, b, c, false, d);
  power_term_x4(b, a, c, true, d);
  power_term_x4(c, a, b, false, d);
}

/// contact_time of discs 0 and 1 of gather_x4's lanes (an edge's endpoints u, w), i.e.
/// polynomial::collision_time(dx, dy, dvx, dvy, r_u + r_w) with its operations in its order:
/// `time` in the lanes where `has` is set (all bits), the others hold garbage.
__attribute__((target("avx2"), always_inline)) inline void contact_time_x4(const __m256d g[4][5], __m256d& time, __m256d& has) {
  const __m256d zero = _mm256_setzero_pd();
  const __m256d dx = _mm256_sub_pd(g[0][0], g[1][0]), dy = _mm256_sub_pd(g[0][1], g[1][1]);
  const __m256d dvx = _mm256_sub_pd(g[0][2], g[1][2]), dvy = _mm256_sub_pd(g[0][3], g[1][3]);
  const __m256d sigma = _mm256_add_pd(g[0][4], g[1][4]);
  const __m256d b = _mm256_add_pd(_mm256_mul_pd(dx, dvx), _mm256_mul_pd(dy, dvy));
  const __m256d approaching = _mm256_cmp_pd(b, zero, _CMP_LT_OQ);  // else no contact
  const __m256d c = _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(sigma, sigma));
  const __m256d touching = _mm256_cmp_pd(c, zero, _CMP_NGT_UQ);  // !(c > 0): contact now, time +0
  const __m256d a = _mm256_add_pd(_mm256_mul_pd(dvx, dvx), _mm256_mul_pd(dvy, dvy));
  const __m256d disc = _mm256_sub_pd(_mm256_mul_pd(b, b), _mm256_mul_pd(a, c));
  const __m256d misses = _mm256_cmp_pd(disc, zero, _CMP_LT_OQ);
  const __m256d minus_b = _mm256_xor_pd(b, _mm256_set1_pd(-0.0));
  const __m256d t = _mm256_div_pd(c, _mm256_add_pd(minus_b, _mm256_sqrt_pd(disc)));
  time = _mm256_andnot_pd(touching, t);  // +0 where touching
  has = _mm256_and_pd(approaching, _mm256_or_pd(touching, _mm256_andnot_pd(misses, approaching)));
}

/// What schedule_edge computes for an interior edge, field f of edge i at
/// out[flip_batch_index(i, f)]: f = 0..4 the coefficients of flip_coefficients(p, q, r, s),
/// 5 no_root_before of the negated certificate, 6 contact_time(u, w) and 7 whether there is
/// one (1, else 0 and field 6 is garbage). Groups of four edges, field-major within a group
/// (the vectors as computed: no transpose).
inline constexpr std::size_t kFlipBatchFields = 8;
inline std::size_t flip_batch_index(std::size_t edge, std::size_t field) {
  return 4 * kFlipBatchFields * (edge / 4) + 4 * field + edge % 4;
}
/// The doubles flip_bounds_avx2 writes for n edges.
inline std::size_t flip_batch_size(std::size_t n) { return 4 * kFlipBatchFields * ((n + 3) / 4); }

/// The certificates, bounds and contacts of four gathered edges into out (one group).
__attribute__((target("avx2"), always_inline)) inline void flip_group_x4(const __m256d g[4][5], double* out) {
  __m256d v[5];
  power_coefficients_x4(g, v);
  for (int k = 0; k < 5; ++k) _mm256_storeu_pd(out + 4 * k, v[k]);
  _mm256_storeu_pd(out + 20, no_root_before_x4(v));
  __m256d time, has;
  contact_time_x4(g, time, has);
  _mm256_storeu_pd(out + 24, time);
  _mm256_storeu_pd(out + 28, _mm256_and_pd(has, _mm256_set1_pd(1.0)));
}

/// For n edges (edge i: discs e[4 i .. 4 i + 3], flip_coefficients' p, q, r, s, with u = p
/// and w = q the edge's endpoints): out as flip_batch_index says, bit for bit the scalar
/// results. Four edges at a time; the last group repeats its last edge in the unused lanes.
__attribute__((target("avx2"), noinline)) inline void flip_bounds_avx2(const MovingDisc<double>* const* e,
                                                                      std::size_t n, double* out) {
  for (std::size_t i = 0; i < n; i += 4, out += 4 * kFlipBatchFields) {
    const MovingDisc<double>* const* q[4];
    for (std::size_t l = 0; l < 4; ++l) q[l] = e + 4 * (i + l < n ? i + l : n - 1);
    __m256d g[4][5];
    gather_x4(q, g);
    flip_group_x4(g, out);
  }
}

/// The same from the discs' records (edge i: records e[4 i .. 4 i + 3]), their states at now
/// under gravity g computed in the lanes (gather_free_x4): the bits of flip_bounds_avx2 on
/// the states Motion::position_at and velocity_at give.
__attribute__((target("avx2"), noinline)) inline void flip_bounds_avx2(const FreeDisc<double>* const* e,
                                                                      std::size_t n, double now,
                                                                      const Vec2<double>& gravity, double* out) {
  const __m256d t = _mm256_set1_pd(now), gx = _mm256_set1_pd(gravity.x), gy = _mm256_set1_pd(gravity.y);
  for (std::size_t i = 0; i < n; i += 4, out += 4 * kFlipBatchFields) {
    const FreeDisc<double>* const* q[4];
    for (std::size_t l = 0; l < 4; ++l) q[l] = e + 4 * (i + l < n ? i + l : n - 1);
    __m256d g[4][5];
    gather_free_x4(q, t, gx, gy, g);
    flip_group_x4(g, out);
  }
}

/// Whether this CPU runs AVX-512 F, DQ and VL (the eight-lane kernel's instructions), asked
/// once at start-up like kHaveAvx2.
inline const bool kHaveAvx512 = (__builtin_cpu_init(), __builtin_cpu_supports("avx512f") != 0 &&
                                                           __builtin_cpu_supports("avx512dq") != 0 &&
                                                           __builtin_cpu_supports("avx512vl") != 0);
inline bool have_avx512() { return kHaveAvx512; }

/// flip_bounds_avx2 with eight edges a 512-bit vector (flip_batch_avx512.cpp, compiled without
/// contraction to FMA): the same operations in the same order in each lane, so the same bits,
/// written in the same layout (flip_batch_index's groups of four, flip_batch_size(n) doubles).
/// Edges go eight at a time while at least eight_from are left (an eight-lane group of fewer
/// than eight repeats its last edge), the rest (fewer than eight_from) four at a time in
/// AVX2. The default, five: four or fewer left are one AVX2 group, five to seven one padded
/// eight-lane group (tests/bench/bench_flip_batch.cpp measured the choice, docs/benchmarks.md
/// eleventh round). Only where have_avx512().
inline constexpr std::size_t kEightLanesFrom = 5;
void flip_bounds_avx512(const MovingDisc<double>* const* e, std::size_t n, double* out,
                        std::size_t eight_from = kEightLanesFrom);
void flip_bounds_avx512(const FreeDisc<double>* const* e, std::size_t n, double now, const Vec2<double>& gravity,
                        double* out, std::size_t eight_from = kEightLanesFrom);
/// no_root_before_x4 in eight lanes on arrays (d[k][lane] in, out[lane] out), for the tests.
/// Only where have_avx512().
void no_root_before_x8(const double d[5][8], double out[8]);

}  // namespace kinetri::kinetic::detail
#endif
