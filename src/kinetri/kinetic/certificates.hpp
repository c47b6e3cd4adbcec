// The engine's view of certificates: polynomials in the time since now (polynomial/),
// built from the discs' states at now, and the times at which they fail. "Valid" is
// positive. Contact and wall times follow the impact rules: an approaching pair found
// touching or overlapping by round-off collides now; a receding one has no event.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>

#include "kinetri/kinetic/motion.hpp"
#include "kinetri/polynomial/certificates.hpp"
#include "kinetri/polynomial/roots.hpp"

namespace kinetri::kinetic {

template <class T>
polynomial::MovingDisc<T> as_moving(const MovingDisc<T>& m) {
  return {m.p.x, m.p.y, m.v.x, m.v.y, m.r};
}

template <class T>
polynomial::Polynomial<T> power_certificate(const MovingDisc<T>& p, const MovingDisc<T>& q,
                                            const MovingDisc<T>& r, const MovingDisc<T>& s) {
  return polynomial::power_polynomial(as_moving(p), as_moving(q), as_moving(r), as_moving(s));
}

template <class T>
polynomial::DiscView<T> disc_view(const MovingDisc<T>& m) {
  return {m.p.x, m.p.y, m.v.x, m.v.y, m.r};
}

// GCC only: __builtin_shuffle is GCC's (clang builds, e.g. .ci/fuzz, take the scalar path, the same bits).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define KINETRI_POWER_AVX2 1
namespace detail {
/// Whether this CPU runs AVX2, asked once at start-up (__builtin_cpu_init first: the
/// initializer may run before libgcc's). A plain load where a function-local static
/// tested its guard at each of the ~15 calls an event.
inline const bool kHaveAvx2 = (__builtin_cpu_init(), __builtin_cpu_supports("avx2") != 0);
inline bool have_avx2() { return kHaveAvx2; }

/// power_coefficients for double on AVX2: the three terms of the determinant side by side
/// in the lanes of one 256-bit vector (lane l: term l, rows permuted), then summed in
/// power_coefficients' order. Every lane runs power_coefficients' operations in its order,
/// each one IEEE-rounded like the scalar code (no fused multiply-add: the target is avx2
/// alone, and GCC contracts only with fma), so the result is the same bit for bit, signs of
/// zeros included (tests/kinetic/flip_certificate_test.cpp). About 110 instructions against
/// 280 scalar (the engine computes about 15 of these an event); an earlier attempt with
/// two-lane SSE2 vectors was slower than scalar (lane shuffles, benchmarks.md).
typedef double PowerV4 __attribute__((vector_size(32)));
typedef long long PowerI4 __attribute__((vector_size(32)));
__attribute__((target("avx2"), noinline)) inline void power_coefficients_avx2(const MovingDisc<double>& p,
                                                                             const MovingDisc<double>& q,
                                                                             const MovingDisc<double>& r,
                                                                             const MovingDisc<double>& s,
                                                                             double d[5]) {
  using V = PowerV4;
  using I = PowerI4;
  // Lanes 0-2: the rows of p, q, r relative to s (lane 3 is unused).
  const V px = {p.p.x, q.p.x, r.p.x, 0}, py = {p.p.y, q.p.y, r.p.y, 0};
  const V vx = {p.v.x, q.v.x, r.v.x, 0}, vy = {p.v.y, q.v.y, r.v.y, 0};
  const V rr = {p.r, q.r, r.r, 0};
  const V x = px - s.p.x, u = vx - s.v.x, y = py - s.p.y, v = vy - s.v.y;
  const V z0 = x * x + y * y - (rr - s.r) * (rr + s.r);
  const V z1 = 2.0 * (x * u + y * v);
  const V z2 = u * u + v * v;
  // Terms (i, j, k) = (a, b, c), (b, a, c), (c, a, b): i is the row itself, j and k permuted.
  const I jm = {1, 0, 0, 3}, km = {2, 2, 1, 3};
  const V jy = __builtin_shuffle(y, jm), jv = __builtin_shuffle(v, jm), jz0 = __builtin_shuffle(z0, jm),
          jz1 = __builtin_shuffle(z1, jm), jz2 = __builtin_shuffle(z2, jm);
  const V ky = __builtin_shuffle(y, km), kv = __builtin_shuffle(v, km), kz0 = __builtin_shuffle(z0, km),
          kz1 = __builtin_shuffle(z1, km), kz2 = __builtin_shuffle(z2, km);
  const V m0 = jy * kz0 - ky * jz0;
  const V m1 = jy * kz1 + jv * kz0 - ky * jz1 - kv * jz0;
  const V m2 = jy * kz2 + jv * kz1 - ky * jz2 - kv * jz1;
  const V m3 = jv * kz2 - kv * jz2;
  const V t0 = x * m0, t1 = x * m1 + u * m0, t2 = x * m2 + u * m1, t3 = x * m3 + u * m2, t4 = u * m3;
  // Transpose (t0 t1 t2 t3) so that vector l holds term l of coefficients 0-3.
  const V a01 = __builtin_shuffle(t0, t1, I{0, 4, 2, 6}), b01 = __builtin_shuffle(t0, t1, I{1, 5, 3, 7});
  const V a23 = __builtin_shuffle(t2, t3, I{0, 4, 2, 6}), b23 = __builtin_shuffle(t2, t3, I{1, 5, 3, 7});
  const V l0 = __builtin_shuffle(a01, a23, I{0, 1, 4, 5}), l1 = __builtin_shuffle(b01, b23, I{0, 1, 4, 5});
  const V l2 = __builtin_shuffle(a01, a23, I{2, 3, 6, 7});
  const V zero = {0, 0, 0, 0};
  const V sum = ((zero + l0) - l1) + l2;  // d = 0, then + term a, - term b, + term c
  __builtin_memcpy(d, &sum, sizeof sum);
  d[4] = ((0.0 + t4[0]) - t4[1]) + t4[2];
}
}  // namespace detail
#endif

/// polynomial::power_coefficients of the engine's discs (the determinant, not yet negated);
/// for double on an AVX2 CPU the same operations in vector lanes.
template <class T>
[[gnu::always_inline]] inline void flip_coefficients(const MovingDisc<T>& p, const MovingDisc<T>& q,
                                                     const MovingDisc<T>& r, const MovingDisc<T>& s, T d[5]) {
#ifdef KINETRI_POWER_AVX2
  if constexpr (std::is_same_v<T, double>) {
    if (detail::have_avx2()) return detail::power_coefficients_avx2(p, q, r, s, d);
  }
#endif
  polynomial::power_coefficients(p, q, r, s, [](const MovingDisc<T>& m) { return disc_view(m); }, d);
}

/// -power_certificate(p, q, r, s), the flip certificate of an interior edge (valid while
/// positive), bit for bit, read straight from the engine's discs: the engine computes about
/// 15 of these an event, and converting the four discs to polynomial::MovingDisc copies (and
/// the call) cost an eighth of the arithmetic (tests/kinetic/flip_certificate_test.cpp
/// compares the two bit for bit for every T).
template <class T>
polynomial::Polynomial<T> flip_certificate(const MovingDisc<T>& p, const MovingDisc<T>& q, const MovingDisc<T>& r,
                                           const MovingDisc<T>& s) {
  T d[5];
  flip_coefficients(p, q, r, s, d);
  return polynomial::Polynomial<T>::negated(d);
}

template <class T>
polynomial::Polynomial<T> orient_certificate(const MovingDisc<T>& a, const MovingDisc<T>& b,
                                             const MovingDisc<T>& c) {
  return polynomial::orient_polynomial(as_moving(a), as_moving(b), as_moving(c));
}

/// First time >= 0 at which certificate c goes from valid (> 0) to invalid.
/// `just_became_valid`: c belongs to an edge created by a flip at now, so mathematically
/// c(0) = 0 with c > 0 just after; when the arithmetic of T says otherwise, the failure
/// sought is the first one after c turns positive, not "now", which would flip the edge
/// straight back.
template <class T>
std::optional<T> first_failure_time(const polynomial::Polynomial<T>& c, bool just_became_valid) {
  const T zero(0);
  if (just_became_valid && polynomial::sign_after(c, zero) != Sign::positive)
    return polynomial::failure_after_turning_valid(c);
  return polynomial::first_failure(c, zero, std::optional<T>());
}

/// A time tau >= 0 before which the certificate c (c(0) > 0) certainly has no root, from
/// c(t) >= q(t) = c0 - sum over negative c_k of |c_k| t^k: first each term kept below
/// c0 / (4 m) (m of them), then tau doubled while q(tau) > c0 / 4, so c > 0 on [0, tau]
/// with a margin far above rounding. Infinity when no coefficient is negative (Descartes:
/// no positive root). Computed in double (a bound, not a decision: the exact solve
/// happens at tau if the certificate is still alive); 0 when double cannot say.
template <class T>
double no_root_before(const polynomial::Polynomial<T>& c) {
  using Tr = number::NumberTraits<T>;
  const double c0 = Tr::to_double(c[0]);
  if (!(c0 > 0) || !std::isfinite(c0)) return 0;
  // q(t) = c0 - sum over negative c_k of |c_k| t^k <= c(t) for t >= 0, decreasing.
  double neg[5] = {0, 0, 0, 0, 0};
  int m = 0;
  for (int k = 1; k <= c.degree(); ++k)
    if (number::sign_of(c[k]) == Sign::negative) {
      neg[k] = -Tr::to_double(c[k]);
      if (!std::isfinite(neg[k])) return 0;
      ++m;
    }
  if (m == 0) return std::numeric_limits<double>::infinity();
  const auto q = [&](double t) { return c0 - t * (neg[1] + t * (neg[2] + t * (neg[3] + t * neg[4]))); };
  double bound = std::numeric_limits<double>::infinity();
  // The least of the four roots; the cube root (a libm call, the slowest step here) last,
  // and skipped when its argument exceeds 1.0001 bound^3: its root is then above
  // 1.00003 bound, far beyond the rounding of bound^3 (3 ulps), of cbrt (1 ulp) and the
  // factor 1 - 2^-40, so the minimum is the same double either way.
  for (int k : {1, 2, 4}) {
    if (neg[k] == 0) continue;
    const double x = c0 / (4.0 * m * neg[k]);
    const double root = k == 1 ? x : k == 2 ? std::sqrt(x) : std::sqrt(std::sqrt(x));
    bound = std::min(bound, root * (1 - 0x1p-40));
  }
  if (neg[3] != 0) {
    const double x = c0 / (4.0 * m * neg[3]);
    if (!(x > 1.0001 * (bound * bound * bound))) bound = std::min(bound, std::cbrt(x) * (1 - 0x1p-40));
  }
  // Each term is below c0 / (4m) at `bound`, so q(bound) >= 3 c0 / 4. Double it while q
  // stays above c0 / 4 (a margin far beyond the rounding of these few operations).
  for (int step = 0; step < 6 && q(2 * bound) > c0 / 4; ++step) bound *= 2;
  return std::isfinite(bound) ? bound : 0;
}

/// Time from now until discs a and b touch while approaching. Always inlined: the engine
/// computes about 15 an event, and GCC kept it a call (a dozen operations).
template <class T>
[[gnu::always_inline]] inline std::optional<T> contact_time(const Vec2<T>& pa, const Vec2<T>& va, const T& ra, const Vec2<T>& pb,
                              const Vec2<T>& vb, const T& rb) {
  return polynomial::collision_time(pa.x - pb.x, pa.y - pb.y, va.x - vb.x, va.y - vb.y, ra + rb);
}

/// Time from now until the gap c0 + c1 t + c2 t^2 between a disc and a wall closes while
/// the disc approaches the wall. A disc already touching or overlapping collides now if
/// it approaches; if it recedes, the next contact is sought after the gap reopens.
template <class T>
std::optional<T> wall_contact_time(const T& c0, const T& c1, const T& c2) {
  const T zero(0);
  if (number::sign_of(c2) == Sign::zero && number::sign_of(c0) == Sign::positive) {
    // No gravity along this wall's normal: a linear gap, closed by approaching only (the
    // same quotient first_failure would compute, without its general machinery).
    if (!(c1 < zero)) return std::nullopt;
    return T(c0 / -c1);
  }
  const polynomial::Polynomial<T> gap{c0, c1, c2};
  if (number::sign_of(c0) == Sign::positive) return polynomial::first_failure(gap, zero, std::optional<T>());
  // Touching or overlapping by round-off: approaching (the gap shrinking) collides now.
  if (polynomial::sign_after(gap.derivative(), zero) == Sign::negative) return zero;
  return polynomial::failure_after_turning_valid(gap);
}

}  // namespace kinetri::kinetic
