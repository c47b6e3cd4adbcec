#include "kinetri/number/number_traits.hpp"

#include <cassert>
#include <cmath>
#include <mpfr.h>

namespace kinetri::number {

Rational exact_rational(double x) { return Rational(x); }

// A long double (64-bit significand) is the exact sum of two doubles: its rounding to
// double, and the remainder, which has at most 11 significant bits left.
Rational exact_rational(long double x) {
  assert(std::isfinite(x));
  const double hi = static_cast<double>(x);
  const double lo = static_cast<double>(x - static_cast<long double>(hi));
  return Rational(hi) + Rational(lo);
}

// A float128 (113-bit significand) is the exact sum of three doubles.
Rational exact_rational(const Float128& x) {
  assert(boost::multiprecision::isfinite(x));
  Rational sum(0);
  Float128 rest = x;
  for (int i = 0; i < 3; ++i) {
    const double part = rest.convert_to<double>();
    sum += Rational(part);
    rest -= Float128(part);
  }
  assert(rest == 0);
  return sum;
}

Rational exact_rational(const Mpfr& x) {
  Rational q;
  mpfr_get_q(q.backend().data(), x.backend().data());
  return q;
}

}  // namespace kinetri::number
