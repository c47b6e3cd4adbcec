// First failure of a certificate polynomial and the disc-disc collision time, in T's own
// arithmetic (T floating: double, long double, float128, mpfr). A certificate is valid
// while p > 0; it fails at the first t >= t_now with p < 0 just after t. Roots are
// isolated by the sign changes of the derivative (monotone pieces) and refined by a
// safeguarded Illinois/bisection iteration until the bracket cannot shrink in T.
// Exact answers for rational coefficients: verify/exact_roots.hpp. Details: docs/roots.md.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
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

/// For a normal double x whose 2^-e is normal too (x < 2^1022): e = frexp's exponent of x and
/// factor = 2^-e, read off and built from the bits (the same values as frexp and ldexp, three
/// libm calls a solve fewer). False otherwise (every other T, and zero, subnormal, huge,
/// infinite or NaN x): normalized then asks libm.
template <class T>
bool normal_scale(const T& x, int& e, T& factor) {
  if constexpr (std::is_same_v<T, double>) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
    const int biased = static_cast<int>((bits >> 52) & 0x7ff);
    // x = 1.f 2^(biased - 1023) = 0.1f 2^(biased - 1022).
    if (biased == 0 || biased == 0x7ff || biased - 1022 > 1022) return false;
    e = biased - 1022;
    factor = std::bit_cast<double>(static_cast<std::uint64_t>(1023 - e) << 52);
    return true;
  } else {
    (void)x, (void)e, (void)factor;
    return false;
  }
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
  // One exact power of two when it is representable, else ldexp per coefficient.
  T factor;
  bool usable;
  int emax;
  if (!normal_scale(largest, emax, factor)) {
    emax = binary_exponent(largest);
    factor = scale_pow2(T(1), -emax);
    usable = Tr::is_finite(factor) && number::sign_of(factor) == Sign::positive && scale_pow2(factor, emax) == T(1);
  } else {
    usable = true;
  }
  T c[5] = {T(0), T(0), T(0), T(0), T(0)};
  for (int i = 0; i <= p.degree(); ++i) c[i] = usable ? T(p[i] * factor) : scale_pow2(p[i], -emax);
  return Polynomial<T>{c[0], c[1], c[2], c[3], c[4]};
}

/// An end of the search past every real root: twice Cauchy's bound 1 + M, M = max
/// |c_i / c_n| (every real root has |t| < 1 + M). At t = 2(1 + M) the leading term
/// dominates the rest by a factor 2 (sum_{i<n} |c_i| t^i < |c_n| t^n M / (t - 1) <
/// |c_n| t^n / 2), so p's sign there is certain in any precision, whereas at 1 + M itself
/// a root may lie within rounding of the bound. Clamped to T's largest finite value
/// (reached only for a subnormal leading coefficient or M near T's maximum).
template <class T>
T root_bound(const Polynomial<T>& p) {
  using Tr = number::NumberTraits<T>;
  const T lead = Tr::abs(p.leading());
  T m(0);
  for (int i = 0; i < p.degree(); ++i) {
    const T r = Tr::abs(p[i]) / lead;
    if (m < r) m = r;
  }
  T b = T(2) * (T(1) + m);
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
  if constexpr (std::is_same_v<T, number::Mpfr>) {
    return scale_pow2(T(1), -static_cast<int>(number::mpfr_bits()));
  } else {
    // A constant of the type: computed once (the error bounds ask for it at every
    // evaluation, and ldexp is a libm call).
    static const T u = scale_pow2(T(1), -number::NumberTraits<T>::digits);
    return u;
  }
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

/// q(x) scaled by |x|^-n for |x| > 1: sign(x)^n rev(q)(y), y = fl(1/x), with rev(q)(y) =
/// y^n q(1/y) = sum c_i y^(n-i) evaluated by Horner. For a normalized q (coefficients
/// below 1) and |y| < 1 nothing overflows, whereas q(x) itself overflows in T for |x|
/// beyond about (T's maximum)^(1/n) (1e77 in double for a quartic: the root bound of a
/// polynomial with coefficients spread over 2^513 is 1e154, docs/fuzzing.md finding 3).
/// Same sign as q(x); continuous with q at |x| = 1.
template <class T>
T reversed_value(const Polynomial<T>& q, const T& x) {
  const int n = q.degree();
  const T y = T(1) / x;
  T acc = q[0];
  for (int i = 1; i <= n; ++i) acc = acc * y + q[i];
  return (n % 2 == 1 && x < T(0)) ? T(-acc) : acc;
}

/// A bound on |reversed_value(q, x) - q(x) / |x|^n|: Horner's 2 gamma_{2n} sum |c_i|
/// |y|^(n-i) plus the rounding of y = fl(1/x) = (1/x)(1 + d), |d| <= u, which moves
/// each term by at most (1 + u)^n - 1 ~ n u; with the safety factor 2, (6n + 4) u sum.
template <class T>
T reversed_error_bound(const Polynomial<T>& q, const T& x) {
  using Tr = number::NumberTraits<T>;
  const int n = q.degree();
  if (n <= 0) return T(0);
  const T ay = Tr::abs(T(T(1) / x));
  T s = Tr::abs(q[0]);
  for (int i = 1; i <= n; ++i) s = s * ay + Tr::abs(q[i]);
  return T(6 * n + 4) * unit_roundoff<T>() * s;
}

#ifdef KINETRI_ROOTS_COUNT_EVALUATIONS
/// Measurement hook (off by default): polynomial evaluations by the root finder.
inline thread_local long evaluation_count = 0;
#define KINETRI_ROOTS_COUNT() (++::kinetri::polynomial::detail::evaluation_count)
#else
#define KINETRI_ROOTS_COUNT() ((void)0)
#endif

/// The function refine_root iterates on: q itself, or (scaled) q for |t| <= 1 and
/// q(t) / |t|^n beyond, which has q's sign and roots and never overflows.
template <class T>
T refine_value(const Polynomial<T>& q, const T& x, bool scaled) {
  if (!scaled || !(T(1) < number::NumberTraits<T>::abs(x))) return q(x);
  return reversed_value(q, x);
}

/// Bisection of a bracket [lo, hi] (f of sign s_lo at lo, of the other sign or 0 at hi)
/// until no T lies strictly inside it: a midpoint where f is exactly 0, else hi, the
/// first T seen with the sign after the root. Both refinements end with it.
template <class T, class F>
T close_bracket(const F& f, T lo, T hi, Sign s_lo) {
  for (;;) {
    const T mid = midpoint(lo, hi);
    if (!(lo < mid && mid < hi)) break;
    const Sign sm = number::sign_of(f(mid));
    if (sm == Sign::zero) return mid;
    if (sm == s_lo) lo = mid; else hi = mid;
  }
  return hi;
}

template <class T>
T refine_root_brent(const Polynomial<T>& q, T a, T b, T fa, T fb, bool scaled);

/// The root of q in (a, b), where q(a) and q(b) are nonzero with opposite signs and q is
/// monotone on [a, b], for an unscaled q. Returns a point where q is exactly 0, or else
/// the bracket's right end once no T lies strictly inside it: the first T value seen with
/// the sign after the root (refine_root's contract).
/// - Start: the root of q's quadratic Taylor model at the end with the smaller |q| (that
///   end is often a critical point of q, a cut point, where q' vanishes and Newton cannot
///   start), else the secant point, else the midpoint.
/// - Newton steps (q and q' in one Horner pass, the same operations as Polynomial's, so
///   the same signs at the ends as the caller's fa, fb) while each stays inside the bracket
///   and at most halves the step before (rtsafe's test); a converged step probes one
///   tolerance further, which closes the bracket's far side.
/// - The first step that fails the test hands the bracket to Brent (refine_root_brent):
///   a near double root, where Newton is slow.
/// - Bisection until no T lies strictly inside the bracket, as after Brent.
/// On the engine's certificates (gas-1024) this takes 6.7 evaluations a root where Brent
/// took 12.3, with cheaper steps (docs/benchmarks.md, ninth round); the root is Brent's
/// in 94% of cases and a few ulps away (another sign change T sees in the root's rounding
/// noise) in the rest.
template <class T>
T refine_root_newton(const Polynomial<T>& q, T a, T b, T fa, T fb) {
  using Tr = number::NumberTraits<T>;
  const int n = q.degree();
  const auto eval = [&](const T& x, T& d) {
    KINETRI_ROOTS_COUNT();
    T p = q[n];
    d = T(0);
    for (int i = n - 1; i >= 0; --i) {
      d = d * x + p;
      p = p * x + q[i];
    }
    return p;
  };
  const Sign s_lo = number::sign_of(fa);
  const T u = unit_roundoff<T>();
  const T tiny = std::numeric_limits<T>::min();
  T lo = a, hi = b, flo = fa, fhi = fb;
  T x = midpoint(a, b);
  {
    const bool at_a = Tr::abs(fa) < Tr::abs(fb);
    const T e = at_a ? a : b;
    KINETRI_ROOTS_COUNT();
    T p = q[n], d1(0), d2(0);  // q(e), q'(e), q''(e) / 2
    for (int i = n - 1; i >= 0; --i) {
      d2 = d2 * e + d1;
      d1 = d1 * e + p;
      p = p * e + q[i];
    }
    // The roots h of d2 h^2 + d1 h + p, as -2p / (d1 +- sqrt(disc)); the nearest one into
    // the bracket.
    const T disc = d1 * d1 - T(4) * p * d2;
    bool found = false;
    if (!(disc < T(0)) && Tr::is_finite(disc)) {
      const T sq = Tr::sqrt(disc);
      const T dens[2] = {T(d1 + sq), T(d1 - sq)};
      T best(0);
      for (const T& den : dens) {
        if (number::sign_of(den) == Sign::zero) continue;
        const T h = T(T(-2) * p) / den;
        const T c = T(e + h);
        if (a < c && c < b && (!found || Tr::abs(h) < Tr::abs(best))) {
          best = h;
          found = true;
        }
      }
      if (found) x = T(e + best);
    }
    if (!found) {
      const T c = T(a - fa * T(T(b - a) / T(fb - fa)));
      if (a < c && c < b) x = c;
    }
  }
  T step_before = b - a;  // the last step's length (rtsafe's dxold)
  for (int iter = 0; iter < 200; ++iter) {
    T d;
    const T f = eval(x, d);
    const Sign sf = number::sign_of(f);
    if (sf == Sign::zero) return x;
    if (sf == s_lo) {
      lo = x;
      flo = f;
    } else {
      hi = x;
      fhi = f;
    }
    const T tol = T(2) * u * Tr::abs(x) + tiny;
    // A few ulps wide: bisection closes it.
    if (!(hi - lo > T(8) * tol)) break;
    const T dx = f / d;
    const T next = x - dx;
    const T adx = Tr::abs(dx);
    if (!Tr::is_finite(dx) || !(lo < next && next < hi) || T(2) * adx > step_before)
      return refine_root_brent(q, lo, hi, flo, fhi, false);
    step_before = adx;
    x = next;
    // Converged to within a few ulps from one side: probe one tolerance further, which
    // (the root being that close) lands on the far side and closes the bracket.
    if (adx < T(4) * tol) {
      const T probe = number::sign_of(dx) == Sign::negative ? T(next + tol) : T(next - tol);
      if (lo < probe && probe < hi) x = probe;
    }
  }
  return close_bracket(
      [&](const T& m) {
        KINETRI_ROOTS_COUNT();
        return q(m);
      },
      lo, hi, s_lo);
}

/// The root of q in (a, b), where q(a) and q(b) are nonzero with opposite signs and q is
/// monotone on [a, b]. Brent's method (inverse quadratic interpolation, secant, and
/// bisection whenever those do not shrink the bracket fast enough; Brent, "Algorithms
/// for Minimization without Derivatives", 1973, ch. 4) down to a few ulps, then bisection
/// until no T lies strictly inside the bracket. Returns a point where q is exactly 0, or
/// else the bracket's right end: the first T value seen with the sign after the root.
/// With `scaled` (Horner overflows at an end), the iteration runs on q(t) / |t|^n for
/// |t| > 1 (refine_value): same signs, same root, finite values; fa and fb must be
/// values of that function.
template <class T>
T refine_root_brent(const Polynomial<T>& q, T a, T b, T fa, T fb, bool scaled) {
  using Tr = number::NumberTraits<T>;
  const auto f = [&](const T& x) {
    KINETRI_ROOTS_COUNT();
    return refine_value(q, x, scaled);
  };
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
    fb = f(b);
  }
  // The bracket is now a few ulps wide between b and c; close it by bisection.
  T lo = b < c ? b : c, hi = b < c ? c : b;
  if (lo < lo0) lo = lo0;
  if (hi0 < hi) hi = hi0;
  if (number::sign_of(f(lo)) != s_lo) lo = lo0;  // keep the invariant robustly
  if (number::sign_of(f(hi)) == s_lo) hi = hi0;
  return close_bracket(f, lo, hi, s_lo);
}

/// The root of q in (a, b) (refine_root_newton's contract): Newton for q itself, Brent on
/// the scaled function when Horner overflows at an end.
template <class T>
T refine_root(const Polynomial<T>& q, T a, T b, T fa, T fb, bool scaled = false) {
  return scaled ? refine_root_brent(q, a, b, fa, fb, true) : refine_root_newton(q, a, b, fa, fb);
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

/// q(t) / t^m, where q's m lowest coefficients are exactly 0 (m below the degree): an exact
/// shift of the coefficients, the same sign and roots as q for t > 0.
template <class T>
Polynomial<T> without_roots_at_zero(const Polynomial<T>& q) {
  int m = 0;
  while (m < q.degree() && number::sign_of(q[m]) == Sign::zero) ++m;
  if (m == 0) return q;
  Polynomial<T> r;
  for (int i = m; i <= q.degree(); ++i) r.set(i - m, q[i]);
  return r;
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

/// The points in the open interval (lo, hi) where q changes sign, increasing, passed to
/// emit(at, after) as they are found; emit returns true to stop (then so does this, with
/// true). Degree <= 2: closed forms; degree 3-4: the sign changes of q' cut (lo, hi) into
/// pieces where q is monotone, and each piece has at most one root. Lazy: a piece of q
/// is examined as soon as its cut points are known (step i needs the signs at x_0 ..
/// x_{i+1} only), so a stop skips refining the later roots of q' (and q''), with the
/// same cut points, values and refinements as the full enumeration before the stop.
/// A non-owning reference to a callable bool(const T&, Sign): one type for every level of
/// the recursion on derivatives (a lambda type per level would not terminate).
template <class T>
class EmitRef {
 public:
  template <class F>
  EmitRef(F& f) : obj_(&f), call_([](void* o, const T& at, Sign after) { return (*static_cast<F*>(o))(at, after); }) {}
  bool operator()(const T& at, Sign after) const { return call_(obj_, at, after); }

 private:
  void* obj_;
  bool (*call_)(void*, const T&, Sign);
};

template <class T>
bool for_each_sign_change(const Polynomial<T>& q, const T& lo, const T& hi, EmitRef<T> emit) {
  if (q.degree() <= 2) {
    const SignChanges<T> c = sign_changes_closed(q, lo, hi);
    for (int i = 0; i < c.size; ++i) {
      const auto& it = c.items[static_cast<std::size_t>(i)];
      if (emit(it.at, it.after)) return true;
    }
    return false;
  }
  using Tr = number::NumberTraits<T>;
  std::array<T, 6> x;
  std::array<T, 6> v;
  std::array<Sign, 6> sv;
  std::array<bool, 6> big;  // Horner overflows at x: value and bound from rev(q)(1/x)
  int count = 0;            // cut points known: x_0 .. x_{count-1}
  const auto add = [&](const T& at) {
    const auto ui = static_cast<std::size_t>(count++);
    x[ui] = at;
    KINETRI_ROOTS_COUNT();
    v[ui] = q(x[ui]);
    T bound = horner_error_bound(q, x[ui]);
    // The bound dominates every Horner intermediate at |t| <= |x|: when it is finite at
    // both ends of a piece, direct evaluation inside the piece cannot overflow either.
    big[ui] = (!Tr::is_finite(v[ui]) || !Tr::is_finite(bound)) && T(1) < Tr::abs(x[ui]);
    if (big[ui]) {
      v[ui] = reversed_value(q, x[ui]);
      bound = reversed_error_bound(q, x[ui]);
    }
    // A value inside the rounding error bound counts as 0: a touch (or a dip too shallow
    // for T to see) must not become a failure by noise.
    const bool certain = bound < Tr::abs(v[ui]);
    sv[ui] = certain ? number::sign_of(v[ui]) : Sign::zero;
  };
  const auto sgn = [&](int i) { return sv[static_cast<std::size_t>(i)]; };
  // Sign of q just inside piece i at its left and right ends (q monotone on the piece).
  const auto left = [&](int i) { return sgn(i) != Sign::zero ? sgn(i) : sgn(i + 1); };
  const auto right = [&](int i) { return sgn(i + 1) != Sign::zero ? sgn(i + 1) : sgn(i); };
  int next = 0;  // next step (cut point check at x_i, then piece [x_i, x_{i+1}])
  const auto steps = [&]() {
    for (; next + 1 < count; ++next) {
      const int i = next;
      const auto ui = static_cast<std::size_t>(i);
      // An interior cut point that is itself a root (a triple root, or an exact hit).
      if (i > 0 && sgn(i) == Sign::zero && to_int(right(i - 1)) * to_int(left(i)) < 0)
        if (emit(x[ui], left(i))) return true;
      if (to_int(left(i)) * to_int(right(i)) < 0) {
        // Scaled iteration when Horner overflows at an end (then v holds scaled values;
        // an end evaluated directly is rescaled).
        const bool scaled = big[ui] || big[ui + 1];
        const T va = scaled ? refine_value(q, x[ui], true) : v[ui];
        const T vb = scaled ? refine_value(q, x[ui + 1], true) : v[ui + 1];
        const T root = refine_root(q, x[ui], x[ui + 1], va, vb, scaled);
        if (emit(root, right(i))) {
          ++next;
          return true;
        }
      }
    }
    return false;
  };
  add(lo);
  auto on_critical = [&](const T& at, Sign) {
    add(at);
    return steps();
  };
  const bool stopped = for_each_sign_change(q.derivative(), lo, hi, EmitRef<T>(on_critical));
  if (stopped) return true;
  add(hi);
  return steps();
}

/// Points in the open interval (lo, hi) where q changes sign, increasing, with the sign
/// after each (for_each_sign_change). With first_only, stops after the first change (what
/// first_failure needs), skipping the refinement of later roots of the derivatives.
template <class T>
SignChanges<T> sign_changes(const Polynomial<T>& q, const T& lo, const T& hi, bool first_only = false) {
  SignChanges<T> out;
  auto collect = [&](const T& at, Sign after) {
    out.push(at, after);
    return first_only;
  };
  for_each_sign_change(q, lo, hi, EmitRef<T>(collect));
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
  Polynomial<T> q = detail::normalized(p);
  if (q.is_zero()) return std::nullopt;
  if (sign_after(q, t_now) == Sign::negative) return t_now;
  // A root exactly at t_now = 0 (the lowest coefficients exactly 0): divide it out. q(t) /
  // t^m has q's sign and roots for t > 0, and its values near 0 do not underflow where
  // q's do (fuzz finding 17: q = 2^-621 t - 0.56 t^2 + ..., failing at 2^-620, where q is
  // 1e-374 and double reads 0 at every cut point, so it saw no crossing and failed now).
  if (number::sign_of(t_now) == Sign::zero) q = detail::without_roots_at_zero(q);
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

/// The first failure of c after c turns positive, for a certificate that T's arithmetic
/// sees as <= 0 just after now although it is mathematically valid from now on (an edge
/// created by a flip at now; a disc touching a wall and leaving it). Read off one
/// enumeration of sign changes (re-solving from an approximate root could see that root
/// again), stopped at the failure: for_each_sign_change is lazy, so the changes up to the
/// stop are the ones (cut points, values, refinements) of the full list, and the later
/// roots of q and its derivatives are never refined.
template <class T>
std::optional<T> failure_after_turning_valid(const Polynomial<T>& c) {
  const Polynomial<T> q = detail::normalized(c);
  if (q.is_zero()) return std::nullopt;
  const T zero(0);
  const T hi = detail::root_bound(q);
  if (!(zero < hi)) return std::nullopt;
  // Valid from the start when c is zero at now and positive just after (a disc leaving a
  // wall it touches): then the first change to negative is the failure.
  bool valid = sign_after(q, zero) == Sign::positive;
  std::optional<T> failure;
  auto on_change = [&](const T& at, Sign after) {
    if (!valid) {
      valid = after == Sign::positive;
      return false;
    }
    if (after != Sign::negative) return false;
    failure = at;
    return true;
  };
  detail::for_each_sign_change(q, zero, hi, detail::EmitRef<T>(on_change));
  return failure;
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

// collision_time is not extern: a dozen operations, called about 15 times an event by the
// engine, which inlines it.
#define KINETRI_POLYNOMIAL_ROOTS_EXTERN(T)                                                 \
  extern template std::optional<T> first_failure<T>(const Polynomial<T>&, const T&,        \
                                                    const std::optional<T>&);
KINETRI_POLYNOMIAL_ROOTS_EXTERN(double)
KINETRI_POLYNOMIAL_ROOTS_EXTERN(long double)
KINETRI_POLYNOMIAL_ROOTS_EXTERN(number::Float128)
KINETRI_POLYNOMIAL_ROOTS_EXTERN(number::Mpfr)
#undef KINETRI_POLYNOMIAL_ROOTS_EXTERN

}  // namespace kinetri::polynomial
