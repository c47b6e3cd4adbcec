// A cheap certified filter in front of the exact dyadic checks: the same certificates
// evaluated in double with a running error bound (value v, bound e: the exact value lies
// in [v - e, v + e]), so that most claims of a slot (the "fails now" signs, a recheck's
// "no root before B", "never fails", "not before t_q") are proved without exact
// arithmetic. Whatever the filter cannot decide goes to the exact path (slot_check.hpp),
// so the filter changes the verifier's speed, never its answers (a test compares both).
//
// Error bounds, round to nearest, u = 2^-53: for z = fl(x op y) with |fl(a) - a| <=
// u |fl(a)| in the normal range:
//   x + y, x - y:  e_z = (e_x + e_y + u |z|) K   (a sum that is subnormal is exact, and a
//                  zero sum of two exact doubles is exactly zero: e_z = 0 then);
//   x * y:         e_z = (|x| e_y + |y| e_x + e_x e_y + u |z|) K + eta, eta = 2^-1070
//                  covers underflow; a product with an exact zero factor is exactly zero;
// K = 1 + 2^-50 > (1 + u)^6 absorbs the rounding of the bound's own evaluation (at most
// six operations). A sign is certain when |v| > e; infinities and NaN never are.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "kinetri/kinetic/event_queue.hpp"
#include "kinetri/number/number_traits.hpp"
#include "kinetri/polynomial/polynomial.hpp"
#include "verify/slot_check.hpp"

namespace kinetri::verify {

struct Ae {
  double v = 0, e = 0;
  Ae() = default;
  Ae(double x) : v(x) {}  // an exact double
  Ae(int i) : v(i) {}
  Ae(double value, double bound) : v(value), e(bound) {}
};

namespace filter_detail {
inline constexpr double kU = 0x1p-53;
inline constexpr double kK = 1 + 0x1p-50;
inline constexpr double kEta = 0x1p-1070;
}  // namespace filter_detail

inline Ae operator+(const Ae& x, const Ae& y) {
  using namespace filter_detail;
  const double z = x.v + y.v;
  if (x.e == 0 && y.e == 0 && z == 0) return {0.0, 0.0};
  return {z, (x.e + y.e + kU * std::fabs(z)) * kK};
}
inline Ae operator-(const Ae& x) { return {-x.v, x.e}; }
inline Ae operator-(const Ae& x, const Ae& y) { return x + (-y); }
inline Ae operator*(const Ae& x, const Ae& y) {
  using namespace filter_detail;
  const double z = x.v * y.v;
  if ((x.v == 0 && x.e == 0) || (y.v == 0 && y.e == 0)) return {0.0, 0.0};
  return {z, (std::fabs(x.v) * y.e + std::fabs(y.v) * x.e + x.e * y.e + kU * std::fabs(z)) * kK + kEta};
}

/// +1 or -1 when certain, 0 when exactly zero (bound 0), 2 when unknown.
inline int certain_sign(const Ae& x) {
  if (x.v > x.e) return 1;
  if (-x.v > x.e) return -1;
  if (x.v == 0 && x.e == 0) return 0;
  return 2;
}

}  // namespace kinetri::verify

namespace kinetri::number {
/// For Polynomial<Ae>'s degree bookkeeping only (trim drops a coefficient when its sign is
/// zero): zero exactly when the enclosure is {0}, otherwise "positive" so the coefficient
/// stays. The filter never asks Polynomial<Ae> for a sign otherwise.
template <>
struct NumberTraits<verify::Ae> {
  static std::string name() { return "double-with-error-bound"; }
  static constexpr bool is_exact = false;
  static constexpr bool is_interval = true;
  static constexpr bool has_sqrt = false;
  static Sign sign(const verify::Ae& x) { return x.v == 0 && x.e == 0 ? Sign::zero : Sign::positive; }
  static double to_double(const verify::Ae& x) { return x.v; }
};
}  // namespace kinetri::number

namespace kinetri::verify {

using AePoly = polynomial::Polynomial<Ae>;

/// An exact double enclosure of a value held in T (exact for double; one ulp of double
/// otherwise).
template <class T>
Ae to_ae(const T& x) {
  if constexpr (std::is_same_v<T, double>) {
    return Ae(x);
  } else {
    const double d = number::NumberTraits<T>::to_double(x);
    return {d, std::fabs(d) * 0x1p-52 + filter_detail::kEta};
  }
}

/// A slot component in the filter's arithmetic (same order and semantics as Component).
struct AeComponent {
  kinetic::EventKind kind = kinetic::EventKind::flip;
  std::uint32_t data = 0;
  Mode mode{};
  AePoly poly;
  bool check_predicate = true;
};

/// The filter's verdict on everything about a slot except the queued component's root.
struct FilterOutcome {
  bool decided = false;  // all below is proved; else the exact path decides everything
  int predicates = 0, wrong_signs = 0;
  int queued = -1;                             // the queued component (an event claim)
  Resolved queued_resolved = Resolved::never;  // its semantics, for the exact bracket
};

/// `type`: 0 none, 1 event (component `queued`, at s_q), 2 recheck at s_q; s_q = t - now
/// as an enclosure (s_q_zero: exactly zero).
FilterOutcome filter_slot(const std::vector<AeComponent>& comps, int type, int queued, const Ae& s_q,
                          bool s_q_zero);

}  // namespace kinetri::verify
