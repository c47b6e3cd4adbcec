// The fuzzers' exact engine invariants at a time t: the verdicts (and messages) of
// Engine<double>::triangulation_is_valid(out, t) and contact_edge_violations(0, t), with
// rationals built only when a certified interval filter cannot decide.
//
// Why: the engine's observers convert every position to rationals (discs_exact: a dozen
// GMP operations per coordinate, each allocating) before their own interval filter runs,
// twice per check; under ASan that was the largest part of an execution of
// fuzz_triangulation_updates (docs/fuzzing.md, "Measured throughput").
//
// Filter. An Engine<double> disc moves on x(t) = x + vx dt + gx dt^2 / 2, dt = t - t_ref,
// all doubles; discs_exact evaluates this expression in rational arithmetic. Here the same
// expression is evaluated in interval arithmetic, every operation rounded outward to the
// neighbouring doubles (the argument of kinetic/exact_geometry.hpp: under round-to-nearest the
// exact result of +, -, * of doubles lies strictly between the neighbours of the rounded
// one; up() and down() compute them from the bits), so each enclosure contains the
// exact rational position. Inputs are used only when |x|, |vx|, |g|, |t|, |t_ref|, |r| <=
// 2^100 (so no intermediate overflows: dt^2 g <= 2^303, no NaN can be swallowed by min/max)
// and every resulting enclosure lies in [-2^100, 2^100], ExactGeometry's filtered range;
// otherwise the disc is not filtered. The predicates are ExactGeometry's interval
// expressions (the algebra of geometry::orient2d, power_determinant, power_test_collinear);
// a sign is returned only when the interval excludes 0, which makes it the exact sign, and
// every other call goes to an ExactGeometry(engine.discs_exact(t)) built on first need: the
// engine's own observer. So every predicate answers exactly what the engine's ExactGeometry
// answers, and triangulation::is_valid over this geometry is the engine's check, step for
// step.
// The corpus replay (gcc build, no KINETRI_LIBFUZZER) also compares every sign the filter
// decides with the exact one, so FuzzCorpus.* tests the filter on every corpus input.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <ostream>
#include <utility>
#include <vector>

#include "fuzz/fuzz_support.hpp"
#include "kinetri/kinetic/engine.hpp"
#include "kinetri/kinetic/exact_geometry.hpp"
#include "kinetri/triangulation/regular_triangulation.hpp"
#include "kinetri/triangulation/regular_triangulation_impl.hpp"

namespace kinetri::fuzz {

class MotionGeometry {
 public:
  using Iv = kinetic::ExactGeometry::Interval;

  MotionGeometry(const kinetic::Engine<double>& e, double t) : e_(e), t_(t) {
    const auto& g = e.gravity();
    f_.resize(e.size());
    const bool common = within(t) && within(g.x) && within(g.y);
    for (std::uint32_t i = 0; i < e.size(); ++i) {
      const kinetic::Motion<double>& m = e.motion(i);
      const double r = e.radius(i);
      Disc& d = f_[i];
      d.ok = common && within(m.x) && within(m.y) && within(m.vx) && within(m.vy) && within(m.t_ref) && within(r);
      if (!d.ok) continue;
      // Motion::position_at, operation for operation, on intervals.
      const Iv dt = sub(pt(t), pt(m.t_ref));
      const Iv half_dt2 = mul(sqr(dt), pt(0.5));
      d.x = add(add(pt(m.x), mul(pt(m.vx), dt)), mul(pt(g.x), half_dt2));
      d.y = add(add(pt(m.y), mul(pt(m.vy), dt)), mul(pt(g.y), half_dt2));
      d.r = pt(r);
      d.ok = in_range(d.x) && in_range(d.y);
    }
  }

  std::size_t size() const { return f_.size(); }
  // Only the exact geometry's doubles are ExactGeometry's (convert_to<double>()).
  double x(triangulation::VertexId v) const { return exact().x(v); }
  double y(triangulation::VertexId v) const { return exact().y(v); }

  bool less_xy(triangulation::VertexId a, triangulation::VertexId b) const {
    const Disc &A = f_[a], &B = f_[b];
    if (A.ok && B.ok) {
      if (A.x.hi < B.x.lo) return confirm(true, [&] { return exact().less_xy(a, b); }, "less_xy");
      if (A.x.lo > B.x.hi) return confirm(false, [&] { return exact().less_xy(a, b); }, "less_xy");
    }
    return exact().less_xy(a, b);
  }

  Sign orient(triangulation::VertexId a, triangulation::VertexId b, triangulation::VertexId c) const {
    const Disc &A = f_[a], &B = f_[b], &C = f_[c];
    if (A.ok && B.ok && C.ok) {
      const Iv det = sub(mul(sub(B.x, A.x), sub(C.y, A.y)), mul(sub(B.y, A.y), sub(C.x, A.x)));
      if (const auto s = sign_of(det)) return confirm(*s, [&] { return exact().orient(a, b, c); }, "orient");
    }
    return exact().orient(a, b, c);
  }

  Sign power(triangulation::VertexId p, triangulation::VertexId q, triangulation::VertexId r,
             triangulation::VertexId s) const {
    const Disc &P = f_[p], &Q = f_[q], &Rr = f_[r], &S = f_[s];
    if (P.ok && Q.ok && Rr.ok && S.ok) {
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
      if (const auto sg = sign_of(det)) return confirm(*sg, [&] { return exact().power(p, q, r, s); }, "power");
    }
    return exact().power(p, q, r, s);
  }

  Sign power_collinear(triangulation::VertexId p, triangulation::VertexId q, triangulation::VertexId t) const {
    const Disc &P = f_[p], &Q = f_[q], &T = f_[t];
    // As ExactGeometry: disjoint x enclosures prove p.x != q.x (the projection on x) and
    // give sign(qx - px).
    if (P.ok && Q.ok && T.ok && (P.x.hi < Q.x.lo || P.x.lo > Q.x.hi)) {
      const Sign order = Q.x.lo > P.x.hi ? Sign::positive : Sign::negative;
      const Iv dpx = sub(P.x, T.x), dpy = sub(P.y, T.y), dqx = sub(Q.x, T.x), dqy = sub(Q.y, T.y);
      const Iv dpz = sub(add(sqr(dpx), sqr(dpy)), mul(sub(P.r, T.r), add(P.r, T.r)));
      const Iv dqz = sub(add(sqr(dqx), sqr(dqy)), mul(sub(Q.r, T.r), add(Q.r, T.r)));
      const Iv det = sub(mul(dpx, dqz), mul(dqx, dpz));
      if (const auto s = sign_of(det))
        return confirm(-(*s * order), [&] { return exact().power_collinear(p, q, t); }, "power_collinear");
    }
    return exact().power_collinear(p, q, t);
  }

  /// Certified: the exact |ci - cj|^2 > (ri + rj)^2 (the discs do not touch at t).
  bool apart(std::uint32_t i, std::uint32_t j) const {
    const Disc &A = f_[i], &B = f_[j];
    if (!A.ok || !B.ok) return false;
    const Iv gap = sub(add(sqr(sub(A.x, B.x)), sqr(sub(A.y, B.y))), sqr(add(A.r, B.r)));
    if (!(gap.lo > 0)) return false;
#ifndef KINETRI_LIBFUZZER
    const geometry::Disc<number::Rational> &a = exact().disc(i), &b = exact().disc(j);
    const number::Rational dx = a.x - b.x, dy = a.y - b.y, s = a.r + b.r;
    KINETRI_FUZZ_CHECK(dx * dx + dy * dy > s * s, "interval filter: discs " << i << ", " << j << " not apart");
#endif
    return true;
  }

  /// Whether the exact (rational) geometry had to be built.
  bool used_exact() const { return exact_.has_value(); }

 private:
  struct Disc {
    Iv x{}, y{}, r{};
    bool ok = false;
  };
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr double kRange = 0x1p100;
  static bool within(double v) { return std::fabs(v) <= kRange; }  // false for NaN
  static bool in_range(Iv a) { return a.lo >= -kRange && a.hi <= kRange; }
  // std::nextafter(f, +-inf) by the bits (the library call was a tenth of the body's time):
  // for finite f, the next double up is f's bit pattern + 1 when f > 0, - 1 when f < 0,
  // and the smallest subnormal from +-0; DBL_MAX goes to inf. NaN stays NaN.
  static double up(double f) {
    if (f == 0) return std::numeric_limits<double>::denorm_min();
    if (!(f == f) || f == kInf) return f;
    const auto b = std::bit_cast<std::uint64_t>(f);
    return std::bit_cast<double>(f > 0 ? b + 1 : b - 1);
  }
  static double down(double f) { return -up(-f); }
  static Iv pt(double v) { return {v, v}; }
  static Iv add(Iv a, Iv b) { return {down(a.lo + b.lo), up(a.hi + b.hi)}; }
  static Iv sub(Iv a, Iv b) { return {down(a.lo - b.hi), up(a.hi - b.lo)}; }
  static Iv mul(Iv a, Iv b) {
    const double p1 = a.lo * b.lo, p2 = a.lo * b.hi, p3 = a.hi * b.lo, p4 = a.hi * b.hi;
    return {down(std::min(std::min(p1, p2), std::min(p3, p4))), up(std::max(std::max(p1, p2), std::max(p3, p4)))};
  }
  static Iv sqr(Iv a) {
    if (a.lo >= 0) return {down(a.lo * a.lo), up(a.hi * a.hi)};
    if (a.hi <= 0) return {down(a.hi * a.hi), up(a.lo * a.lo)};
    return {0.0, up(std::max(a.lo * a.lo, a.hi * a.hi))};
  }
  static std::optional<Sign> sign_of(Iv a) {
    if (a.lo > 0) return Sign::positive;
    if (a.hi < 0) return Sign::negative;
    return std::nullopt;
  }
  /// The filter's answer; in the corpus replay also checked against the exact one.
  template <class V, class Exact>
  static V confirm(V filtered, Exact&& exact, const char* what) {
#ifndef KINETRI_LIBFUZZER
    KINETRI_FUZZ_CHECK(filtered == exact(), "interval filter differs from the exact " << what);
#else
    (void)exact, (void)what;
#endif
    return filtered;
  }
  const kinetic::ExactGeometry& exact() const {
    if (!exact_) exact_.emplace(e_.discs_exact(t_));
    return *exact_;
  }

  const kinetic::Engine<double>& e_;
  double t_;
  std::vector<Disc> f_;
  mutable std::optional<kinetic::ExactGeometry> exact_;
};

/// Engine<double>::triangulation_is_valid(out, t), decided through MotionGeometry g (built at t).
inline bool triangulation_is_valid(const kinetic::Engine<double>& e, const MotionGeometry& g, double t,
                                   std::ostream* out) {
  if (e.periodic()) return e.triangulation_is_valid(out, t);  // not filtered here
  if (!e.has_triangulation()) return true;
  return triangulation::is_valid(e.tds(), g, out);
}

/// Whether Engine<double>::contact_edge_violations(0, t) is empty: every pair the filter
/// cannot prove apart must be an edge, else the engine's exact observer decides.
inline bool contact_edges_ok(const kinetic::Engine<double>& e, const MotionGeometry& g, double t,
                             std::vector<std::pair<std::uint32_t, std::uint32_t>>* bad) {
  bad->clear();
  if (e.periodic() || !e.has_triangulation()) {
    *bad = e.contact_edge_violations(0.0, t);
    return bad->empty();
  }
  const std::size_t n = e.size();
  std::vector<std::uint8_t> edge(n * n, 0);
  const triangulation::Tds& tds = e.tds();
  tds.for_each_edge([&](triangulation::HalfEdge h) {
    const triangulation::VertexId u = tds.origin(h), w = tds.target(h);
    if (u != triangulation::kInfinite && w != triangulation::kInfinite && u < n && w < n)
      edge[u * n + w] = edge[w * n + u] = 1;
  });
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j)
      if (!edge[i * n + j] && !g.apart(i, j)) {
        *bad = e.contact_edge_violations(0.0, t);
        return bad->empty();
      }
  return true;
}

}  // namespace kinetri::fuzz
