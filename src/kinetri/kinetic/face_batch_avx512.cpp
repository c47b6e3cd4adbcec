// face_batch.hpp's filter in AVX-512 lanes: eight faces (and eight discs' filter values) a
// __m512d, each lane running Motion::position_at's (the ring's positions at now),
// face_filter_disc_of's and face_filter_ccw's operations in the scalar order, like the AVX2
// filter's four. The traps of flip_batch_avx512.cpp, shut the same way:
//  - Contraction. avx512f enables FMA, and GCC contracts a plain vector `a * b + c` into
//    vfmadd when FMA is on (one rounding where the scalar code rounds twice). This file is
//    compiled with -ffp-contract=off (CMakeLists.txt, set_source_files_properties); its
//    disassembly has no vfmadd/vfmsub/vfnmadd (docs/benchmarks.md, eleventh round, branch
//    fb512) and tests/kinetic/face_batch_test.cpp compares it with the scalar filter.
//  - The target. Only this file's functions carry target("avx512f,avx512dq,avx512vl"): the
//    file is not compiled with -mavx512f, so the inline functions of the headers it includes
//    stay plain x86-64 code.
// Masks: a __mmask8 compare with the AVX2 compare's predicate (the same NaN answers); max
// is vmaxpd with the AVX2 filter's operand order (the second operand on NaN or equal zeros).
#include "kinetri/kinetic/face_batch.hpp"

#ifdef KINETRI_POWER_AVX2

namespace kinetri::kinetic::detail {

#define KINETRI_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl"), always_inline)) inline

namespace {

/// Four consecutive doubles of eight rows (r[0..7]) as four vectors, out[k] lane l row l's
/// double k: moves only (flip_batch_avx512.cpp's transpose_x8).
KINETRI_AVX512 void rows4_x8(const double* const r[8], __m512d out[4]) {
  __m512d z[4];
  for (int l = 0; l < 4; ++l)
    z[l] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(r[l])), _mm256_loadu_pd(r[l + 4]), 1);
  const __m512d lo01 = _mm512_unpacklo_pd(z[0], z[1]), hi01 = _mm512_unpackhi_pd(z[0], z[1]);
  const __m512d lo23 = _mm512_unpacklo_pd(z[2], z[3]), hi23 = _mm512_unpackhi_pd(z[2], z[3]);
  const __m512i first = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
  const __m512i second = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  out[0] = _mm512_permutex2var_pd(lo01, first, lo23);
  out[1] = _mm512_permutex2var_pd(hi01, first, hi23);
  out[2] = _mm512_permutex2var_pd(lo01, second, lo23);
  out[3] = _mm512_permutex2var_pd(hi01, second, hi23);
}

/// face_filter_disc_of(mo.position_at(now, g), mo, now, g) of eight motions (lane l:
/// *mo[l]), into vectors: a motion's x, y, vx, vy one 32-byte load, eight of them transposed
/// (moves only); the position Motion::position_at's operations in its order,
/// (x + vx dt) + gx (dt dt / 2) with dt = now - t_ref (as flip_batch_avx512.cpp's
/// gather_free_x8), and m face_filter_disc_of's: ((|x| + |y|) + (|vx| + |vy|) |dt|) + (g_abs |dt|) |dt|.
KINETRI_AVX512 void face_discs_x8(const Motion<double>* const mo[8], __m512d now, __m512d gx, __m512d gy,
                                  __m512d g_abs, __m512d& x, __m512d& y, __m512d& m) {
  static_assert(offsetof(Motion<double>, vx) == 16 && offsetof(Motion<double>, t_ref) == 32,
                "a motion's x, y, vx, vy, t_ref are consecutive doubles");
  const __m512d sign = _mm512_set1_pd(-0.0);
  const double* rows[8];
  for (int l = 0; l < 8; ++l) rows[l] = &mo[l]->x;
  __m512d c[4];
  rows4_x8(rows, c);
  const __m512d t_ref = _mm512_set_pd(mo[7]->t_ref, mo[6]->t_ref, mo[5]->t_ref, mo[4]->t_ref, mo[3]->t_ref,
                                      mo[2]->t_ref, mo[1]->t_ref, mo[0]->t_ref);
  const __m512d delta = _mm512_sub_pd(now, t_ref);
  const __m512d half = _mm512_div_pd(_mm512_mul_pd(delta, delta), _mm512_set1_pd(2.0));
  x = _mm512_add_pd(_mm512_add_pd(c[0], _mm512_mul_pd(c[2], delta)), _mm512_mul_pd(gx, half));
  y = _mm512_add_pd(_mm512_add_pd(c[1], _mm512_mul_pd(c[3], delta)), _mm512_mul_pd(gy, half));
  const __m512d dt = _mm512_andnot_pd(sign, delta);
  const __m512d s0 = _mm512_add_pd(_mm512_andnot_pd(sign, c[0]), _mm512_andnot_pd(sign, c[1]));
  const __m512d s1 = _mm512_mul_pd(_mm512_add_pd(_mm512_andnot_pd(sign, c[2]), _mm512_andnot_pd(sign, c[3])), dt);
  const __m512d s2 = _mm512_mul_pd(_mm512_mul_pd(g_abs, dt), dt);
  m = _mm512_add_pd(_mm512_add_pd(s0, s1), s2);
}

/// face_ccw_x4 in eight lanes: the mask of the lanes where face_filter_ccw holds.
KINETRI_AVX512 __mmask8 face_ccw_x8(__m512d px, __m512d py, __m512d base_m0, __m512d qx, __m512d qy, __m512d qm,
                                    __m512d rx, __m512d ry, __m512d rm) {
  // std::max(a, b) is (a < b) ? b : a, i.e. _mm512_max_pd(b, a).
  const __m512d sign = _mm512_set1_pd(-0.0), zero = _mm512_setzero_pd();
  const __m512d inf = _mm512_set1_pd(std::numeric_limits<double>::infinity());
  const __m512d m = _mm512_max_pd(rm, _mm512_max_pd(qm, base_m0));
  const __m512d eps = _mm512_mul_pd(_mm512_set1_pd(0x1p-46), m);
  const __m512d dx1 = _mm512_sub_pd(qx, px), dy1 = _mm512_sub_pd(qy, py);
  const __m512d dx2 = _mm512_sub_pd(rx, px), dy2 = _mm512_sub_pd(ry, py);
  const __m512d l = _mm512_mul_pd(dx1, dy2), r2 = _mm512_mul_pd(dy1, dx2);
  __m512d dmax = _mm512_max_pd(_mm512_andnot_pd(sign, dx1), zero);
  dmax = _mm512_max_pd(_mm512_andnot_pd(sign, dy1), dmax);
  dmax = _mm512_max_pd(_mm512_andnot_pd(sign, dx2), dmax);
  dmax = _mm512_max_pd(_mm512_andnot_pd(sign, dy2), dmax);
  // bound = 2 * ((8 eps) (dmax (1 + 2^-50) + eps) + 2^-51 (|l| + |r2|))
  const __m512d t0 = _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(8.0), eps),
                                   _mm512_add_pd(_mm512_mul_pd(dmax, _mm512_set1_pd(1 + 0x1p-50)), eps));
  const __m512d t1 = _mm512_mul_pd(_mm512_set1_pd(4 * 0x1p-53),
                                   _mm512_add_pd(_mm512_andnot_pd(sign, l), _mm512_andnot_pd(sign, r2)));
  const __m512d bound = _mm512_mul_pd(_mm512_set1_pd(2.0), _mm512_add_pd(t0, t1));
  const __m512d det = _mm512_sub_pd(l, r2);
  const __mmask8 finite = _mm512_cmp_pd_mask(_mm512_andnot_pd(sign, det), inf, _CMP_LT_OQ) &
                          _mm512_cmp_pd_mask(_mm512_andnot_pd(sign, bound), inf, _CMP_LT_OQ);
  return _mm512_mask_cmp_pd_mask(finite, det, bound, _CMP_GT_OQ);
}

}  // namespace

__attribute__((target("avx512f,avx512dq,avx512vl"))) void face_discs_x8(const Motion<double>* const mo[8],
                                                                        double now, const Vec2<double>& g,
                                                                        double* x, double* y, double* m) {
  __m512d vx, vy, vm;
  face_discs_x8(mo, _mm512_set1_pd(now), _mm512_set1_pd(g.x), _mm512_set1_pd(g.y),
                _mm512_set1_pd(std::fabs(g.x) + std::fabs(g.y)), vx, vy, vm);
  _mm512_storeu_pd(x, vx);
  _mm512_storeu_pd(y, vy);
  _mm512_storeu_pd(m, vm);
}

__attribute__((target("avx512f,avx512dq,avx512vl"))) bool faces_proven_ccw_avx512(
    const FaceFilterDisc& base, const Motion<double>* const* mo, std::size_t n,
    std::uint64_t faces, double now, const Vec2<double>& g) {
  // The ring's filter values eight entries a group (group j: entries 8 j .. 8 j + 7), each
  // group computed just before the faces that read it: the faces 8 j .. 8 j + 7 read q from
  // group j and r from its entries shifted down one lane, the next group's first entering
  // lane 7 (valignq: moves only, in registers; a first version's unaligned reloads of the
  // stored values, as the AVX2 filter's, made it no faster than the AVX2 filter in the
  // profile: docs/benchmarks.md, eleventh round, branch fb512). Group j + 1 is computed only
  // where face 8 j + 7 is in the ring (8 j + 8 <= n), so entries past 8 ceil((n + 1) / 8) - 1
  // are never read; lane 7's r of a last group is otherwise padding, of no counted face.
  const __m512d now8 = _mm512_set1_pd(now), gx = _mm512_set1_pd(g.x), gy = _mm512_set1_pd(g.y);
  const __m512d g_abs = _mm512_set1_pd(std::fabs(g.x) + std::fabs(g.y));
  const __m512d px = _mm512_set1_pd(base.x), py = _mm512_set1_pd(base.y);
  const __m512d base_m0 = _mm512_set1_pd(std::max(0.0, base.m));
  static_assert(kFaceBatchMax < 64, "a face is a bit of a 64-bit mask");
  const auto shift = [](__m512d next, __m512d cur) __attribute__((target("avx512f,avx512dq,avx512vl"), always_inline)) {
    return _mm512_castsi512_pd(_mm512_alignr_epi64(_mm512_castpd_si512(next), _mm512_castpd_si512(cur), 1));
  };
  __m512d cx, cy, cm;
  face_discs_x8(mo, now8, gx, gy, g_abs, cx, cy, cm);
  for (std::size_t k = 0; k < n; k += 8) {
    __m512d nx = cx, ny = cy, nm = cm;
    if (k + 8 <= n) face_discs_x8(mo + k + 8, now8, gx, gy, g_abs, nx, ny, nm);
    const unsigned want = static_cast<unsigned>(faces >> k) & 0xFFu;
    if (want != 0) {
      const __mmask8 ok = face_ccw_x8(px, py, base_m0, cx, cy, cm, shift(nx, cx), shift(ny, cy), shift(nm, cm));
      if ((want & ~static_cast<unsigned>(ok)) != 0) return false;
    }
    cx = nx, cy = ny, cm = nm;
  }
  return true;
}

#undef KINETRI_AVX512

}  // namespace kinetri::kinetic::detail

#endif
