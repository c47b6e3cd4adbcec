// ExactGeometry's interval filter; the proof that its signs are exact is at the top of
// exact_geometry.hpp and in docs/exact-checks.md.
#include "kinetri/kinetic/exact_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kinetri::kinetic {

ExactGeometryStats& exact_geometry_stats() {
  thread_local ExactGeometryStats stats;
  return stats;
}

namespace {

using Iv = ExactGeometry::Interval;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRange = 0x1p100;  // filtered inputs lie in [-kRange, kRange]

// Outward rounding: the exact result of a + b etc. lies in [down(f), up(f)] for the
// round-to-nearest result f (finite in the filtered range; see the header).
inline double down(double f) { return std::nextafter(f, -kInf); }
inline double up(double f) { return std::nextafter(f, kInf); }

inline Iv add(Iv a, Iv b) { return {down(a.lo + b.lo), up(a.hi + b.hi)}; }
inline Iv sub(Iv a, Iv b) { return {down(a.lo - b.hi), up(a.hi - b.lo)}; }
inline Iv mul(Iv a, Iv b) {
  // x*y over the box is bilinear, so its extremes are at corners; each corner product's
  // exact value lies in [down(p), up(p)], and down/up are monotone.
  const double p1 = a.lo * b.lo, p2 = a.lo * b.hi, p3 = a.hi * b.lo, p4 = a.hi * b.hi;
  return {down(std::min(std::min(p1, p2), std::min(p3, p4))), up(std::max(std::max(p1, p2), std::max(p3, p4)))};
}
inline Iv sqr(Iv a) {
  // x^2 is monotone on each side of 0, with minimum 0 when the interval contains 0.
  if (a.lo >= 0) return {down(a.lo * a.lo), up(a.hi * a.hi)};
  if (a.hi <= 0) return {down(a.hi * a.hi), up(a.lo * a.lo)};
  return {0.0, up(std::max(a.lo * a.lo, a.hi * a.hi))};
}
/// Sign certified by the interval, or nothing when it contains 0.
inline std::optional<Sign> sign_of(Iv a) {
  if (a.lo > 0) return Sign::positive;
  if (a.hi < 0) return Sign::negative;
  return std::nullopt;
}

}  // namespace

std::optional<ExactGeometry::Interval> ExactGeometry::enclose(const R& q) {
  const double m = q.convert_to<double>();
  if (!(std::fabs(m) <= kRange)) return std::nullopt;  // also NaN
  // Whatever convert_to's rounding, the enclosure is checked exactly; a few steps suffice
  // for any conversion within a few ulps (correct ones need at most one).
  double lo = m, hi = m;
  for (int i = 0; R(lo) > q; ++i) {
    if (i == 4) return std::nullopt;
    lo = down(lo);
  }
  for (int i = 0; R(hi) < q; ++i) {
    if (i == 4) return std::nullopt;
    hi = up(hi);
  }
  if (!(lo >= -kRange && hi <= kRange)) return std::nullopt;
  return Interval{lo, hi};
}

ExactGeometry::ExactGeometry(std::vector<geometry::Disc<R>> discs) : d_(std::move(discs)) {
  f_.reserve(d_.size());
  for (const auto& d : d_) {
    const auto x = enclose(d.x), y = enclose(d.y), r = enclose(d.r);
    Filtered f;
    f.ok = x && y && r;
    // Non-filtered discs get [-inf, inf], which less_xy never decides on.
    f.x = x.value_or(Interval{-kInf, kInf});
    f.y = y.value_or(Interval{-kInf, kInf});
    f.r = r.value_or(Interval{-kInf, kInf});
    f.mx = d.x.convert_to<double>();
    f.my = d.y.convert_to<double>();
    f_.push_back(f);
  }
}

bool ExactGeometry::less_xy(triangulation::VertexId a, triangulation::VertexId b) const {
  auto& st = exact_geometry_stats();
  ++st.less_calls;
  // Disjoint x enclosures decide x_a < x_b (and so the lexicographic order) exactly.
  if (f_[a].x.hi < f_[b].x.lo) return true;
  if (f_[a].x.lo > f_[b].x.hi) return false;
  ++st.less_exact;
  return d_[a].x < d_[b].x || (d_[a].x == d_[b].x && d_[a].y < d_[b].y);
}

Sign ExactGeometry::orient(triangulation::VertexId a, triangulation::VertexId b,
                           triangulation::VertexId c) const {
  auto& st = exact_geometry_stats();
  ++st.orient_calls;
  const Filtered &A = f_[a], &B = f_[b], &C = f_[c];
  if (A.ok && B.ok && C.ok) {
    // geometry::orient2d: (bx - ax)(cy - ay) - (by - ay)(cx - ax).
    const Iv det = sub(mul(sub(B.x, A.x), sub(C.y, A.y)), mul(sub(B.y, A.y), sub(C.x, A.x)));
    if (const auto s = sign_of(det)) return *s;
  }
  ++st.orient_exact;
  return geometry::orient2d(d_[a], d_[b], d_[c]);
}

Sign ExactGeometry::power(triangulation::VertexId p, triangulation::VertexId q, triangulation::VertexId r,
                          triangulation::VertexId s) const {
  auto& st = exact_geometry_stats();
  ++st.power_calls;
  const Filtered &P = f_[p], &Q = f_[q], &Rr = f_[r], &S = f_[s];
  if (P.ok && Q.ok && Rr.ok && S.ok) {
    // geometry::power_determinant, operation for operation.
    const Iv ax = sub(P.x, S.x), ay = sub(P.y, S.y);
    const Iv bx = sub(Q.x, S.x), by = sub(Q.y, S.y);
    const Iv cx = sub(Rr.x, S.x), cy = sub(Rr.y, S.y);
    const Iv aw = mul(sub(P.r, S.r), add(P.r, S.r));
    const Iv bw = mul(sub(Q.r, S.r), add(Q.r, S.r));
    const Iv cw = mul(sub(Rr.r, S.r), add(Rr.r, S.r));
    const Iv az = sub(add(sqr(ax), sqr(ay)), aw);
    const Iv bz = sub(add(sqr(bx), sqr(by)), bw);
    const Iv cz = sub(add(sqr(cx), sqr(cy)), cw);
    const Iv det = add(sub(mul(ax, sub(mul(by, cz), mul(cy, bz))), mul(bx, sub(mul(ay, cz), mul(cy, az)))),
                       mul(cx, sub(mul(ay, bz), mul(by, az))));
    if (const auto sg = sign_of(det)) return *sg;
  }
  ++st.power_exact;
  return geometry::power_test(d_[p], d_[q], d_[r], d_[s]);
}

Sign ExactGeometry::power_collinear(triangulation::VertexId p, triangulation::VertexId q,
                                    triangulation::VertexId t) const {
  auto& st = exact_geometry_stats();
  ++st.collinear_calls;
  const Filtered &P = f_[p], &Q = f_[q], &T = f_[t];
  // geometry::power_test_collinear projects on x iff p.x != q.x; disjoint x enclosures
  // prove p.x != q.x, and then also give sign(qa - pa). Otherwise defer (rare).
  if (P.ok && Q.ok && T.ok && (P.x.hi < Q.x.lo || P.x.lo > Q.x.hi)) {
    const Sign order = Q.x.lo > P.x.hi ? Sign::positive : Sign::negative;
    const Iv dpx = sub(P.x, T.x), dpy = sub(P.y, T.y), dqx = sub(Q.x, T.x), dqy = sub(Q.y, T.y);
    const Iv dpz = sub(add(sqr(dpx), sqr(dpy)), mul(sub(P.r, T.r), add(P.r, T.r)));
    const Iv dqz = sub(add(sqr(dqx), sqr(dqy)), mul(sub(Q.r, T.r), add(Q.r, T.r)));
    const Iv det = sub(mul(dpx, dqz), mul(dqx, dpz));  // (pa - ta) dqz - (qa - ta) dpz
    if (const auto s = sign_of(det)) return -(*s * order);
  }
  ++st.collinear_exact;
  return geometry::power_test_collinear(d_[p], d_[q], d_[t]);
}

}  // namespace kinetri::kinetic
