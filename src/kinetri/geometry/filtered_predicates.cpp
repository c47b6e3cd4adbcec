// The filtered predicates: the inline semi-static filters of predicates.hpp first, then
// an exact evaluation on GMP rationals when the filter cannot decide. The bounds and
// their derivation: docs/predicates.md.
#include "kinetri/geometry/filtered_predicates.hpp"

#include <cassert>
#include <cmath>

namespace kinetri::geometry {

using number::Rational;

FilterStats& filter_stats() {
  thread_local FilterStats stats;
  return stats;
}

namespace {

/// The sign of a decided value: decided implies |value| > bound >= 0 (no zero, no NaN), so
/// the sign bit is the sign; read without a branch on it (random signs mispredict).
Sign sign_of_decided(double d) { return std::signbit(d) ? Sign::negative : Sign::positive; }

Disc<Rational> to_rational(const Disc<double>& d) {
  return {Rational(d.x), Rational(d.y), Rational(d.r)};
}

[[maybe_unused]] bool finite(const Disc<double>& d) {
  return std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.r);
}

}  // namespace

Sign orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy) {
  return orient2d<Rational>(Rational(ax), Rational(ay), Rational(bx), Rational(by), Rational(cx),
                            Rational(cy));
}

Sign power_test_exact(const Disc<double>& p, const Disc<double>& q, const Disc<double>& r,
                      const Disc<double>& s) {
  return power_test(to_rational(p), to_rational(q), to_rational(r), to_rational(s));
}

Sign orient2d_filtered(double ax, double ay, double bx, double by, double cx, double cy) {
  assert(std::isfinite(ax) && std::isfinite(ay) && std::isfinite(bx) && std::isfinite(by) &&
         std::isfinite(cx) && std::isfinite(cy));
  FilterStats& stats = filter_stats();
  ++stats.orient_calls;
  const SemiStatic f = orient2d_semi_static(ax, ay, bx, by, cx, cy);
  if (f.decided) [[likely]]
    return sign_of_decided(f.value);
  ++stats.orient_exact;
  return orient2d_exact(ax, ay, bx, by, cx, cy);
}

Sign power_test_filtered(const Disc<double>& p, const Disc<double>& q, const Disc<double>& r,
                         const Disc<double>& s) {
  assert(finite(p) && finite(q) && finite(r) && finite(s));
  FilterStats& stats = filter_stats();
  ++stats.power_calls;
  const SemiStatic f = power_test_semi_static(p, q, r, s);
  if (f.decided) [[likely]]
    return sign_of_decided(f.value);
  ++stats.power_exact;
  return power_test_exact(p, q, r, s);
}

Sign power_test_collinear_filtered(const Disc<double>& p, const Disc<double>& q,
                                   const Disc<double>& t) {
  return power_test_collinear(to_rational(p), to_rational(q), to_rational(t));
}

}  // namespace kinetri::geometry
