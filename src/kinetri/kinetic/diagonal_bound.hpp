// The plain engine's cheap bound for a flip's new diagonal (docs/roots.md, "The new
// diagonal's bound"): a time before which its flip certificate, which is mathematically 0
// at now and rising, certainly does not fail (with first_failure_time(c, true)'s
// semantics), so the edge gets a tentative recheck there instead of an exact solve.
// Kept apart from certificates.hpp's no_root_before (its own function, its own file).
#pragma once

#include <cmath>
#include <limits>

#include "kinetri/number/number_traits.hpp"
#include "kinetri/polynomial/polynomial.hpp"

namespace kinetri::kinetic {

/// A time tau > 0 such that the certificate c (its coefficients as exact reals, read as
/// doubles) has, on (0, tau], at most one root, a turn from negative to positive, and is
/// positive at tau: first_failure_time(c, true) (the first failure after c turns
/// positive) is then after tau, and a recheck at tau sees a valid certificate. 0 when no
/// such bound is shown (c1 <= 0, a turn not clear of the rounding, coefficients not
/// finite): the caller solves exactly. Infinity when c never fails after its turn.
///
/// Why it holds. Write c(t) = c0 + t r(t), r(t) = c1 + c2 t + c3 t^2 + c4 t^3, c1 > 0.
/// For t >= 0, r(t) >= q(t) = c1 - sum over negative c_k (k >= 2) of n_k t^(k-1),
/// n_k = |c_k|, and q decreases. tau is chosen as no_root_before chooses its bound, on r
/// with margin c1 / 4: each term n_k tau^(k-1) below c1 / (4m) (m terms), then tau doubled
/// while q(2 tau) > c1 / 4. So r > c1 / 5 on [0, tau] (the few roundings of q are far
/// inside c1 / 20). Hence c(t) >= c0 + t c1 / 5 on [0, tau]:
///  * c0 >= 0: c > 0 on (0, tau]: no root at all, the failure is after tau.
///  * c0 < 0: c > 0 on (t*, tau] with t* = 5 |c0| / c1 (rounded up), and tau >= 16 t* is
///    required, so c(tau) >= 15 |c0|: well clear of the residue |c0| (the rounding noise
///    a recheck's recomputed certificate sees). On [0, t*], c'(t) >= d(t) = c1 - sum over
///    negative c_k of k n_k t^(k-1) (decreasing), and d(t*) > c1 / 2 is required: c
///    increases on [0, t*], so it has exactly one root there, negative to positive, and
///    none after it before tau. (With this q the check is implied: q > c1 / 5 on [0, t*]
///    gives d >= 3 c1 / 5 on [0, t*/4] and c > 0 on (t*/4, t*] (docs/roots.md); the check
///    keeps the proof local, whatever minorant chose tau.)
/// Coefficients are read with T's rounding to double and moved the safe way (c0 down, c1
/// down, each negative c_k up in magnitude, by 2^-50 relative): for T = double exact
/// already, for wider T the bound is that of a polynomial below c on [0, tau].
template <class T>
double new_diagonal_bound(const polynomial::Polynomial<T>& c) {
  using Tr = number::NumberTraits<T>;
  constexpr double up = 1 + 0x1p-50, down = 1 - 0x1p-50;
  const double c1 = Tr::to_double(c[1]) * down;
  const double c0r = Tr::to_double(c[0]);
  const double c0 = c0r < 0 ? c0r * up : c0r * down;
  if (!(c1 > 0) || !std::isfinite(c1) || !std::isfinite(c0)) return 0;
  double neg[5] = {0, 0, 0, 0, 0};
  int m = 0;
  for (int k = 2; k <= 4; ++k) {  // all of them: the degree does not see a NaN (its sign is 0)
    const double ck = Tr::to_double(c[k]);
    if (!std::isfinite(ck)) return 0;
    if (ck < 0) {
      neg[k] = -ck * up;
      if (!std::isfinite(neg[k])) return 0;
      ++m;
    }
  }
  // No negative coefficient beyond c1: r >= c1 and c' >= c1 for all t >= 0, so c rises
  // through its one root (if c0 < 0) and stays positive for good.
  if (m == 0) return std::numeric_limits<double>::infinity();
  // q(t) = c1 - sum n_k t^(k-1) <= r(t) for t >= 0, decreasing.
  const auto q = [&](double t) { return c1 - t * (neg[2] + t * (neg[3] + t * neg[4])); };
  const double quarter = c1 / (4.0 * m);
  double bound = std::numeric_limits<double>::infinity();
  if (neg[2] > 0) bound = std::min(bound, quarter / neg[2]);
  if (neg[3] > 0) bound = std::min(bound, std::sqrt(quarter / neg[3]));
  if (neg[4] > 0) {
    // The cube root (a libm call) only when it can be the least: x > 1.0001 b^3 puts
    // cbrt(x) above 1.00003 b, beyond every rounding here (a normal cube only).
    const double x = quarter / neg[4];
    const double cube = bound * bound * bound;
    if (!(cube >= 0x1p-1000 && x > 1.0001 * cube)) bound = std::min(bound, std::cbrt(x));
  }
  // Each term is below c1 / (4m) at `bound` (the factor covers the roundings of the
  // quotient, sqrt and cbrt), so q(bound) >= 3 c1 / 4; doubled while q stays above c1 / 4.
  bound *= 1 - 0x1p-40;
  for (int step = 0; step < 6 && q(2 * bound) > c1 / 4; ++step) bound *= 2;
  if (!(bound > 0) || !std::isfinite(bound)) return 0;
  if (c0 < 0) {
    const double turn = 5 * (-c0 / c1) * up;  // t*: c0 + t c1 / 5 > 0 beyond it
    if (!(turn > 0) || !std::isfinite(turn) || !(bound >= 16 * turn)) return 0;
    // c' >= d(t) = c1 - sum k n_k t^(k-1) > c1 / 2 on [0, t*]: c rises through its turn.
    const double d = c1 - turn * (2 * neg[2] + turn * (3 * neg[3] + turn * 4 * neg[4]));
    if (!(d > c1 / 2)) return 0;
  }
  return bound;
}

}  // namespace kinetri::kinetic
