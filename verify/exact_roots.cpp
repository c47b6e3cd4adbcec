// Exact roots by CGAL's Algebraic_kernel_d_1<Gmpz> (Descartes isolation, exact
// comparisons by refinement and gcd). First failure: p positive just after t_now, so the
// first odd-multiplicity root after t_now is where p turns negative.
#include "verify/exact_roots.hpp"

#include <CGAL/Algebraic_kernel_d_1.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Gmpz.h>

#include <mpfr.h>

#include <algorithm>
#include <stdexcept>

namespace kinetri::verify {

namespace {

using Kernel = CGAL::Algebraic_kernel_d_1<CGAL::Gmpz>;
using AlgebraicReal = Kernel::Algebraic_real_1;
using Bound = Kernel::Bound;
using CgalPolynomial = Kernel::Polynomial_1;

const Kernel& kernel() {
  static const Kernel k;
  return k;
}

Bound to_bound(const Rational& q) { return Bound(q.backend().data()); }
Rational to_rational_bound(const Bound& b) { return Rational(b.mpq()); }

int to_sign(CGAL::Comparison_result c) { return c == CGAL::SMALLER ? -1 : c == CGAL::LARGER ? 1 : 0; }

/// p with its denominators cleared: an integer polynomial with the same roots.
CgalPolynomial to_integer_polynomial(const polynomial::Polynomial<Rational>& p) {
  using Integer = boost::multiprecision::number<boost::multiprecision::gmp_int,
                                                boost::multiprecision::et_off>;
  Integer l = 1;
  for (int i = 0; i <= p.degree(); ++i) l = boost::multiprecision::lcm(l, Integer(denominator(p[i])));
  std::vector<CGAL::Gmpz> coeffs;
  for (int i = 0; i <= p.degree(); ++i) {
    const Integer c = Integer(numerator(p[i])) * (l / Integer(denominator(p[i])));
    coeffs.emplace_back(c.backend().data());
  }
  return CgalPolynomial(coeffs.begin(), coeffs.end());
}

ExactRoot make_root(const AlgebraicReal& a);

ExactRoot make_rational_root(const Rational& t) {
  return make_root(kernel().construct_algebraic_real_1_object()(to_bound(t)));
}

}  // namespace

struct ExactRoot::Impl {
  AlgebraicReal value;
};

namespace {
ExactRoot make_root(const AlgebraicReal& a) { return ExactRoot(std::make_shared<ExactRoot::Impl>(ExactRoot::Impl{a})); }
}  // namespace

ExactRoot::ExactRoot(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {
  const auto [lo, hi] = approximate(64);
  approx_ = ((lo + hi) / 2).convert_to<double>();
}

Rational ExactRoot::lower() const { return to_rational_bound(impl_->value.low()); }
Rational ExactRoot::upper() const { return to_rational_bound(impl_->value.high()); }

std::pair<Rational, Rational> ExactRoot::approximate(int bits) const {
  const auto [lo, hi] = kernel().approximate_relative_1_object()(impl_->value, bits);
  return {to_rational_bound(lo), to_rational_bound(hi)};
}

int compare(const ExactRoot& root, const Rational& t) {
  return to_sign(kernel().compare_1_object()(root.impl().value, to_bound(t)));
}
int compare(const ExactRoot& root, double t) { return compare(root, Rational(t)); }
int compare(const ExactRoot& a, const ExactRoot& b) {
  return to_sign(kernel().compare_1_object()(a.impl().value, b.impl().value));
}

ExactRoot exact_point(const Rational& t) { return make_rational_root(t); }

Sign exact_sign_at(const polynomial::Polynomial<Rational>& p, const ExactRoot& t) {
  if (p.is_zero()) return Sign::zero;
  if (p.degree() == 0) return number::sign_of(p[0]);
  const CGAL::Sign s = kernel().sign_at_1_object()(to_integer_polynomial(p), t.impl().value);
  return s == CGAL::NEGATIVE ? Sign::negative : s == CGAL::POSITIVE ? Sign::positive : Sign::zero;
}

Sign exact_sign_after(const polynomial::Polynomial<Rational>& p, const ExactRoot& t) {
  polynomial::Polynomial<Rational> q = p;
  while (!q.is_zero()) {
    const Sign s = exact_sign_at(q, t);
    if (s != Sign::zero) return s;
    q = q.derivative();
  }
  return Sign::zero;
}

std::vector<std::pair<ExactRoot, int>> exact_real_roots(const polynomial::Polynomial<Rational>& p) {
  if (p.is_zero()) throw std::invalid_argument("exact_real_roots: the zero polynomial");
  std::vector<std::pair<ExactRoot, int>> out;
  if (p.degree() == 0) return out;
  std::vector<std::pair<AlgebraicReal, int>> roots;
  kernel().solve_1_object()(to_integer_polynomial(p), std::back_inserter(roots));
  std::sort(roots.begin(), roots.end(), [](const auto& a, const auto& b) {
    return kernel().compare_1_object()(a.first, b.first) == CGAL::SMALLER;
  });
  for (const auto& [r, m] : roots) out.emplace_back(make_root(r), m);
  return out;
}

std::optional<ExactRoot> exact_first_failure(const polynomial::Polynomial<Rational>& p,
                                             const Rational& t_now,
                                             const std::optional<Rational>& horizon) {
  if (horizon && !(t_now < *horizon)) return std::nullopt;
  if (p.is_zero()) return std::nullopt;
  if (polynomial::sign_after(p, t_now) == Sign::negative) return make_rational_root(t_now);
  for (const auto& [root, multiplicity] : exact_real_roots(p)) {
    if (compare(root, t_now) <= 0) continue;
    if (horizon && compare(root, *horizon) >= 0) return std::nullopt;
    // Positive just after t_now; even roots keep the sign, the first odd one flips it.
    if (multiplicity % 2 == 1) return root;
  }
  return std::nullopt;
}

std::optional<ExactRoot> exact_collision_time(const Rational& dx, const Rational& dy,
                                              const Rational& dvx, const Rational& dvy,
                                              const Rational& sigma) {
  const Rational b = dx * dvx + dy * dvy;
  if (b >= 0) return std::nullopt;
  const Rational c = dx * dx + dy * dy - sigma * sigma;
  if (c <= 0) return make_rational_root(Rational(0));
  const Rational a = dvx * dvx + dvy * dvy;
  if (b * b - a * c < 0) return std::nullopt;
  // a > 0 (b < 0 needs dv != 0) and both roots are positive (product c/a > 0, sum -2b/a > 0).
  const auto roots = exact_real_roots(polynomial::Polynomial<Rational>{c, 2 * b, a});
  return roots.front().first;
}

Rational to_rational(double x) {
  if (!std::isfinite(x)) throw std::invalid_argument("to_rational: not finite");
  return Rational(x);
}

namespace {
/// Sums of doubles peeled off the top: exact for types whose values are sums of at most
/// three doubles (long double: 64 bits, float128: 113 bits) inside double's range.
template <class T>
Rational peel_doubles(T x) {
  Rational r = 0;
  for (int i = 0; i < 4 && x != 0; ++i) {
    const double d = static_cast<double>(x);
    if (!std::isfinite(d)) throw std::invalid_argument("to_rational: outside double's range");
    r += Rational(d);
    x -= T(d);
  }
  if (x != 0) throw std::invalid_argument("to_rational: not a sum of doubles (subnormal range)");
  return r;
}
}  // namespace

Rational to_rational(long double x) { return peel_doubles(x); }
Rational to_rational(const number::Float128& x) { return peel_doubles(x); }

Rational to_rational(const number::Mpfr& x) {
  if (!boost::multiprecision::isfinite(x)) throw std::invalid_argument("to_rational: not finite");
  Rational r;
  mpfr_get_q(r.backend().data(), x.backend().data());
  return r;
}

}  // namespace kinetri::verify
