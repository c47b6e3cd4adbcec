// Exact dyadic arithmetic for the verifier: CGAL::Mpzf (an integer times a power of two;
// +, -, * exact, no division). Every value the engine holds is a binary float (double,
// long double, float128, mpfr), hence dyadic, and so are the positions on its exact
// trajectories and every certificate coefficient built from them: all of the shadow
// checks run exactly in Mpzf, about ten times faster than GMP rationals (no gcd).
// Rationals (and CGAL's algebraic kernel) are used only where a root must be isolated.
//
// NumberTraits<Mpzf> makes the generic certificate builders (polynomial/certificates.hpp)
// and Polynomial<T> usable with it: sign only, the rest of the traits is not needed.
#pragma once

#include <CGAL/Mpzf.h>

#include <cmath>
#include <stdexcept>
#include <type_traits>

#include <mpfr.h>

#include "kinetri/number/number_traits.hpp"
#include "kinetri/polynomial/polynomial.hpp"

namespace kinetri::number {
template <>
struct NumberTraits<CGAL::Mpzf> {
  static std::string name() { return "dyadic"; }
  static constexpr bool is_exact = true;
  static constexpr bool is_interval = false;
  static constexpr bool has_sqrt = false;
  static Sign sign(const CGAL::Mpzf& x) {
    const int s = x.sign();
    return s > 0 ? Sign::positive : s < 0 ? Sign::negative : Sign::zero;
  }
  static int compare(const CGAL::Mpzf& a, const CGAL::Mpzf& b) { return a < b ? -1 : (b < a ? 1 : 0); }
  static double to_double(const CGAL::Mpzf& x) { return x.to_double(); }
};
}  // namespace kinetri::number

namespace kinetri::verify {

using Dyadic = CGAL::Mpzf;
using DyPoly = polynomial::Polynomial<Dyadic>;

/// 2^e exactly.
inline Dyadic pow2(int e) {
  Dyadic r(1.0);
  while (e > 1000) {
    r = r * Dyadic(std::ldexp(1.0, 1000));
    e -= 1000;
  }
  while (e < -1000) {
    r = r * Dyadic(std::ldexp(1.0, -1000));
    e += 1000;
  }
  return r * Dyadic(std::ldexp(1.0, e));
}

/// The exact value of a binary floating-point number (throws for inf / NaN).
inline Dyadic to_dyadic(double x) {
  if (!std::isfinite(x)) throw std::invalid_argument("to_dyadic: not finite");
  return Dyadic(x);
}
inline Dyadic to_dyadic(long double x) {
  // 64 significant bits: the double nearest x plus a remainder of at most 11 bits, both
  // exact (the remainder of rounding to nearest is representable in long double).
  if (!std::isfinite(x)) throw std::invalid_argument("to_dyadic: not finite");
  const double hi = static_cast<double>(x);
  const double lo = static_cast<double>(x - static_cast<long double>(hi));
  return Dyadic(hi) + Dyadic(lo);
}
inline Dyadic to_dyadic(const number::Float128& x) {
  if (!boost::multiprecision::isfinite(x)) throw std::invalid_argument("to_dyadic: not finite");
  Dyadic sum(0.0);
  number::Float128 rest = x;
  for (int i = 0; i < 4 && rest != 0; ++i) {
    const double part = rest.convert_to<double>();
    sum = sum + Dyadic(part);
    rest -= number::Float128(part);
  }
  if (rest != 0) throw std::invalid_argument("to_dyadic: float128 below double's range");
  return sum;
}
inline Dyadic to_dyadic(const number::Mpfr& x) {
  if (!boost::multiprecision::isfinite(x)) throw std::invalid_argument("to_dyadic: not finite");
  if (x == 0) return Dyadic(0.0);
  CGAL::Gmpz m;
  const mpfr_exp_t e = mpfr_get_z_2exp(m.mpz(), x.backend().data());
  // Mpzf's constructor from an integer takes its magnitude only: the sign goes apart.
  const bool negative = mpz_sgn(m.mpz()) < 0;
  if (negative) mpz_neg(m.mpz(), m.mpz());
  const Dyadic mag = Dyadic(m) * pow2(static_cast<int>(e));
  return negative ? Dyadic(-mag) : mag;
}

/// Any other exact-binary number type (through its exact rational value): the path a new
/// number type takes until it gets a faster overload.
template <class T>
Dyadic to_dyadic(const T& x) {
  const number::Rational q = number::NumberTraits<T>::to_rational(x);
  CGAL::Gmpz num, den;
  mpz_set(num.mpz(), mpq_numref(q.backend().data()));
  mpz_set(den.mpz(), mpq_denref(q.backend().data()));
  const std::size_t k = mpz_scan1(den.mpz(), 0);
  if (mpz_sizeinbase(den.mpz(), 2) != k + 1) throw std::invalid_argument("to_dyadic: not a binary fraction");
  const bool negative = mpz_sgn(num.mpz()) < 0;
  if (negative) mpz_neg(num.mpz(), num.mpz());
  const Dyadic mag = Dyadic(num) * pow2(-static_cast<int>(k));
  return negative ? Dyadic(-mag) : mag;
}

/// Exact conversion to a GMP rational.
inline number::Rational to_rational(const Dyadic& x) {
  number::Rational r;
  x.export_to_mpq_t(r.backend().data());
  return r;
}

/// Doubles lo <= x <= hi (at most an ulp or so apart).
inline std::pair<double, double> enclose(const Dyadic& x) { return x.to_interval(); }

/// Binary precision of T's significand.
template <class T>
int precision_bits() {
  if constexpr (requires { number::NumberTraits<T>::digits(); })
    return static_cast<int>(number::NumberTraits<T>::digits());
  else
    return number::NumberTraits<T>::digits;
}

/// An exact step of about k units in the last place of the T value x: k 2^(e - p) where
/// |x| is in [2^(e-1), 2^e) and p is T's precision; for x = 0 the step is taken at
/// `scale` instead.
template <class T>
Dyadic ulps(const T& x, int k, double scale) {
  // The exponent of the nearest double: x's own, or one off at a binade edge (the step
  // is then half or twice an ulp, a bracket step all the same).
  const double d = number::NumberTraits<T>::to_double(x);
  int e = 0;
  (void)std::frexp(d == 0 || !std::isfinite(d) ? (scale == 0 ? 1.0 : scale) : d, &e);
  return Dyadic(static_cast<double>(k)) * pow2(e - precision_bits<T>());
}

inline Sign sign_of(const Dyadic& x) { return number::NumberTraits<Dyadic>::sign(x); }

/// p(s) exactly (Horner).
inline Dyadic evaluate(const DyPoly& p, const Dyadic& s) { return p(s); }

/// p(a + x) as a polynomial in x (Taylor shift), exact.
DyPoly taylor_shift(const DyPoly& p, const Dyadic& a);

/// Sign variations of the coefficients of (1+x)^n p((a + b x) / (1 + x)), n = deg p: an
/// upper bound on the number of roots of p in the open interval (a, b), of the same
/// parity; 0 proves there is none, 1 that there is exactly one (Descartes' rule of signs
/// with the Moebius map of (0, inf) onto (a, b)). a < b.
int descartes_variations(const DyPoly& p, const Dyadic& a, const Dyadic& b);
/// The same for (a, inf): variations of the coefficients of p(a + x).
int descartes_variations_from(const DyPoly& p, const Dyadic& a);

/// Sign of p just after (before) s: the first nonzero derivative at s (as sign_after).
Sign sign_after_at(const DyPoly& p, const Dyadic& s);

/// The polynomial p(t - t0) in the absolute time t, in rationals (for the algebraic kernel).
polynomial::Polynomial<number::Rational> to_absolute_time(const DyPoly& p, const Dyadic& t0);

}  // namespace kinetri::verify
