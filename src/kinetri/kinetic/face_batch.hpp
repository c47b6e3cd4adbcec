// The double filter of the faces at a disc (repair_faces_after_impact's scan, after every
// collision and wall contact): face (v, q, r) is certainly counterclockwise at now. The
// scalar filter (face_filter_disc_of, face_filter_ccw) is the one every number type runs;
// for double on AVX2, faces_proven_ccw_avx2 runs it on four faces at a time, the discs'
// filter values four at a time before, each lane computing the scalar operations in the
// scalar order, each IEEE-rounded (the target is avx2 alone: GCC contracts to FMA only
// with fma), so every lane decides what the scalar filter decides, for every input
// (NaN, infinities, huge and subnormal values included: tests/kinetic/face_batch_test.cpp),
// and the engine's event sequence cannot move. Where the CPU has AVX-512 F/DQ/VL,
// faces_proven_ccw_avx512 (face_batch_avx512.cpp) runs the same lanes eight faces a vector.
// Other CPUs, compilers and number types keep the scalar path.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "kinetri/kinetic/certificates.hpp"
#include "kinetri/kinetic/motion.hpp"
#include "kinetri/number/number_traits.hpp"

namespace kinetri::kinetic {

/// What the filter reads of one disc at now: its position in double and the magnitude its
/// rounding scales with (|x| + |y| + (|vx| + |vy|) dt + (|gx| + |gy|) dt^2 of its motion).
struct FaceFilterDisc {
  double x, y, m;
};

/// The filter values of a disc whose position at `now` is p (Motion::position_at's, the
/// engine's cached state) and whose motion is mo, under gravity g.
template <class T>
[[gnu::always_inline]] inline FaceFilterDisc face_filter_disc_of(const Vec2<T>& p, const Motion<T>& mo, const T& now,
                                                                 const Vec2<T>& g) {
  using Traits = number::NumberTraits<T>;
  const double dt = std::fabs(Traits::to_double(T(now - mo.t_ref)));
  return {Traits::to_double(p.x), Traits::to_double(p.y),
          std::fabs(Traits::to_double(mo.x)) + std::fabs(Traits::to_double(mo.y)) +
              (std::fabs(Traits::to_double(mo.vx)) + std::fabs(Traits::to_double(mo.vy))) * dt +
              (std::fabs(Traits::to_double(g.x)) + std::fabs(Traits::to_double(g.y))) * dt * dt};
}

/// Face (p, q, r) is certainly counterclockwise, from the three discs' filter values.
[[gnu::always_inline]] inline bool face_filter_ccw(const FaceFilterDisc& p, const FaceFilterDisc& q,
                                                   const FaceFilterDisc& r) {
  // Face (p, q, r) in double from the engine's positions at now_. Each coordinate is within
  // eps of the exact trajectory's (eps covers the few roundings of position_at in T and the
  // conversion to double, 2^-46 relative to the magnitudes it adds), so
  // |det - exact| <= 8 eps (D + eps) + 4u (|l| + |r|), D the largest coordinate difference;
  // twice that margin proves the face counterclockwise at now_ (and so just after it).
  const double x[3] = {p.x, q.x, r.x}, y[3] = {p.y, q.y, r.y};
  const double m = std::max(std::max(std::max(0.0, p.m), q.m), r.m);
  const double eps = 0x1p-46 * m;
  const double l = (x[1] - x[0]) * (y[2] - y[0]), r2 = (y[1] - y[0]) * (x[2] - x[0]);
  double dmax = 0;
  for (int k = 1; k < 3; ++k) dmax = std::max({dmax, std::fabs(x[k] - x[0]), std::fabs(y[k] - y[0])});
  const double bound = 2 * (8 * eps * (dmax * (1 + 0x1p-50) + eps) + 4 * 0x1p-53 * (std::fabs(l) + std::fabs(r2)));
  const double det = l - r2;
  return std::isfinite(det) && std::isfinite(bound) && det > bound;
}

}  // namespace kinetri::kinetic

#ifdef KINETRI_POWER_AVX2
#include <immintrin.h>

namespace kinetri::kinetic::detail {

/// The most faces faces_proven_ccw_avx2 takes at once (a disc of higher degree keeps the
/// scalar scan; a Delaunay vertex has six neighbours on average).
inline constexpr std::size_t kFaceBatchMax = 60;

/// face_filter_disc_of of four discs (lane l: position *p[l], motion *mo[l]) into x, y, m
/// [0..3]: a motion's x, y, vx, vy are one 32-byte load, then a 4 x 4 transpose (moves
/// only), and m's operations in face_filter_disc_of's order:
/// ((|x| + |y|) + (|vx| + |vy|) dt) + (g_abs dt) dt, g_abs = |gx| + |gy|, dt = |now - t_ref|.
__attribute__((target("avx2"), always_inline)) inline void face_discs_x4(const Vec2<double>* const p[4],
                                                                         const Motion<double>* const mo[4],
                                                                         __m256d now, __m256d g_abs, double* x,
                                                                         double* y, double* m) {
  static_assert(sizeof(Vec2<double>) == 16 && offsetof(Motion<double>, vx) == 16 &&
                    offsetof(Motion<double>, t_ref) == 32,
                "a motion's x, y, vx, vy, t_ref are consecutive doubles");
  const __m256d sign = _mm256_set1_pd(-0.0);
  // Positions: (x0 y0 x2 y2) and (x1 y1 x3 y3), then x = (x0 x1 x2 x3), y alike.
  const __m256d a = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(&p[0]->x)), _mm_loadu_pd(&p[2]->x), 1);
  const __m256d b = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(&p[1]->x)), _mm_loadu_pd(&p[3]->x), 1);
  _mm256_storeu_pd(x, _mm256_unpacklo_pd(a, b));
  _mm256_storeu_pd(y, _mm256_unpackhi_pd(a, b));
  const __m256d r0 = _mm256_loadu_pd(&mo[0]->x), r1 = _mm256_loadu_pd(&mo[1]->x);
  const __m256d r2 = _mm256_loadu_pd(&mo[2]->x), r3 = _mm256_loadu_pd(&mo[3]->x);
  const __m256d x01 = _mm256_unpacklo_pd(r0, r1), y01 = _mm256_unpackhi_pd(r0, r1);  // x0 x1 vx0 vx1
  const __m256d x23 = _mm256_unpacklo_pd(r2, r3), y23 = _mm256_unpackhi_pd(r2, r3);
  const __m256d mx = _mm256_permute2f128_pd(x01, x23, 0x20), my = _mm256_permute2f128_pd(y01, y23, 0x20);
  const __m256d mvx = _mm256_permute2f128_pd(x01, x23, 0x31), mvy = _mm256_permute2f128_pd(y01, y23, 0x31);
  const __m256d t_ref = _mm256_set_pd(mo[3]->t_ref, mo[2]->t_ref, mo[1]->t_ref, mo[0]->t_ref);
  const __m256d dt = _mm256_andnot_pd(sign, _mm256_sub_pd(now, t_ref));
  const __m256d s0 = _mm256_add_pd(_mm256_andnot_pd(sign, mx), _mm256_andnot_pd(sign, my));
  const __m256d s1 = _mm256_mul_pd(_mm256_add_pd(_mm256_andnot_pd(sign, mvx), _mm256_andnot_pd(sign, mvy)), dt);
  const __m256d s2 = _mm256_mul_pd(_mm256_mul_pd(g_abs, dt), dt);
  _mm256_storeu_pd(m, _mm256_add_pd(_mm256_add_pd(s0, s1), s2));
}

/// face_discs_x4 at time now under gravity g, for the tests.
__attribute__((target("avx2"), noinline)) inline void face_discs_x4(const Vec2<double>* const p[4],
                                                                    const Motion<double>* const mo[4], double now,
                                                                    const Vec2<double>& g, double* x, double* y,
                                                                    double* m) {
  face_discs_x4(p, mo, _mm256_set1_pd(now), _mm256_set1_pd(std::fabs(g.x) + std::fabs(g.y)), x, y, m);
}

/// face_filter_ccw(base, q, r) of four faces (lanes), q = (qx, qy, qm), r alike: the lanes
/// where it holds (all bits), else 0. base_m0 is std::max(0.0, base.m).
__attribute__((target("avx2"), always_inline)) inline __m256d face_ccw_x4(__m256d px, __m256d py, __m256d base_m0,
                                                                          __m256d qx, __m256d qy, __m256d qm,
                                                                          __m256d rx, __m256d ry, __m256d rm) {
  // std::max(a, b) is (a < b) ? b : a, i.e. _mm256_max_pd(b, a) (b when a < b, else a, NaNs
  // and equal zeros included).
  const __m256d sign = _mm256_set1_pd(-0.0), zero = _mm256_setzero_pd();
  const __m256d inf = _mm256_set1_pd(std::numeric_limits<double>::infinity());
  const __m256d m = _mm256_max_pd(rm, _mm256_max_pd(qm, base_m0));
  const __m256d eps = _mm256_mul_pd(_mm256_set1_pd(0x1p-46), m);
  const __m256d dx1 = _mm256_sub_pd(qx, px), dy1 = _mm256_sub_pd(qy, py);
  const __m256d dx2 = _mm256_sub_pd(rx, px), dy2 = _mm256_sub_pd(ry, py);
  const __m256d l = _mm256_mul_pd(dx1, dy2), r2 = _mm256_mul_pd(dy1, dx2);
  // dmax = max({0, |dx1|, |dy1|}), then max({dmax, |dx2|, |dy2|}): left to right.
  __m256d dmax = _mm256_max_pd(_mm256_andnot_pd(sign, dx1), zero);
  dmax = _mm256_max_pd(_mm256_andnot_pd(sign, dy1), dmax);
  dmax = _mm256_max_pd(_mm256_andnot_pd(sign, dx2), dmax);
  dmax = _mm256_max_pd(_mm256_andnot_pd(sign, dy2), dmax);
  // bound = 2 * ((8 eps) (dmax (1 + 2^-50) + eps) + 2^-51 (|l| + |r2|))
  const __m256d t0 = _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(8.0), eps),
                                   _mm256_add_pd(_mm256_mul_pd(dmax, _mm256_set1_pd(1 + 0x1p-50)), eps));
  const __m256d t1 = _mm256_mul_pd(_mm256_set1_pd(4 * 0x1p-53),
                                   _mm256_add_pd(_mm256_andnot_pd(sign, l), _mm256_andnot_pd(sign, r2)));
  const __m256d bound = _mm256_mul_pd(_mm256_set1_pd(2.0), _mm256_add_pd(t0, t1));
  const __m256d det = _mm256_sub_pd(l, r2);
  const __m256d finite = _mm256_and_pd(_mm256_cmp_pd(_mm256_andnot_pd(sign, det), inf, _CMP_LT_OQ),
                                       _mm256_cmp_pd(_mm256_andnot_pd(sign, bound), inf, _CMP_LT_OQ));
  return _mm256_and_pd(finite, _mm256_cmp_pd(det, bound, _CMP_GT_OQ));
}

/// The faces (base, ring k, ring k + 1) for k = 0..n-1 whose bit k of `faces` is set
/// (n <= kFaceBatchMax): whether face_filter_ccw proves every one of them, where base is
/// the filter values of the disc at the faces' common corner (the first point, as the
/// scalar scan passes it) and ring entry k the disc with position *p[k] and motion *mo[k]
/// at time now under gravity g (entry n closes the ring). Every pointer up to entry
/// 4 ceil((n + 1) / 4) - 1 must be valid; the entries past n and those of faces not
/// counted are read but ignored. The same decision as
/// face_filter_ccw(base, face_filter_disc_of(entry k), face_filter_disc_of(entry k + 1))
/// over the counted faces, for every input.
__attribute__((target("avx2"), noinline)) inline bool faces_proven_ccw_avx2(const FaceFilterDisc& base,
                                                                            const Vec2<double>* const* p,
                                                                            const Motion<double>* const* mo,
                                                                            std::size_t n, std::uint64_t faces,
                                                                            double now, const Vec2<double>& g) {
  // The ring's filter values, entries 0..n and the padding after them, four at a time; then
  // entry n once more past them: the last group of faces reads up to entry 4 ceil(n / 4).
  alignas(32) double x[kFaceBatchMax + 8], y[kFaceBatchMax + 8], m[kFaceBatchMax + 8];
  const __m256d now4 = _mm256_set1_pd(now);
  const __m256d g_abs = _mm256_set1_pd(std::fabs(g.x) + std::fabs(g.y));
  std::size_t filled = 0;
  for (; filled <= n; filled += 4) face_discs_x4(p + filled, mo + filled, now4, g_abs, x + filled, y + filled, m + filled);
  x[filled] = x[n], y[filled] = y[n], m[filled] = m[n];
  const __m256d px = _mm256_set1_pd(base.x), py = _mm256_set1_pd(base.y);
  const __m256d base_m0 = _mm256_set1_pd(std::max(0.0, base.m));
  for (std::size_t k = 0; k < n; k += 4) {
    const unsigned want = static_cast<unsigned>(faces >> k) & 0xFu;
    if (want == 0) continue;
    const __m256d ok = face_ccw_x4(px, py, base_m0, _mm256_load_pd(x + k), _mm256_load_pd(y + k),
                                   _mm256_load_pd(m + k), _mm256_loadu_pd(x + k + 1), _mm256_loadu_pd(y + k + 1),
                                   _mm256_loadu_pd(m + k + 1));
    if ((want & ~static_cast<unsigned>(_mm256_movemask_pd(ok))) != 0) return false;
  }
  return true;
}

/// faces_proven_ccw_avx2 with eight faces (and eight discs' filter values) a 512-bit vector
/// (face_batch_avx512.cpp, compiled without contraction to FMA), the ring given by its
/// motions alone: entry k's position is mo[k]->position_at(now, g), computed in the lanes
/// with Motion::position_at's operations in its order (the engine's positions at now), and
/// the rest the same operations in the same order in each lane, so the same decision as
/// face_filter_ccw(base, face_filter_disc_of(mo[k]->position_at(now, g), *mo[k], now, g), ...
/// entry k + 1 ...) over the counted faces, for every input. Every pointer up to entry
/// 8 ceil((n + 1) / 8) - 1 must be valid (at most entry 63). Only where have_avx512()
/// (flip_batch.hpp).
bool faces_proven_ccw_avx512(const FaceFilterDisc& base, const Motion<double>* const* mo, std::size_t n,
                             std::uint64_t faces, double now, const Vec2<double>& g);
/// The eight-lane disc values (x, y: mo[l]->position_at(now, g); m: face_filter_disc_of's)
/// into x, y, m [0..7], for the tests. Only where have_avx512().
void face_discs_x8(const Motion<double>* const mo[8], double now, const Vec2<double>& g, double* x, double* y,
                   double* m);

}  // namespace kinetri::kinetic::detail
#endif
