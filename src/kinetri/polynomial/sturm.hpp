// Exact real roots of certificate polynomials with rational coefficients (degree <= 4) by
// Sturm sequences over GMP rationals: the exact fallback of certified mode
// (docs/certified.md). kinetri_core must not depend on CGAL, so this is a small
// self-contained algebraic toolkit: square-free parts, Sturm counts, isolation by
// bisection, and exact comparison of two algebraic numbers (refinement, and a gcd for
// equality). The CGAL oracle in verify/exact_roots.hpp has the same semantics; the tests
// compare the two.
#pragma once

#include <optional>
#include <utility>

#include "kinetri/number/number_traits.hpp"
#include "kinetri/polynomial/polynomial.hpp"

namespace kinetri::polynomial {

using RationalPolynomial = Polynomial<number::Rational>;

/// A real algebraic number: a rational point, or the unique root of the square-free
/// polynomial `s` in the open interval (lo, hi), where s(lo) and s(hi) are nonzero with
/// opposite signs.
struct ExactTime {
  bool is_point = true;
  number::Rational lo, hi;  // a point: lo == hi == the value
  RationalPolynomial s;     // a root: square-free, sign change over (lo, hi)

  static ExactTime point(const number::Rational& q) {
    ExactTime t;
    t.lo = q;
    t.hi = q;
    return t;
  }
};

/// Quotient and remainder of a by b (b not the zero polynomial).
std::pair<RationalPolynomial, RationalPolynomial> divide(const RationalPolynomial& a, const RationalPolynomial& b);
/// Monic greatest common divisor (the zero polynomial when both are zero).
RationalPolynomial gcd(RationalPolynomial a, RationalPolynomial b);
/// p divided by gcd(p, p'): the same distinct roots, each simple.
RationalPolynomial square_free(const RationalPolynomial& p);

/// The first real point t >= t0 where p turns negative (p < 0 just after t), with the
/// semantics of polynomial::first_failure decided exactly: t0 itself when p < 0 just
/// after t0; otherwise the first odd-multiplicity root after t0; nullopt if none (and
/// for the zero polynomial). With `after_turning_valid` and p < 0 just after t0, the
/// first turn to negative after p has first turned positive (the second odd root after
/// t0): the semantics of failure_after_turning_valid for an edge created by a flip.
std::optional<ExactTime> exact_failure(const RationalPolynomial& p, const number::Rational& t0,
                                       bool after_turning_valid);

/// The same decided from an algebraic time: the first t >= origin at which p turns
/// negative, with p's sign just after `origin` deciding "fails now" (`origin` is refined).
std::optional<ExactTime> exact_failure_after(const RationalPolynomial& p, ExactTime& origin, bool after_turning_valid);

/// Sign of q at the algebraic time t, and just after it (t is refined until q has no other
/// root in its interval).
Sign exact_sign_at(const RationalPolynomial& q, ExactTime& t);
Sign exact_sign_after(const RationalPolynomial& q, ExactTime& t);

/// t + offset.
ExactTime shifted(const ExactTime& t, const number::Rational& offset);

/// The odd-multiplicity roots of p in (t0, +infinity), increasing, at most `count` of them.
/// p must not be the zero polynomial.
int odd_roots_after(const RationalPolynomial& p, const number::Rational& t0, int count, ExactTime* out);

/// Sign of (a - b), exactly. Refines the intervals of a and b (they stay valid).
int compare(ExactTime& a, ExactTime& b);
/// Sign of (a - q), exactly.
int compare(const ExactTime& a, const number::Rational& q);

/// Shrinks the interval of a root by bisection until its width is at most `width`
/// (or it becomes a point).
void refine(ExactTime& t, const number::Rational& width);

/// Doubles lo <= offset + t <= hi, lo the largest such double and hi the smallest when
/// t is a point; for a root, the enclosure of the current interval (refine first for a
/// tight one). Saturates to +-max double far outside the double range.
std::pair<double, double> enclose(const ExactTime& t, const number::Rational& offset);

/// The largest double <= q and the smallest double >= q.
double round_down(const number::Rational& q);
double round_up(const number::Rational& q);

}  // namespace kinetri::polynomial
