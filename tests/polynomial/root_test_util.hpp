// Helpers shared by the polynomial tests: exact polynomials from prescribed roots,
// rounding of rational coefficients into a floating T, and the exact comparison of a
// floating answer with the exact oracle's root.
#pragma once

#include <mpfr.h>

#include <vector>

#include "kinetri/polynomial/polynomial.hpp"
#include "verify/exact_roots.hpp"

namespace kinetri::polynomial::test {

using number::Mpfr;
using number::Rational;

/// lead * prod (t - r_i), exactly.
inline Polynomial<Rational> from_roots(const Rational& lead, const std::vector<Rational>& roots) {
  Polynomial<Rational> p = Polynomial<Rational>::constant(lead);
  for (const Rational& r : roots) p = p * Polynomial<Rational>::linear(-r, Rational(1));
  return p;
}

template <class T>
T round_to(const Rational& q);
template <>
inline double round_to<double>(const Rational& q) {
  return q.convert_to<double>();
}
template <>
inline Mpfr round_to<Mpfr>(const Rational& q) {
  Mpfr m;
  mpfr_set_q(m.backend().data(), q.backend().data(), MPFR_RNDN);
  return m;
}

/// Each coefficient of p rounded to nearest in T (the floating polynomial under test).
template <class T>
Polynomial<T> round_poly(const Polynomial<Rational>& p) {
  Polynomial<T> r;
  for (int i = 0; i <= p.degree(); ++i) r.set(i, round_to<T>(p[i]));
  return r;
}

/// |t - root| / scale, as a double, computed from a tight rational enclosure of root.
template <class T>
double relative_error(const T& t, const verify::ExactRoot& root, const Rational& scale) {
  const auto [lo, hi] = root.approximate(400);
  const Rational mid = (lo + hi) / 2;
  Rational diff = verify::to_rational(t) - mid;
  if (diff < 0) diff = -diff;
  return Rational(diff / scale).convert_to<double>();
}

}  // namespace kinetri::polynomial::test
