// ExactGeometry: the triangulation Geometry over discs with rational coordinates, every
// sign exact. The engine converts its current positions (whatever its number type) to
// rationals exactly and checks its triangulation against this: an observer, never used
// to drive the simulation.
//
// Filter. At construction each coordinate and radius q gets an enclosure [lo, hi] of
// doubles with lo <= q <= hi, verified by exact rational comparison (enclose). Each
// predicate is first evaluated in interval arithmetic on these enclosures, every
// operation rounded outward with std::nextafter; if the resulting interval excludes 0,
// its sign is returned, otherwise the rational predicate decides. Why the returned sign
// is the exact sign (docs/exact-checks.md has the full argument):
//  * inclusion: for +, -, * of doubles under round-to-nearest (the default mode, never
//    changed in kinetri) with a finite result f, the exact value lies strictly between
//    nextafter(f, -inf) and nextafter(f, +inf): were it at or beyond either neighbour,
//    that neighbour would be at least as near, and a tie at a double means the value is
//    that double, so f would be it. This holds in the subnormal range too (uniform
//    spacing), so underflow needs no extra term; interval +, -, * built on it contain
//    every value obtainable from points of their operands (endpoint formulas, min/max of
//    the four endpoint products for *), so by induction the final interval contains the
//    exact determinant of the rational inputs;
//  * no overflow or NaN: only discs whose enclosures lie within [-2^100, 2^100] are
//    filtered (others always take the rational path), which bounds every intermediate of
//    the degree-4 power determinant by 2^420 << DBL_MAX;
//  * an interval never excludes 0 when the exact value is 0, so every Sign::zero comes
//    from the rational predicate, and a nonzero interval sign is the exact sign.
// The interval expressions are the same algebra as geometry::orient2d, power_determinant
// and power_test_collinear, so they enclose exactly the values those compute.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "kinetri/geometry/predicates.hpp"
#include "kinetri/triangulation/tds.hpp"

namespace kinetri::kinetic {

/// This thread's ExactGeometry counters: calls per predicate and how many the interval
/// filter could not decide (answered by the rational predicate).
struct ExactGeometryStats {
  std::uint64_t orient_calls = 0, orient_exact = 0;
  std::uint64_t power_calls = 0, power_exact = 0;
  std::uint64_t collinear_calls = 0, collinear_exact = 0;
  std::uint64_t less_calls = 0, less_exact = 0;
};
ExactGeometryStats& exact_geometry_stats();

class ExactGeometry {
 public:
  using R = number::Rational;
  /// A closed interval of doubles.
  struct Interval {
    double lo, hi;
  };

  explicit ExactGeometry(std::vector<geometry::Disc<R>> discs);

  std::size_t size() const { return d_.size(); }
  const geometry::Disc<R>& disc(triangulation::VertexId v) const { return d_[v]; }
  /// The rational's convert_to<double>() (as before the filter), computed once.
  double x(triangulation::VertexId v) const { return f_[v].mx; }
  double y(triangulation::VertexId v) const { return f_[v].my; }
  bool less_xy(triangulation::VertexId a, triangulation::VertexId b) const;
  Sign orient(triangulation::VertexId a, triangulation::VertexId b, triangulation::VertexId c) const;
  Sign power(triangulation::VertexId p, triangulation::VertexId q, triangulation::VertexId r,
             triangulation::VertexId s) const;
  Sign power_collinear(triangulation::VertexId p, triangulation::VertexId q,
                       triangulation::VertexId t) const;

  /// An enclosure [lo, hi] of q by doubles (at most two ulps wide; a point when q is a
  /// double), verified exactly; empty when q is outside [-2^100, 2^100], the filtered range.
  static std::optional<Interval> enclose(const R& q);

 private:
  struct Filtered {
    Interval x, y, r;
    double mx, my;  // convert_to<double>() of x and y
    bool ok;        // all three enclosed (within the filtered range)
  };
  std::vector<geometry::Disc<R>> d_;
  std::vector<Filtered> f_;
};

}  // namespace kinetri::kinetic
