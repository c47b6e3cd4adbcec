// First failure of a certificate polynomial and the disc-disc collision time, in T's own
// arithmetic (T floating: double, long double, float128, mpfr). A certificate is valid
// while p > 0; it fails at the first t >= t_now with p < 0 just after t. Roots are
// isolated by the sign changes of the derivative (monotone pieces) and refined by a
// safeguarded Illinois/bisection iteration until the bracket cannot shrink in T.
// Exact answers for rational coefficients: verify/exact_roots.hpp. Details: docs/roots.md.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <type_traits>

#include <boost/multiprecision/number.hpp>

#include "kinetri/polynomial/polynomial.hpp"

namespace kinetri::polynomial {

/// A point where a polynomial changes sign, and its sign just after the point.
template <class T>
struct SignChange {
  T at;
  Sign after;
};

/// At most 4 sign changes, increasing.
template <class T>
struct SignChanges {
  std::array<SignChange<T>, 4> items;
  int size = 0;
  void push(const T& at, Sign after) { items[static_cast<std::size_t>(size++)] = SignChange<T>{at, after}; }
};

namespace detail {

template <class T>
constexpr void require_floating() {
  using Tr = number::NumberTraits<T>;
  static_assert(!Tr::is_exact && !Tr::is_interval && Tr::has_sqrt,
                "kinetri::polynomial root finding runs in a floating T (double, long double, "
                "float128, mpfr); for exact coefficients use verify::exact_first_failure");
}

/// Binary exponent e with x = m 2^e, 0.5 <= |m| < 1 (x != 0), and exact scaling by 2^e.
template <class T>
int binary_exponent(const T& x) {
  using boost::multiprecision::frexp;
  using std::frexp;
  int e = 0;
  (void)frexp(x, &e);
  return e;
}
template <class T>
T scale_pow2(const T& x, int e) {
  using boost::multiprecision::ldexp;
  using std::ldexp;
  return T(ldexp(x, e));
}

/// p divided by the power of two that brings its largest coefficient into [0.5, 1): the
/// roots are unchanged and no intermediate (b^2, 4ac, Horner) overflows for |t| <= 1.
/// A coefficient more than T's exponent range below the largest may flush to 0.
template <class T>
Polynomial<T> normalized(const Polynomial<T>& p) {
  using Tr = number::NumberTraits<T>;
  if (p.is_zero()) return p;
  // The exponent of the largest coefficient (one frexp, not one per coefficient).
  T largest(0);
  for (int i = 0; i <= p.degree(); ++i)
    if (largest < Tr::abs(p[i])) largest = Tr::abs(p[i]);
  const int emax = binary_exponent(largest);
  // One exact power of two when it is representable, else ldexp per coefficient.
  const T factor = scale_pow2(T(1), -emax);
  const bool usable = Tr::is_finite(factor) && number::sign_of(factor) == Sign::positive &&
                      scale_pow2(factor, emax) == T(1);
  T c[5] = {T(0), T(0), T(0), T(0), T(0)};
  for (int i = 0; i <= p.degree(); ++i) c[i] = usable ? T(p[i] * factor) : scale_pow2(p[i], -emax);
  return Polynomial<T>{c[0], c[1], c[2], c[3], c[4]};
}

/// Cauchy's bound: every real root satisfies |t| < 1 + max |c_i / c_n|; clamped to T's
/// largest finite value (reached only for a subnormal leading coefficient).
template <class T>
T root_bound(const Polynomial<T>& p) {
  using Tr = number::NumberTraits<T>;
  const T lead = Tr::abs(p.leading());
  T m(0);
  for (int i = 0; i < p.degree(); ++i) {
    const T r = Tr::abs(p[i]) / lead;
    if (m < r) m = r;
  }
  T b = T(1) + m;
  if (!Tr::is_finite(b)) b = std::numeric_limits<T>::max();
  return b;
}

template <class T>
T midpoint(const T& a, const T& b) {
  const T w = b - a;
  if (number::NumberTraits<T>::is_finite(w)) return a + w / T(2);
  return a / T(2) + b / T(2);
}

/// Unit roundoff 2^-p of T (p: T's precision in bits; for Mpfr the current default).
template <class T>
T unit_roundoff() {
  if constexpr (std::is_same_v<T, number::Mpfr>)
    return scale_pow2(T(1), -static_cast<int>(number::mpfr_bits()));
  else
    return scale_pow2(T(1), -number::NumberTraits<T>::digits);
}

/// A bound on |Horner(q, x) - q(x)| in T: 2 gamma_{2n} sum |c_i| |x|^i (Higham, Accuracy
/// and Stability of Numerical Algorithms, 5.1), with a safety factor 2. A value within
/// it has no sign T can vouch for.
template <class T>
T horner_error_bound(const Polynomial<T>& q, const T& x) {
  using Tr = number::NumberTraits<T>;
  if (q.degree() <= 0) return T(0);
  const T ax = Tr::abs(x);
  T s = Tr::abs(q.leading());
  for (int i = q.degree() - 1; i >= 0; --i) s = s * ax + Tr::abs(q[i]);
  return T(4 * q.degree() + 2) * unit_roundoff<T>() * s;
}

/// The root of q in (a, b), where q(a) and q(b) are nonzero with opposite signs and q is
/// monotone on [a, b]. Brent's method (inverse quadratic interpolation, secant, and
/// bisection whenever those do not shrink the bracket fast enough; Brent, "Algorithms
/// for Minimization without Derivatives", 1973, ch. 4) down to a few ulps, then bisection
/// until no T lies strictly inside the bracket. Returns a point where q is exactly 0, or
/// else the bracket's right end: the first T value seen with the sign after the root.
template <class T>
T refine_root(const Polynomial<T>& q, T a, T b, T fa, T fb) {
  using Tr = number::NumberTraits<T>;
  const T lo0 = a, hi0 = b;
  const Sign s_lo = number::sign_of(fa);
  const T u = unit_roundoff<T>();
  const T tiny = std::numeric_limits<T>::min();
  T c = a, fc = fa, d = b - a, e = d;
  for (int iter = 0; iter < 200; ++iter) {
    if (number::sign_of(fb) == number::sign_of(fc)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (Tr::abs(fc) < Tr::abs(fb)) {
      a = b; b = c; c = a;
      fa = fb; fb = fc; fc = fa;
    }
    const T tol = T(2) * u * Tr::abs(b) + tiny;
    const T m = (c - b) / T(2);
    if (number::sign_of(fb) == Sign::zero) return b;
    if (!(Tr::abs(m) > tol)) break;
    if (!(Tr::abs(e) < tol) && Tr::abs(fb) < Tr::abs(fa)) {
      const T s = fb / fa;
      T p, qq;
      if (a == c) {
        p = T(2) * m * s;
        qq = T(1) - s;
      } else {
        const T qa = fa / fc, r = fb / fc;
        p = s * (T(2) * m * qa * (qa - r) - (b - a) * (r - T(1)));
        qq = (qa - T(1)) * (r - T(1)) * (s - T(1));
      }
      if (p > T(0)) qq = -qq; else p = -p;
      const T lim1 = T(3) * m * qq - Tr::abs(T(tol * qq)), lim2 = Tr::abs(T(e * qq));
      if (T(2) * p < (lim1 < lim2 ? lim1 : lim2)) {
        e = d;
        d = p / qq;
      } else {
        d = m;
        e = m;
      }
    } else {
      d = m;
      e = m;
    }
    a = b;
    fa = fb;
    if (Tr::abs(d) > tol) b = b + d;
    else b = b + (m > T(0) ? tol : T(-tol));
    fb = q(b);
  }
  // The bracket is now a few ulps wide between b and c; close it by bisection.
  T lo = b < c ? b : c, hi = b < c ? c : b;
  if (lo < lo0) lo = lo0;
  if (hi0 < hi) hi = hi0;
  if (number::sign_of(q(lo)) != s_lo) lo = lo0;  // keep the invariant robustly
  if (number::sign_of(q(hi)) == s_lo) hi = hi0;
  for (;;) {
    const T mid = midpoint(lo, hi);
    if (!(lo < mid && mid < hi)) break;
    const Sign sm = number::sign_of(q(mid));
    if (sm == Sign::zero) return mid;
    if (sm == s_lo) lo = mid; else hi = mid;
  }
  return hi;
}

/// Real roots r1 < r2 of a quadratic q (degree 2) by the cancellation-free pair q/a,
/// c/q with q = -(b + sign(b) sqrt(disc)) / 2. False when the discriminant is not above
/// its rounding error bound 4u(b^2 + |4ac|): no root, or a touch T cannot tell from one.
template <class T>
bool quadratic_roots(const Polynomial<T>& q, T& r1, T& r2) {
  using Tr = number::NumberTraits<T>;
  const T& a = q[2];
  const T& b = q[1];
  const T& c = q[0];
  const T bb = b * b, ac4 = T(4) * a * c;
  const T disc = bb - ac4;
  const T disc_error = T(4) * unit_roundoff<T>() * (bb + Tr::abs(ac4));
  if (!(disc > disc_error)) return false;
  const T sq = Tr::sqrt(disc);
  const T qq = number::sign_of(b) == Sign::negative ? T((sq - b) / T(2)) : T(-(b + sq) / T(2));
  r1 = qq / a;
  r2 = c / qq;
  if (r2 < r1) std::swap(r1, r2);
  return r1 < r2;  // two roots rounded together show no sign change
}

/// Closed forms for degree <= 2.
template <class T>
SignChanges<T> sign_changes_closed(const Polynomial<T>& q, const T& lo, const T& hi) {
  SignChanges<T> out;
  const auto keep = [&](const T& t, Sign after) {
    if (lo < t && t < hi) out.push(t, after);
  };
  if (q.degree() == 1) {
    keep(T(-q[0] / q[1]), number::sign_of(q[1]));
  } else if (q.degree() == 2) {
    T r1, r2;
    if (!quadratic_roots(q, r1, r2)) return out;
    const Sign sa = number::sign_of(q[2]);
    keep(r1, -sa);
    keep(r2, sa);
  }
  return out;
}

/// First failure of a quadratic after t_now, given p >= 0 just after t_now: read off the
/// intervals where p < 0 (between the roots when a > 0, outside them when a < 0).
template <class T>
std::optional<T> first_failure_quadratic(const Polynomial<T>& q, const T& t_now) {
  T r1, r2;
  const bool up = number::sign_of(q[2]) == Sign::positive;
  if (!quadratic_roots(q, r1, r2)) {
    // Of one sign but for a touch: a < 0 is negative almost everywhere, so p >= 0 just
    // after t_now means t_now is within rounding of the touch.
    if (up) return std::nullopt;
    return t_now;
  }
  if (up) {
    if (t_now < r1) return r1;
    if (t_now < r2) return t_now;
    return std::nullopt;
  }
  if (t_now < r1) return t_now;
  if (t_now < r2) return r2;
  return t_now;
}

/// Points in the open interval (lo, hi) where q changes sign, increasing, with the sign
/// after each. Degree <= 2: closed forms; degree 3-4: the sign changes of q' cut (lo, hi)
/// into pieces where q is monotone, and each piece has at most one root.
/// With first_only, stops after the first change (what first_failure needs).
template <class T>
SignChanges<T> sign_changes(const Polynomial<T>& q, const T& lo, const T& hi, bool first_only = false) {
  if (q.degree() <= 2) return sign_changes_closed(q, lo, hi);
  const SignChanges<T> crit = sign_changes(q.derivative(), lo, hi);
  const int m = crit.size + 1;  // number of pieces
  std::array<T, 6> x;
  std::array<T, 6> v;
  x[0] = lo;
  for (int i = 0; i < crit.size; ++i) x[static_cast<std::size_t>(i + 1)] = crit.items[static_cast<std::size_t>(i)].at;
  x[static_cast<std::size_t>(m)] = hi;
  std::array<Sign, 6> sv;
  for (int i = 0; i <= m; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    v[ui] = q(x[ui]);
    // A value inside the rounding error bound counts as 0: a touch (or a dip too shallow
    // for T to see) must not become a failure by noise.
    const bool certain = horner_error_bound(q, x[ui]) < number::NumberTraits<T>::abs(v[ui]);
    sv[ui] = certain ? number::sign_of(v[ui]) : Sign::zero;
  }
  const auto sgn = [&](int i) { return sv[static_cast<std::size_t>(i)]; };
  // Sign of q just inside piece i at its left and right ends (q monotone on the piece).
  const auto left = [&](int i) { return sgn(i) != Sign::zero ? sgn(i) : sgn(i + 1); };
  const auto right = [&](int i) { return sgn(i + 1) != Sign::zero ? sgn(i + 1) : sgn(i); };
  SignChanges<T> out;
  for (int i = 0; i < m; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    // An interior cut point that is itself a root (a triple root, or an exact hit).
    if (i > 0 && sgn(i) == Sign::zero && to_int(right(i - 1)) * to_int(left(i)) < 0) {
      out.push(x[ui], left(i));
      if (first_only) return out;
    }
    if (to_int(left(i)) * to_int(right(i)) < 0) {
      out.push(refine_root(q, x[ui], x[ui + 1], v[ui], v[ui + 1]), right(i));
      if (first_only) return out;
    }
  }
  return out;
}

}  // namespace detail

/// First failure of the certificate p (valid while p > 0): the smallest t in
/// [t_now, horizon) with p < 0 just after t, or nullopt. Hence t_now itself when p is
/// negative just after t_now (a root at t_now with a negative sign after, or a
/// certificate already invalid); an even-multiplicity root (a touch) is no failure; the
/// zero polynomial never fails. horizon = nullopt means unbounded.
template <class T>
std::optional<T> first_failure(const Polynomial<T>& p, const T& t_now,
                               const std::optional<T>& horizon) {
  detail::require_floating<T>();
  if (horizon && !(t_now < *horizon)) return std::nullopt;
  if (p.is_zero()) return std::nullopt;
  const Polynomial<T> q = detail::normalized(p);
  if (q.is_zero()) return std::nullopt;
  if (sign_after(q, t_now) == Sign::negative) return t_now;
  if (q.degree() == 2) {
    const std::optional<T> t = detail::first_failure_quadratic(q, t_now);
    if (t && horizon && !(*t < *horizon)) return std::nullopt;
    return t;
  }
  T hi = horizon ? *horizon : detail::root_bound(q);
  if (!horizon && hi < t_now) return std::nullopt;
  const SignChanges<T> changes = detail::sign_changes(q, t_now, hi, true);
  if (changes.size == 0) return std::nullopt;
  const SignChange<T>& first = changes.items[0];
  // A first change towards positive means T saw p negative before it although the
  // direct sign at t_now was positive: both are within rounding of t_now, so fail now.
  if (first.after != Sign::negative) return t_now;
  return first.at;
}

/// first_failure from t = 0 with no horizon.
template <class T>
std::optional<T> first_failure(const Polynomial<T>& p) {
  return first_failure(p, T(0), std::optional<T>());
}

/// First contact time t >= 0 of two discs with relative position (dx, dy), relative
/// velocity (dvx, dvy) and sigma = r1 + r2, while approaching; nullopt when receding or
/// missing. A grazing pair (discriminant exactly 0) gets its touching time. An
/// approaching pair already in contact or overlapping (by round-off) collides now.
template <class T>
std::optional<T> collision_time(const T& dx, const T& dy, const T& dvx, const T& dvy,
                                const T& sigma) {
  detail::require_floating<T>();
  const T b = dx * dvx + dy * dvy;
  if (!(b < T(0))) return std::nullopt;
  const T c = dx * dx + dy * dy - sigma * sigma;
  if (!(c > T(0))) return T(0);
  const T a = dvx * dvx + dvy * dvy;
  const T disc = b * b - a * c;
  if (disc < T(0)) return std::nullopt;
  // The root c / q with q = -b + sqrt(disc) > 0: no cancellation since -b > 0.
  return T(c / (-b + number::NumberTraits<T>::sqrt(disc)));
}

#define KINETRI_POLYNOMIAL_ROOTS_EXTERN(T)                                                 \
  extern template std::optional<T> first_failure<T>(const Polynomial<T>&, const T&,        \
                                                    const std::optional<T>&);              \
  extern template std::optional<T> collision_time<T>(const T&, const T&, const T&,         \
                                                     const T&, const T&);
KINETRI_POLYNOMIAL_ROOTS_EXTERN(double)
KINETRI_POLYNOMIAL_ROOTS_EXTERN(long double)
KINETRI_POLYNOMIAL_ROOTS_EXTERN(number::Float128)
KINETRI_POLYNOMIAL_ROOTS_EXTERN(number::Mpfr)
#undef KINETRI_POLYNOMIAL_ROOTS_EXTERN

}  // namespace kinetri::polynomial
