// The engine's view of certificates: polynomials in the time since now (polynomial/),
// built from the discs' states at now, and the times at which they fail. "Valid" is
// positive. Contact and wall times follow the impact rules: an approaching pair found
// touching or overlapping by round-off collides now; a receding one has no event.
#pragma once

#include <cmath>
#include <limits>
#include <optional>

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

/// -power_certificate(p, q, r, s), the flip certificate of an interior edge (valid while
/// positive), bit for bit: the same operations as polynomial::power_polynomial in the same
/// order, read straight from the engine's discs. The engine computes about 15 of these an
/// event, and converting the four discs to polynomial::MovingDisc copies (and the call)
/// cost an eighth of the arithmetic (tests/kinetic/flip_certificate_test.cpp compares the
/// two bit for bit for every T).
template <class T>
polynomial::Polynomial<T> flip_certificate(const MovingDisc<T>& p, const MovingDisc<T>& q, const MovingDisc<T>& r,
                                           const MovingDisc<T>& s) {
  struct Row {
    T x, u, y, v, z0, z1, z2;
  };
  const auto row = [&s](const MovingDisc<T>& d) {
    Row o{d.p.x - s.p.x, d.v.x - s.v.x, d.p.y - s.p.y, d.v.y - s.v.y, T(0), T(0), T(0)};
    o.z0 = o.x * o.x + o.y * o.y - (d.r - s.r) * (d.r + s.r);
    o.z1 = T(2) * (o.x * o.u + o.y * o.v);
    o.z2 = o.u * o.u + o.v * o.v;
    return o;
  };
  const Row a = row(p), b = row(q), c = row(r);
  T d[5] = {T(0), T(0), T(0), T(0), T(0)};
  const auto term = [&d](const Row& i, const Row& j, const Row& k, bool negate) {
    const T m0 = j.y * k.z0 - k.y * j.z0;
    const T m1 = j.y * k.z1 + j.v * k.z0 - k.y * j.z1 - k.v * j.z0;
    const T m2 = j.y * k.z2 + j.v * k.z1 - k.y * j.z2 - k.v * j.z1;
    const T m3 = j.v * k.z2 - k.v * j.z2;
    const T t[5] = {i.x * m0, i.x * m1 + i.u * m0, i.x * m2 + i.u * m1, i.x * m3 + i.u * m2, i.u * m3};
    for (int n = 0; n < 5; ++n) d[n] = negate ? T(d[n] - t[n]) : T(d[n] + t[n]);
  };
  term(a, b, c, false);
  term(b, a, c, true);
  term(c, a, b, false);
  return -polynomial::Polynomial<T>{d[0], d[1], d[2], d[3], d[4]};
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

/// Time from now until discs a and b touch while approaching.
template <class T>
std::optional<T> contact_time(const Vec2<T>& pa, const Vec2<T>& va, const T& ra, const Vec2<T>& pb,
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
