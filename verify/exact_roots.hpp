// Exact roots of certificate polynomials with rational coefficients, by CGAL's
// Algebraic_kernel_d_1 over Gmpz (denominators cleared): the oracle for
// polynomial::first_failure and collision_time. Same semantics as the floating versions,
// decided exactly. CGAL headers stay in the .cpp: this file is cheap to include.
#pragma once

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "kinetri/number/number_traits.hpp"
#include "kinetri/polynomial/polynomial.hpp"

namespace kinetri::verify {

using number::Rational;

/// A real algebraic number: the unique root of a square-free integer polynomial inside
/// [lower, upper] (lower == upper when it is rational and known as such).
class ExactRoot {
 public:
  struct Impl;  // CGAL's Algebraic_real_1, hidden from this header
  explicit ExactRoot(std::shared_ptr<Impl> impl);

  /// The current isolating interval; refine() shrinks it.
  Rational lower() const;
  Rational upper() const;
  /// A double within about one ulp of the root (from a 64-bit relative refinement).
  double approx() const { return approx_; }
  /// An interval [lo, hi] containing the root with (hi - lo) <= 2^-bits min(|lo|, |hi|)
  /// (the point [0, 0] for the root 0).
  std::pair<Rational, Rational> approximate(int bits) const;
  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<Impl> impl_;
  double approx_;
};

/// Sign of (root - t), exactly: -1, 0 or +1.
int compare(const ExactRoot& root, const Rational& t);
int compare(const ExactRoot& root, double t);
/// Sign of (a - b), exactly.
int compare(const ExactRoot& a, const ExactRoot& b);

/// The exact counterpart of polynomial::first_failure: the smallest t in [t_now, horizon)
/// with p < 0 just after t, or nullopt; t_now when p is negative just after t_now; touches
/// (even multiplicity) are no failure; the zero polynomial never fails.
std::optional<ExactRoot> exact_first_failure(const polynomial::Polynomial<Rational>& p,
                                             const Rational& t_now,
                                             const std::optional<Rational>& horizon);

/// The rational t as an algebraic number (to start a semantics at a time that may be
/// either).
ExactRoot exact_point(const Rational& t);
/// Sign of p at t, and just after t (the sign of the first nonzero derivative), exactly.
Sign exact_sign_at(const polynomial::Polynomial<Rational>& p, const ExactRoot& t);
Sign exact_sign_after(const polynomial::Polynomial<Rational>& p, const ExactRoot& t);

/// All distinct real roots of p (not the zero polynomial), increasing, with multiplicity.
std::vector<std::pair<ExactRoot, int>> exact_real_roots(const polynomial::Polynomial<Rational>& p);

/// The exact counterpart of polynomial::collision_time: nullopt when receding
/// (dx.dv >= 0) or missing (discriminant < 0); 0 when approaching and already in contact
/// or overlapping; else the smaller root of |dx + dv t|^2 - sigma^2.
std::optional<ExactRoot> exact_collision_time(const Rational& dx, const Rational& dy,
                                              const Rational& dvx, const Rational& dvy,
                                              const Rational& sigma);

/// Exact conversions of the floating types to Rational (every finite value is rational).
Rational to_rational(double x);
Rational to_rational(long double x);
Rational to_rational(const number::Float128& x);
Rational to_rational(const number::Mpfr& x);

template <class T>
polynomial::Polynomial<Rational> to_rational(const polynomial::Polynomial<T>& p) {
  polynomial::Polynomial<Rational> r;
  for (int i = 0; i <= p.degree(); ++i) r.set(i, to_rational(p[i]));
  return r;
}

}  // namespace kinetri::verify
