#include "kinetri/geometry/filtered_predicates.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace kinetri::geometry {

using number::Rational;

FilterStats& filter_stats() {
  thread_local FilterStats stats;
  return stats;
}

namespace {

Sign sign_of_double(double d) { return d > 0 ? Sign::positive : d < 0 ? Sign::negative : Sign::zero; }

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
  // Shewchuk's orient2d stage A, relative to c: error <= (3 + 16u) u (|l| + |r|), plus an
  // absolute 2^-1072 for underflow in the two products.
  const double left = (ax - cx) * (by - cy);
  const double right = (ay - cy) * (bx - cx);
  const double det = left - right;
  constexpr double kBound = (3.0 + 16.0 * 0x1p-53) * 0x1p-53;
  const double eps = kBound * (std::fabs(left) + std::fabs(right)) + 0x1p-1072;
  if (std::isfinite(eps) && (det > eps || -det > eps)) return sign_of_double(det);
  ++stats.orient_exact;
  return orient2d_exact(ax, ay, bx, by, cx, cy);
}

Sign power_test_filtered(const Disc<double>& p, const Disc<double>& q, const Disc<double>& r,
                         const Disc<double>& s) {
  assert(finite(p) && finite(q) && finite(r) && finite(s));
  FilterStats& stats = filter_stats();
  ++stats.power_calls;
  // The same evaluation order as power_determinant<double>, so that the bound below
  // (docs/predicates.md) applies to exactly these operations.
  const double ax = p.x - s.x, ay = p.y - s.y;
  const double bx = q.x - s.x, by = q.y - s.y;
  const double cx = r.x - s.x, cy = r.y - s.y;
  const double aw = (p.r - s.r) * (p.r + s.r);
  const double bw = (q.r - s.r) * (q.r + s.r);
  const double cw = (r.r - s.r) * (r.r + s.r);
  const double ax2 = ax * ax + ay * ay, bx2 = bx * bx + by * by, cx2 = cx * cx + cy * cy;
  const double az = ax2 - aw, bz = bx2 - bw, cz = cx2 - cw;
  const double det = ax * (by * cz - cy * bz) - bx * (ay * cz - cy * az) + cx * (ay * bz - by * az);

  // |det - exact| <= 6 gamma_12 * alpha * beta * chat (+ underflow term), where alpha,
  // beta bound the relative x and y coordinates and chat bounds x^2 + y^2 + |w|.
  const double alpha = std::max({std::fabs(ax), std::fabs(bx), std::fabs(cx)});
  const double beta = std::max({std::fabs(ay), std::fabs(by), std::fabs(cy)});
  const double chat = std::max({ax2 + std::fabs(aw), bx2 + std::fabs(bw), cx2 + std::fabs(cw)});
  const double bc = beta * chat;
  const double abc = alpha * bc;
  // Overflow guard: with bc and abc below 2^1000 no intermediate above can overflow.
  if (bc <= 0x1p1000 && abc <= 0x1p1000) {
    constexpr double kBound = 8.0e-15;  // > 72 u (1 + 64 u): see docs/predicates.md
    const double eps = kBound * abc + 0x1p-1068 * (1.0 + alpha) * (1.0 + beta);
    if (det > eps || -det > eps) return sign_of_double(det);
  }
  ++stats.power_exact;
  return power_test_exact(p, q, r, s);
}

Sign power_test_collinear_filtered(const Disc<double>& p, const Disc<double>& q,
                                   const Disc<double>& t) {
  return power_test_collinear(to_rational(p), to_rational(q), to_rational(t));
}

}  // namespace kinetri::geometry
