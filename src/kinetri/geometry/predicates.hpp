// The two predicates of a regular (weighted Delaunay) triangulation, written once and
// generic on the number type T: orient2d and the power test. For an exact T they are
// exact; for a floating T they are the plain, unfiltered evaluation. Filtered double
// versions with an exact fallback live in filtered_predicates.hpp.
//
// The power test lifts each disc to (x, y, x^2 + y^2 - r^2) *inside* the predicate, in
// coordinates relative to the fourth disc, so that an exact T never sees a pre-rounded
// height. Seed paper formula (1), with its sign typo corrected (see DESIGN.md). The
// semi-static error bounds for double (orient2d_semi_static, power_test_semi_static) sit
// at the end, inline, so that callers can keep the fast path free of a call.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "kinetri/number/number_traits.hpp"

namespace kinetri::geometry {

/// A disc as the predicates see it: centre and radius; its weight is r^2.
template <class T>
struct Disc {
  T x, y, r;
};

/// Sign of the area of triangle (a, b, c): positive when counterclockwise.
template <class T>
Sign orient2d(const T& ax, const T& ay, const T& bx, const T& by, const T& cx, const T& cy) {
  const T det = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  return number::sign_of(det);
}

template <class T>
Sign orient2d(const Disc<T>& a, const Disc<T>& b, const Disc<T>& c) {
  return orient2d(a.x, a.y, b.x, b.y, c.x, c.y);
}

/// The power-test determinant: det of the 4x4 matrix with rows (x, y, x^2 + y^2 - r^2, 1)
/// for p, q, r, s, computed as the 3x3 determinant relative to s. For p, q, r
/// counterclockwise it is positive iff s lies strictly inside the power circle of p, q, r
/// (s is in conflict with the triangle: the edge between them is illegal), zero iff the
/// four discs are co-power-circular, negative iff s is outside.
template <class T>
T power_determinant(const Disc<T>& p, const Disc<T>& q, const Disc<T>& r, const Disc<T>& s) {
  const T ax = p.x - s.x, ay = p.y - s.y;
  const T bx = q.x - s.x, by = q.y - s.y;
  const T cx = r.x - s.x, cy = r.y - s.y;
  // Relative weights as a product of a difference and a sum: exact for exact T, and one
  // rounding fewer than r*r - s*s for floating T.
  const T aw = (p.r - s.r) * (p.r + s.r);
  const T bw = (q.r - s.r) * (q.r + s.r);
  const T cw = (r.r - s.r) * (r.r + s.r);
  const T az = ax * ax + ay * ay - aw;
  const T bz = bx * bx + by * by - bw;
  const T cz = cx * cx + cy * cy - cw;
  return ax * (by * cz - cy * bz) - bx * (ay * cz - cy * az) + cx * (ay * bz - by * az);
}

template <class T>
Sign power_test(const Disc<T>& p, const Disc<T>& q, const Disc<T>& r, const Disc<T>& s) {
  return number::sign_of(power_determinant(p, q, r, s));
}

/// The power test degenerated to three discs on a line (CGAL's
/// power_side_of_oriented_power_circle for collinear p, q, t): the sign of
/// pow(t, circle of p and q) compared along the line. Positive iff t is in conflict with
/// the segment pq. Used by constructions when p, q and t are collinear.
template <class T>
Sign power_test_collinear(const Disc<T>& p, const Disc<T>& q, const Disc<T>& t) {
  // Project on the axis where p and q differ, as CGAL does.
  const bool use_x = p.x != q.x;
  const T pa = use_x ? p.x : p.y, qa = use_x ? q.x : q.y, ta = use_x ? t.x : t.y;
  const T dpx = p.x - t.x, dpy = p.y - t.y, dqx = q.x - t.x, dqy = q.y - t.y;
  const T dpz = dpx * dpx + dpy * dpy - (p.r - t.r) * (p.r + t.r);
  const T dqz = dqx * dqx + dqy * dqy - (q.r - t.r) * (q.r + t.r);
  // Sign of (pa - ta) * dqz - (qa - ta) * dpz, oriented by the order of p and q.
  const T det = (pa - ta) * dqz - (qa - ta) * dpz;
  const Sign order = number::sign_of(T(qa - pa));
  return -(number::sign_of(det) * order);
}

/// A double evaluation with a certified bound on its error: |value - exact| <= bound
/// whenever bound is finite (docs/predicates.md derives it). `decided` means |value| >
/// bound, so sign(value) is the exact sign. Inputs outside the range where the bound is
/// proved (overflow possible, or magnitudes small enough for underflow to matter) get
/// bound = +inf and are never decided.
struct SemiStatic {
  double value;
  double bound;
  bool decided;
};

/// orient2d relative to c: (a - c) x (b - c), with Shewchuk's stage-A bound
/// (3u + 16u^2)(|l| + |r|). Instead of an additive underflow term (a subnormal constant:
/// slow on x86, and one more rounding than 16u^2 pays for), |l| + |r| >= 2^-900 is
/// required, which makes underflow errors smaller than the bound's spare u^2 (|l| + |r|).
inline SemiStatic orient2d_semi_static(double ax, double ay, double bx, double by, double cx,
                                       double cy) {
  const double left = (ax - cx) * (by - cy);
  const double right = (ay - cy) * (bx - cx);
  const double det = left - right;
  const double sum = std::fabs(left) + std::fabs(right);
  // An overflowed product makes sum infinite; NaN fails both comparisons.
  if (!(sum >= 0x1p-900 && sum <= std::numeric_limits<double>::max())) [[unlikely]]
    return {det, std::numeric_limits<double>::infinity(), false};
  constexpr double kRelative = (3.0 + 16.0 * 0x1p-53) * 0x1p-53;
  const double bound = kRelative * sum;
  // One well-predicted test: det > bound || -det > bound would branch on the sign.
  return {det, bound, std::fabs(det) > bound};
}

namespace detail {

/// What both power-test bounds need: the relative coordinates, the value (the operations
/// of power_determinant<double>, bit for bit) and chat = max_i (x_i^2 + y_i^2 + |w_i|).
struct PowerTerms {
  double ax, ay, bx, by, cx, cy, det, chat;
};

inline PowerTerms power_terms(const Disc<double>& p, const Disc<double>& q, const Disc<double>& r,
                              const Disc<double>& s) {
  const double ax = p.x - s.x, ay = p.y - s.y;
  const double bx = q.x - s.x, by = q.y - s.y;
  const double cx = r.x - s.x, cy = r.y - s.y;
  const double aw = (p.r - s.r) * (p.r + s.r);
  const double bw = (q.r - s.r) * (q.r + s.r);
  const double cw = (r.r - s.r) * (r.r + s.r);
  const double as = ax * ax + ay * ay, bs = bx * bx + by * by, cs = cx * cx + cy * cy;
  const double az = as - aw, bz = bs - bw, cz = cs - cw;
  const double det = ax * (by * cz - cy * bz) - bx * (ay * cz - cy * az) + cx * (ay * bz - by * az);
  // A NaN row (inf * 0 in a weight) may be dropped by max, but then det is NaN too, and a
  // NaN is never decided (fabs(NaN) > bound is false).
  const double chat = std::max(std::max(as + std::fabs(aw), bs + std::fabs(bw)), cs + std::fabs(cw));
  return {ax, ay, bx, by, cx, cy, det, chat};
}

/// The cheap bound 8.0e-15 * chat^2 (alpha * beta <= chat: chat bounds every x^2 and y^2),
/// proved for chat in [2^-450, 2^500]. That range is tested as one unsigned comparison of
/// the bit patterns (zero, negative, infinite and NaN fail it).
inline SemiStatic power_bound_chat2(const PowerTerms& t) {
  constexpr std::uint64_t lo = std::bit_cast<std::uint64_t>(0x1p-450);
  constexpr std::uint64_t hi = std::bit_cast<std::uint64_t>(0x1p500);
  if (std::bit_cast<std::uint64_t>(t.chat) - lo > hi - lo) [[unlikely]]
    return {t.det, std::numeric_limits<double>::infinity(), false};
  constexpr double kRelative = 8.0e-15;  // >= 72 u (1 + 24 u) + room for underflow errors
  const double bound = kRelative * t.chat * t.chat;
  return {t.det, bound, std::fabs(t.det) > bound};
}

/// The tighter bound 8.0e-15 * alpha * beta * chat, alpha and beta the largest relative |x|
/// and |y|, proved when chat, beta * chat and alpha * beta * chat lie in [2^-900, 2^1000].
inline SemiStatic power_bound_abc(const PowerTerms& t) {
  const double alpha = std::max(std::max(std::fabs(t.ax), std::fabs(t.bx)), std::fabs(t.cx));
  const double beta = std::max(std::max(std::fabs(t.ay), std::fabs(t.by)), std::fabs(t.cy));
  const double bc = beta * t.chat;
  const double abc = alpha * bc;
  if (!(t.chat >= 0x1p-900 && bc >= 0x1p-900 && abc >= 0x1p-900 && bc <= 0x1p1000 && abc <= 0x1p1000))
    return {t.det, std::numeric_limits<double>::infinity(), false};
  constexpr double kRelative = 8.0e-15;
  const double bound = kRelative * abc;
  return {t.det, bound, std::fabs(t.det) > bound};
}

}  // namespace detail

/// power_determinant<double> (bit for bit the same operations) with a certified bound, in
/// two stages: the cheap 8.0e-15 * chat^2 decides nearly every call; when it cannot, the
/// tighter 8.0e-15 * alpha * beta * chat is tried (it matters for lopsided quadruples,
/// e.g. one coordinate 1e6 and the others 1e-6). The returned bound is the last one tried.
inline SemiStatic power_test_semi_static(const Disc<double>& p, const Disc<double>& q,
                                         const Disc<double>& r, const Disc<double>& s) {
  const detail::PowerTerms t = detail::power_terms(p, q, r, s);
  SemiStatic f = detail::power_bound_chat2(t);
  if (!f.decided) [[unlikely]]
    f = detail::power_bound_abc(t);
  return f;
}

/// Each stage alone (for tests: both bounds are checked separately).
inline SemiStatic power_test_semi_static_chat2(const Disc<double>& p, const Disc<double>& q,
                                               const Disc<double>& r, const Disc<double>& s) {
  return detail::power_bound_chat2(detail::power_terms(p, q, r, s));
}
inline SemiStatic power_test_semi_static_abc(const Disc<double>& p, const Disc<double>& q,
                                             const Disc<double>& r, const Disc<double>& s) {
  return detail::power_bound_abc(detail::power_terms(p, q, r, s));
}

}  // namespace kinetri::geometry
