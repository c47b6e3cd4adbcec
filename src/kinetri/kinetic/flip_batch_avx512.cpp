// flip_batch.hpp's kernel in AVX-512 lanes: eight edges a __m512d, each lane running the
// scalar operations in the scalar order, like the AVX2 kernel's four. Two traps, both shut:
//  - Contraction. avx512f enables FMA, and GCC contracts a plain vector `a * b + c` (what
//    _mm512_mul_pd and _mm512_add_pd expand to) into vfmadd when FMA is on, which rounds
//    once where the scalar code rounds twice. This file is compiled with -ffp-contract=off
//    (CMakeLists.txt, set_source_files_properties), so every multiply and add rounds on its
//    own; the disassembly of the kernel has no vfmadd/vfmsub/vfnmadd (docs/benchmarks.md,
//    eleventh round) and tests/kinetic/flip_batch_test.cpp compares it bit for bit.
//  - The target. Only the kernel's functions carry target("avx512f,avx512dq,avx512vl"): the
//    file is not compiled with -mavx512f, so the inline functions of the headers it includes
//    (whose one copy the linker keeps, from any object) stay plain x86-64 code.
// Masks: a __mmask8 compare with the predicate of the AVX2 compare (the same NaN answers),
// `and` with a mask as a zero-masked move (+0 where clear, as `and` with an all-zero lane),
// blendv as mask_blend.
#include "kinetri/kinetic/flip_batch.hpp"

#ifdef KINETRI_POWER_AVX2

namespace kinetri::kinetic::detail {

#define KINETRI_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl"), always_inline)) inline

namespace {

/// double_bound_x4 in eight lanes (the same steps, masks for the vectors of all bits).
KINETRI_AVX512 __m512d double_bound_x8(__m512d c0, const __m512d neg[5], __mmask8 bad, __mmask8 none,
                                        __m512d bound) {
  const __m512d inf = _mm512_set1_pd(std::numeric_limits<double>::infinity());
  const __m512d two = _mm512_set1_pd(2.0), quarter_c0 = _mm512_div_pd(c0, _mm512_set1_pd(4.0));
  __mmask8 active = static_cast<__mmask8>(~(bad | none));
  for (int step = 0; step < 6 && active != 0; ++step) {
    const __m512d t = _mm512_mul_pd(two, bound);
    // q(t) = c0 - t * (neg1 + t * (neg2 + t * (neg3 + t * neg4)))
    const __m512d h = _mm512_add_pd(
        neg[1], _mm512_mul_pd(t, _mm512_add_pd(neg[2], _mm512_mul_pd(t, _mm512_add_pd(neg[3], _mm512_mul_pd(t, neg[4]))))));
    const __m512d q = _mm512_sub_pd(c0, _mm512_mul_pd(t, h));
    active = _mm512_mask_cmp_pd_mask(active, q, quarter_c0, _CMP_GT_OQ);
    bound = _mm512_mask_blend_pd(active, bound, _mm512_mul_pd(bound, two));
  }
  bound = _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(bound, inf, _CMP_LT_OQ), bound);  // isfinite ? bound : +0
  bound = _mm512_mask_blend_pd(none, bound, inf);
  return _mm512_maskz_mov_pd(static_cast<__mmask8>(~bad), bound);
}

/// no_root_before_x4 in eight lanes.
KINETRI_AVX512 __m512d no_root_before_x8(const __m512d d[5]) {
  const __m512d zero = _mm512_setzero_pd(), inf = _mm512_set1_pd(std::numeric_limits<double>::infinity());
  const __m512d c0 = _mm512_xor_pd(d[0], _mm512_set1_pd(-0.0));  // -d[0]
  // !(c0 > 0) || !isfinite(c0)
  __mmask8 bad = _mm512_cmp_pd_mask(c0, zero, _CMP_NGT_UQ) | _mm512_cmp_pd_mask(c0, inf, _CMP_NLT_UQ);
  __m512d neg[5];
  neg[0] = zero;
  __m512d m = zero;
  const __m512d one = _mm512_set1_pd(1.0);
  for (int k = 1; k <= 4; ++k) {
    const __mmask8 is_neg = _mm512_cmp_pd_mask(d[k], zero, _CMP_GT_OQ);  // c_k < 0
    neg[k] = _mm512_maskz_mov_pd(is_neg, d[k]);
    bad |= _mm512_cmp_pd_mask(neg[k], inf, _CMP_EQ_OQ);  // !isfinite(neg[k])
    m = _mm512_add_pd(m, _mm512_maskz_mov_pd(is_neg, one));  // ++m (exact small integers)
  }
  const __mmask8 none = _mm512_cmp_pd_mask(m, zero, _CMP_EQ_OQ);
  const __m512d four_m = _mm512_mul_pd(_mm512_set1_pd(4.0), m);  // 4.0 * m
  const __m512d shrink = _mm512_set1_pd(1 - 0x1p-40);
  __m512d bound = inf;
  for (int k : {1, 2, 4}) {
    const __mmask8 has = _mm512_cmp_pd_mask(neg[k], zero, _CMP_NEQ_UQ);
    const __m512d x = _mm512_div_pd(c0, _mm512_mul_pd(four_m, neg[k]));
    const __m512d root = k == 1 ? x : k == 2 ? _mm512_sqrt_pd(x) : _mm512_sqrt_pd(_mm512_sqrt_pd(x));
    const __m512d r = _mm512_mul_pd(root, shrink);
    // std::min(bound, r) is (r < bound) ? r : bound.
    const __mmask8 take = _mm512_mask_cmp_pd_mask(has, r, bound, _CMP_LT_OQ);
    bound = _mm512_mask_blend_pd(take, bound, r);
  }
  {
    const __mmask8 has = _mm512_cmp_pd_mask(neg[3], zero, _CMP_NEQ_UQ);
    const __m512d x = _mm512_div_pd(c0, _mm512_mul_pd(four_m, neg[3]));
    const __m512d cube = _mm512_mul_pd(_mm512_mul_pd(bound, bound), bound);
    // !(x > 1.0001 * bound^3), in lanes that have the term and are not returned early.
    const __mmask8 need = static_cast<__mmask8>(
        _mm512_mask_cmp_pd_mask(has, x, _mm512_mul_pd(_mm512_set1_pd(1.0001), cube), _CMP_NGT_UQ) & ~(bad | none));
    if (need != 0) {
      alignas(64) double b[8], xs[8];
      _mm512_store_pd(b, bound);
      _mm512_store_pd(xs, x);
      for (int l = 0; l < 8; ++l)
        if (need & (1 << l)) {
          const double r = std::cbrt(xs[l]) * (1 - 0x1p-40);
          if (r < b[l]) b[l] = r;
        }
      bound = _mm512_load_pd(b);
    }
  }
  return double_bound_x8(c0, neg, bad, none, bound);
}

/// transpose_x4 for eight rows: out[k] lane l is row l's double k (rows r[0..7], four
/// consecutive doubles each). Row pairs (l, l + 4) share a 512-bit register, then unpack and
/// one two-source permute a field: moves only.
KINETRI_AVX512 void transpose_x8(const double* const r[8], __m512d out[4]) {
  __m512d z[4];
  for (int l = 0; l < 4; ++l)
    z[l] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(r[l])), _mm256_loadu_pd(r[l + 4]), 1);
  // lo01 = r0.x r1.x r0.vx r1.vx | r4.x r5.x r4.vx r5.vx, hi01 the y, vy alike.
  const __m512d lo01 = _mm512_unpacklo_pd(z[0], z[1]), hi01 = _mm512_unpackhi_pd(z[0], z[1]);
  const __m512d lo23 = _mm512_unpacklo_pd(z[2], z[3]), hi23 = _mm512_unpackhi_pd(z[2], z[3]);
  const __m512i first = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);    // rows 0 1 2 3 4 5 6 7, double 0 (or 1)
  const __m512i second = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);  // the same, double 2 (or 3)
  out[0] = _mm512_permutex2var_pd(lo01, first, lo23);
  out[1] = _mm512_permutex2var_pd(hi01, first, hi23);
  out[2] = _mm512_permutex2var_pd(lo01, second, lo23);
  out[3] = _mm512_permutex2var_pd(hi01, second, hi23);
}

/// Two consecutive doubles of eight rows as two vectors (lane l: row l's first, second).
KINETRI_AVX512 void pairs_x8(const double* const r[8], __m512d& a, __m512d& b) {
  __m512d w[2];
  for (int h = 0; h < 2; ++h) {
    const double* const* p = r + 4 * h;
    const __m256d lo = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p[0])), _mm_loadu_pd(p[1]), 1);
    const __m256d hi = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p[2])), _mm_loadu_pd(p[3]), 1);
    w[h] = _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
  }
  a = _mm512_permutex2var_pd(w[0], _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0), w[1]);
  b = _mm512_permutex2var_pd(w[0], _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1), w[1]);
}

/// gather_x4 in eight lanes (the radius by a set: one double a disc).
KINETRI_AVX512 void gather_x8(const MovingDisc<double>* const* const e[8], __m512d g[4][5]) {
  static_assert(sizeof(Vec2<double>) == 16 && offsetof(MovingDisc<double>, v) == 16 &&
                    offsetof(MovingDisc<double>, r) == 32,
                "a disc's x, y, vx, vy, r are consecutive doubles");
  for (int disc = 0; disc < 4; ++disc) {
    const double* rows[8];
    for (int l = 0; l < 8; ++l) rows[l] = &e[l][disc]->p.x;
    transpose_x8(rows, g[disc]);
    g[disc][4] = _mm512_set_pd(e[7][disc]->r, e[6][disc]->r, e[5][disc]->r, e[4][disc]->r, e[3][disc]->r,
                               e[2][disc]->r, e[1][disc]->r, e[0][disc]->r);
  }
}

/// gather_free_x4 in eight lanes: Motion::position_at and velocity_at in their order in each
/// lane, then the radius; t_ref and r are a record's doubles 4 and 5 (one 16-byte load).
KINETRI_AVX512 void gather_free_x8(const FreeDisc<double>* const* const e[8], __m512d now, __m512d gx, __m512d gy,
                                   __m512d g[4][5]) {
  static_assert(offsetof(FreeDisc<double>, motion) == 0 && offsetof(Motion<double>, vx) == 16 &&
                    offsetof(Motion<double>, t_ref) == 32 && offsetof(FreeDisc<double>, r) == 40,
                "a record's x, y, vx, vy, t_ref, r are consecutive doubles");
  const __m512d two = _mm512_set1_pd(2.0);
  for (int disc = 0; disc < 4; ++disc) {
    const double* rows[8];
    const double* tail[8];
    for (int l = 0; l < 8; ++l) {
      rows[l] = &e[l][disc]->motion.x;
      tail[l] = &e[l][disc]->motion.t_ref;
    }
    __m512d c[4], t_ref, r;
    transpose_x8(rows, c);
    pairs_x8(tail, t_ref, r);
    const __m512d x = c[0], y = c[1], vx = c[2], vy = c[3];
    const __m512d dt = _mm512_sub_pd(now, t_ref);
    const __m512d half = _mm512_div_pd(_mm512_mul_pd(dt, dt), two);
    g[disc][0] = _mm512_add_pd(_mm512_add_pd(x, _mm512_mul_pd(vx, dt)), _mm512_mul_pd(gx, half));
    g[disc][1] = _mm512_add_pd(_mm512_add_pd(y, _mm512_mul_pd(vy, dt)), _mm512_mul_pd(gy, half));
    g[disc][2] = _mm512_add_pd(vx, _mm512_mul_pd(gx, dt));
    g[disc][3] = _mm512_add_pd(vy, _mm512_mul_pd(gy, dt));
    g[disc][4] = r;
  }
}

struct PowerRowX8 {
  __m512d x, u, y, v, z0, z1, z2;
};

/// power_row_x4 in eight lanes.
KINETRI_AVX512 PowerRowX8 power_row_x8(const __m512d e[5], const __m512d s[5]) {
  PowerRowX8 o;
  o.x = _mm512_sub_pd(e[0], s[0]);
  o.u = _mm512_sub_pd(e[2], s[2]);
  o.y = _mm512_sub_pd(e[1], s[1]);
  o.v = _mm512_sub_pd(e[3], s[3]);
  // z0 = x x + y y - (r - r_s)(r + r_s)
  o.z0 = _mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(o.x, o.x), _mm512_mul_pd(o.y, o.y)),
                       _mm512_mul_pd(_mm512_sub_pd(e[4], s[4]), _mm512_add_pd(e[4], s[4])));
  o.z1 = _mm512_mul_pd(_mm512_set1_pd(2.0), _mm512_add_pd(_mm512_mul_pd(o.x, o.u), _mm512_mul_pd(o.y, o.v)));
  o.z2 = _mm512_add_pd(_mm512_mul_pd(o.u, o.u), _mm512_mul_pd(o.v, o.v));
  return o;
}

/// power_term_x4 in eight lanes: d -/+= X_i (Y_j Z_k - Y_k Z_j).
KINETRI_AVX512 void power_term_x8(const PowerRowX8& i, const PowerRowX8& j, const PowerRowX8& k, bool negate,
                                  __m512d d[5]) {
  const __m512d m0 = _mm512_sub_pd(_mm512_mul_pd(j.y, k.z0), _mm512_mul_pd(k.y, j.z0));
  const __m512d m1 = _mm512_sub_pd(
      _mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(j.y, k.z1), _mm512_mul_pd(j.v, k.z0)), _mm512_mul_pd(k.y, j.z1)),
      _mm512_mul_pd(k.v, j.z0));
  const __m512d m2 = _mm512_sub_pd(
      _mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(j.y, k.z2), _mm512_mul_pd(j.v, k.z1)), _mm512_mul_pd(k.y, j.z2)),
      _mm512_mul_pd(k.v, j.z1));
  const __m512d m3 = _mm512_sub_pd(_mm512_mul_pd(j.v, k.z2), _mm512_mul_pd(k.v, j.z2));
  const __m512d t[5] = {_mm512_mul_pd(i.x, m0), _mm512_add_pd(_mm512_mul_pd(i.x, m1), _mm512_mul_pd(i.u, m0)),
                        _mm512_add_pd(_mm512_mul_pd(i.x, m2), _mm512_mul_pd(i.u, m1)),
                        _mm512_add_pd(_mm512_mul_pd(i.x, m3), _mm512_mul_pd(i.u, m2)), _mm512_mul_pd(i.u, m3)};
  for (int n = 0; n < 5; ++n) d[n] = negate ? _mm512_sub_pd(d[n], t[n]) : _mm512_add_pd(d[n], t[n]);
}

/// power_coefficients_x4 in eight lanes.
KINETRI_AVX512 void power_coefficients_x8(const __m512d g[4][5], __m512d d[5]) {
  const PowerRowX8 a = power_row_x8(g[0], g[3]), b = power_row_x8(g[1], g[3]), c = power_row_x8(g[2], g[3]);
  for (int n = 0; n < 5; ++n) d[n] = _mm512_setzero_pd();
  power_term_x8(a, b, c, false, d);
  power_term_x8(b, a, c, true, d);
  power_term_x8(c, a, b, false, d);
}

/// contact_time_x4 in eight lanes: time (garbage outside `has`) and the mask has.
KINETRI_AVX512 void contact_time_x8(const __m512d g[4][5], __m512d& time, __mmask8& has) {
  const __m512d zero = _mm512_setzero_pd();
  const __m512d dx = _mm512_sub_pd(g[0][0], g[1][0]), dy = _mm512_sub_pd(g[0][1], g[1][1]);
  const __m512d dvx = _mm512_sub_pd(g[0][2], g[1][2]), dvy = _mm512_sub_pd(g[0][3], g[1][3]);
  const __m512d sigma = _mm512_add_pd(g[0][4], g[1][4]);
  const __m512d b = _mm512_add_pd(_mm512_mul_pd(dx, dvx), _mm512_mul_pd(dy, dvy));
  const __mmask8 approaching = _mm512_cmp_pd_mask(b, zero, _CMP_LT_OQ);
  const __m512d c =
      _mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(sigma, sigma));
  const __mmask8 touching = _mm512_cmp_pd_mask(c, zero, _CMP_NGT_UQ);  // !(c > 0)
  const __m512d a = _mm512_add_pd(_mm512_mul_pd(dvx, dvx), _mm512_mul_pd(dvy, dvy));
  const __m512d disc = _mm512_sub_pd(_mm512_mul_pd(b, b), _mm512_mul_pd(a, c));
  const __mmask8 misses = _mm512_cmp_pd_mask(disc, zero, _CMP_LT_OQ);
  const __m512d minus_b = _mm512_xor_pd(b, _mm512_set1_pd(-0.0));
  const __m512d t = _mm512_div_pd(c, _mm512_add_pd(minus_b, _mm512_sqrt_pd(disc)));
  time = _mm512_maskz_mov_pd(static_cast<__mmask8>(~touching), t);  // +0 where touching
  has = approaching & (touching | static_cast<__mmask8>(~misses & approaching));
}

/// A 512-bit vector of edges 8 j .. 8 j + 7's field f into flip_batch_index's groups 2 j and
/// 2 j + 1 (group g's field f at out + 32 g + 4 f): the layout the AVX2 kernel writes. The
/// second group only if `high` (a group of four edges or fewer has no second in out).
KINETRI_AVX512 void store_x8(double* out, std::size_t field, __m512d v, bool high) {
  _mm256_storeu_pd(out + 4 * field, _mm512_castpd512_pd256(v));
  if (high) _mm256_storeu_pd(out + 4 * kFlipBatchFields + 4 * field, _mm512_extractf64x4_pd(v, 1));
}

/// flip_group_x4 for eight gathered edges (two groups of out, the second if `high`).
KINETRI_AVX512 void flip_group_x8(const __m512d g[4][5], double* out, bool high) {
  __m512d v[5];
  power_coefficients_x8(g, v);
  for (int k = 0; k < 5; ++k) store_x8(out, k, v[k], high);
  store_x8(out, 5, no_root_before_x8(v), high);
  __m512d time;
  __mmask8 has;
  contact_time_x8(g, time, has);
  store_x8(out, 6, time, high);
  store_x8(out, 7, _mm512_maskz_mov_pd(has, _mm512_set1_pd(1.0)), high);
}

}  // namespace

__attribute__((target("avx512f,avx512dq,avx512vl"))) void flip_bounds_avx512(const MovingDisc<double>* const* e,
                                                                             std::size_t n, double* out,
                                                                             std::size_t eight_from) {
  std::size_t i = 0;
  for (; i < n && n - i >= eight_from; i += 8, out += 8 * kFlipBatchFields) {
    const MovingDisc<double>* const* q[8];
    for (std::size_t l = 0; l < 8; ++l) q[l] = e + 4 * (i + l < n ? i + l : n - 1);
    __m512d g[4][5];
    gather_x8(q, g);
    flip_group_x8(g, out, n - i > 4);
  }
  if (i < n) flip_bounds_avx2(e + 4 * i, n - i, out);  // out is at group i / 4
}

__attribute__((target("avx512f,avx512dq,avx512vl"))) void flip_bounds_avx512(const FreeDisc<double>* const* e,
                                                                             std::size_t n, double now,
                                                                             const Vec2<double>& gravity,
                                                                             double* out, std::size_t eight_from) {
  const __m512d t = _mm512_set1_pd(now), gx = _mm512_set1_pd(gravity.x), gy = _mm512_set1_pd(gravity.y);
  std::size_t i = 0;
  for (; i < n && n - i >= eight_from; i += 8, out += 8 * kFlipBatchFields) {
    const FreeDisc<double>* const* q[8];
    for (std::size_t l = 0; l < 8; ++l) q[l] = e + 4 * (i + l < n ? i + l : n - 1);
    __m512d g[4][5];
    gather_free_x8(q, t, gx, gy, g);
    flip_group_x8(g, out, n - i > 4);
  }
  if (i < n) flip_bounds_avx2(e + 4 * i, n - i, now, gravity, out);
}

__attribute__((target("avx512f,avx512dq,avx512vl"))) void no_root_before_x8(const double d[5][8], double out[8]) {
  __m512d v[5];
  for (int k = 0; k < 5; ++k) v[k] = _mm512_loadu_pd(d[k]);
  _mm512_storeu_pd(out, no_root_before_x8(v));
}

#undef KINETRI_AVX512

}  // namespace kinetri::kinetic::detail

#endif
