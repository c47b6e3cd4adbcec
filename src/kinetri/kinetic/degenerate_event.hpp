// Degenerate flip and hull events (fuzzing finding 4, docs/triangulation.md "Degenerate
// events"): an event at which no single flip is a correct repair, because several
// certificates vanish at the same instant in a way that needs a non-local change. The
// case found: three discs exactly collinear for all time (same velocity along their
// line: their orientation certificate is the zero polynomial) and a fourth crossing
// their line. At the crossing all centres are collinear and the fan from the crossing
// disc to the chain "turns over": the edge set stays, every face's orientation reverses.
// A flip then either duplicates an edge or creates the permanently flat face of the
// chain. The repair: rebuild the regular triangulation from scratch with predicates
// decided exactly "just after" the event (the sign of the certificate polynomial's lowest
// non-vanishing Taylor coefficient at the event's exact time), then reschedule every edge.
//
// Detection stays off the common path: a flip that would duplicate an edge (already
// tested), or an interior flip whose new faces a double filter cannot prove
// counterclockwise and the exact test finds flat or clockwise just after the event, or a
// hull or spoke flip whose new hull turns the filter cannot prove convex and the exact
// test finds reflex just after it (finding 8).
// Member definitions of Engine<T>; included by engine_impl.hpp.
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "kinetri/kinetic/engine.hpp"
#include "kinetri/physics/wall_roots.hpp"
#include "kinetri/polynomial/certificates.hpp"
#include "kinetri/polynomial/sturm.hpp"
#include "kinetri/triangulation/regular_triangulation.hpp"

namespace kinetri::kinetic {

namespace degenerate {

using ExactDisc = polynomial::MovingDisc<number::Rational>;
using RationalPolynomial = polynomial::RationalPolynomial;

/// Sign of p just after the time t (relative to the discs' reference time): exact. At the
/// reference time itself (the common case) the lowest non-vanishing Taylor coefficient
/// decides; at an algebraic time, Sturm sequences (polynomial::exact_sign_after).
inline Sign sign_just_after(const RationalPolynomial& p, polynomial::ExactTime& t) {
  if (p.is_zero()) return Sign::zero;
  if (t.is_point && number::sign_of(t.lo) == Sign::zero) {
    for (int k = 0; k <= p.degree(); ++k)
      if (number::sign_of(p[k]) != Sign::zero) return number::sign_of(p[k]);
    return Sign::zero;
  }
  return polynomial::exact_sign_after(p, t);
}

/// The triangulation Geometry (regular_triangulation.hpp) of linearly moving discs (their
/// exact states at one reference time, rationals) decided just after the time t: the
/// signs are those of the real configuration at t + epsilon for every small enough
/// epsilon > 0, so they are consistent, and a sign is zero only when its determinant
/// vanishes identically near t (a permanently degenerate triple or quadruple).
class JustAfterGeometry {
 public:
  JustAfterGeometry(std::vector<ExactDisc> discs, polynomial::ExactTime t) : d_(std::move(discs)), t_(std::move(t)) {
    approx_.reserve(d_.size());
    for (const ExactDisc& d : d_) approx_.push_back({d.x.convert_to<double>(), d.y.convert_to<double>()});
  }
  std::size_t size() const { return d_.size(); }
  double x(triangulation::VertexId v) const { return approx_[v].first; }
  double y(triangulation::VertexId v) const { return approx_[v].second; }
  bool less_xy(triangulation::VertexId a, triangulation::VertexId b) const {
    const Sign sx = after(polynomial::relative_x(d_[a], d_[b]));
    if (sx != Sign::zero) return sx == Sign::negative;
    return after(polynomial::relative_y(d_[a], d_[b])) == Sign::negative;
  }
  Sign orient(triangulation::VertexId a, triangulation::VertexId b, triangulation::VertexId c) const {
    return after(polynomial::orient_polynomial(d_[a], d_[b], d_[c]));
  }
  Sign power(triangulation::VertexId p, triangulation::VertexId q, triangulation::VertexId r,
             triangulation::VertexId s) const {
    return after(polynomial::power_polynomial(d_[p], d_[q], d_[r], d_[s]));
  }
  /// geometry::power_test_collinear's formula on the moving discs: the axis is x unless
  /// p and q share their x for all time near t.
  Sign power_collinear(triangulation::VertexId p, triangulation::VertexId q, triangulation::VertexId t) const {
    using P = RationalPolynomial;
    const ExactDisc &dp = d_[p], &dq = d_[q], &dt = d_[t];
    const bool use_x = !polynomial::relative_x(dp, dq).is_zero();
    const P pa = use_x ? P::linear(dp.x, dp.vx) : P::linear(dp.y, dp.vy);
    const P qa = use_x ? P::linear(dq.x, dq.vx) : P::linear(dq.y, dq.vy);
    const P ta = use_x ? P::linear(dt.x, dt.vx) : P::linear(dt.y, dt.vy);
    const P dpx = polynomial::relative_x(dp, dt), dpy = polynomial::relative_y(dp, dt);
    const P dqx = polynomial::relative_x(dq, dt), dqy = polynomial::relative_y(dq, dt);
    const P dpz = dpx * dpx + dpy * dpy - P::constant((dp.r - dt.r) * (dp.r + dt.r));
    const P dqz = dqx * dqx + dqy * dqy - P::constant((dq.r - dt.r) * (dq.r + dt.r));
    const P det = (pa - ta) * dqz - (qa - ta) * dpz;
    return -(after(det) * after(qa - pa));
  }
  Sign sign_after(const RationalPolynomial& p) const { return after(p); }

 private:
  Sign after(const RationalPolynomial& p) const { return sign_just_after(p, t_); }
  std::vector<ExactDisc> d_;
  mutable polynomial::ExactTime t_;  // refined by the Sturm comparisons
  std::vector<std::pair<double, double>> approx_;
};

}  // namespace degenerate

template <class T>
degenerate::ExactDisc Engine<T>::exact_state(std::uint32_t i) const {
  // The exact trajectory of disc i's state (as discs_exact), at now_: position and velocity.
  using R = number::Rational;
  const R at = Traits::to_rational(now_);
  const R gx = Traits::to_rational(g_.x), gy = Traits::to_rational(g_.y);
  const Motion<T>& m = motion(i);
  const R dt = at - Traits::to_rational(m.t_ref);
  const R vx = Traits::to_rational(m.vx), vy = Traits::to_rational(m.vy);
  return {Traits::to_rational(m.x) + vx * dt + gx * dt * dt / R(2), Traits::to_rational(m.y) + vy * dt + gy * dt * dt / R(2),
          vx + gx * dt, vy + gy * dt, Traits::to_rational(radius(i))};
}

template <class T>
std::vector<degenerate::ExactDisc> Engine<T>::exact_states() const {
  std::vector<degenerate::ExactDisc> out(size());
  for (std::uint32_t i = 0; i < size(); ++i) out[i] = exact_state(i);
  return out;
}

template <class T>
bool Engine<T>::degenerate_event_time(HalfEdge h, const std::vector<degenerate::ExactDisc>& d,
                                      polynomial::ExactTime& t) {
  using number::Rational;
  using polynomial::ExactTime;
  if (certified_) {
    // Certified mode knows the event's exact time F in [now_, event_upper_].
    if (event_w_ > 0) {
      const ExactTime* f = event_time_exact();
      if (!f) return false;
      t = *f;
    } else {
      t = ExactTime::point(Rational(0));
    }
    return true;
  }
  t = ExactTime::point(Rational(0));
  if (h == triangulation::kNoEdge) return true;  // an impact: just after now_, where the new motions start
  // The plain engine applies the event at its rounded time now_. If the exact certificate
  // has not failed by now_ but fails within a rounding-sized window after it, the event is
  // that exact failure; otherwise (failed already, or no exact failure near) just after now_.
  VertexId v[4];
  const EventKind kind = edge_certificate(h, v);
  const polynomial::RationalPolynomial c = kind == EventKind::hull ? polynomial::orient_polynomial(d[v[0]], d[v[1]], d[v[2]])
                                                       : -polynomial::power_polynomial(d[v[0]], d[v[1]], d[v[2]], d[v[3]]);
  if (const std::optional<ExactTime> f = near_exact_failure(c)) t = *f;
  return true;
}

template <class T>
std::optional<polynomial::ExactTime> Engine<T>::near_exact_failure(const polynomial::RationalPolynomial& c) const {
  // The exact failure of c (relative to now_) when it lies at or ahead of now_ within the
  // rounding-sized window 2^-20 max(1, |now_|); nullopt when it failed before now_ (then
  // exact_failure answers 0, which this returns), never fails, or fails later.
  if (c.is_zero()) return std::nullopt;
  std::optional<polynomial::ExactTime> f = polynomial::exact_failure(c, number::Rational(0), false);
  if (!f) return std::nullopt;
  const double window = 0x1p-20 * std::max(1.0, std::fabs(Traits::to_double(now_)));
  if (polynomial::enclose(*f, number::Rational(0)).first <= window) return f;
  return std::nullopt;
}

template <class T>
bool Engine<T>::hull_event_is_spurious(HalfEdge h) const {
  // The plain engine's hull or spoke event h, from T's certificate: it is right iff the
  // exact certificate is negative just after the event's time (its exact failure within the
  // window, or now_ when it has failed already), as degenerate_event_time decides it. When
  // the certificate is exactly positive there (or identically zero: a flat turn never
  // fails), T's certificate is noise (finding 10: discs of a chain that impacts along its
  // line left collinear only up to T's rounding) and the flip would make the event's own
  // new hull turn reflex, or its new face clockwise. Only the certificate's three discs are
  // converted, so a hull event costs a few rational products and one Sturm solve.
  VertexId v[4];
  edge_certificate(h, v);
  // The double filter first (most hull events): the certificate proven negative at
  // W = window / 2 after now_ means an exact failure in [now_, now_ + W] or before now_,
  // so the event is right. Orientation differences are linear in time (gravity is common).
  // Each position is within eps of the exact trajectory's at now_ (face_proven_ccw's
  // bound), each velocity within ev; the differences at W then within
  // e = 2 eps + 2 ev W + 4u (|dp| + |dv| W), and the determinant within
  // 4 e (D + e) + 4u (|l| + |r|), D the largest difference; twice that margin.
  {
    const double window = 0x1p-20 * std::max(1.0, std::fabs(Traits::to_double(now_)));
    const double w = window / 2;
    double x[3], y[3], vx[3], vy[3], m = 0, mv = 0;
    for (int k = 0; k < 3; ++k) {
      const Moving s = moving(v[k]);
      x[k] = Traits::to_double(s.p.x), y[k] = Traits::to_double(s.p.y);
      vx[k] = Traits::to_double(s.v.x), vy[k] = Traits::to_double(s.v.y);
      const Motion<T>& mo = motion(v[k]);
      const double dt = std::fabs(Traits::to_double(T(now_ - mo.t_ref)));
      const double g = std::fabs(Traits::to_double(g_.x)) + std::fabs(Traits::to_double(g_.y));
      const double speed = std::fabs(Traits::to_double(mo.vx)) + std::fabs(Traits::to_double(mo.vy)) + g * dt;
      m = std::max(m, std::fabs(Traits::to_double(mo.x)) + std::fabs(Traits::to_double(mo.y)) + speed * dt + g * dt * dt);
      mv = std::max(mv, speed);
    }
    const double eps = 0x1p-46 * m, ev = 0x1p-46 * mv, u = 0x1p-53;
    double d[4], e = 0, dmax = 0;
    for (int k = 0; k < 2; ++k) {
      const double px = x[k + 1] - x[0], py = y[k + 1] - y[0], qx = (vx[k + 1] - vx[0]) * w, qy = (vy[k + 1] - vy[0]) * w;
      d[2 * k] = px + qx, d[2 * k + 1] = py + qy;
      e = std::max({e, 4 * u * (std::fabs(px) + std::fabs(qx)), 4 * u * (std::fabs(py) + std::fabs(qy))});
      dmax = std::max({dmax, std::fabs(d[2 * k]), std::fabs(d[2 * k + 1])});
    }
    e += 2 * eps + 2 * ev * w;
    const double l = d[0] * d[3], r = d[1] * d[2], det = l - r;
    const double bound = 2 * (4 * e * (dmax * (1 + 0x1p-50) + e) + 4 * u * (std::fabs(l) + std::fabs(r)));
    if (std::isfinite(det) && std::isfinite(bound) && det < -bound) return false;
  }
  const polynomial::RationalPolynomial c = polynomial::orient_polynomial(exact_state(v[0]), exact_state(v[1]), exact_state(v[2]));
  if (c.is_zero()) return true;
  polynomial::ExactTime t = polynomial::ExactTime::point(number::Rational(0));
  if (const std::optional<polynomial::ExactTime> f = near_exact_failure(c)) t = *f;
  return degenerate::sign_just_after(c, t) != Sign::negative;
}

template <class T>
bool Engine<T>::defer_past_impact(const Event<T>& top) {
  // Finding 11: a certificate that only touches zero at an impact of one of its discs (a
  // disc reaching the wall exactly on the line of two others: the bounce turns the
  // orientation back, it never fails) has, under the motion before the impact, its root at
  // the impact's exact instant, and T orders the certificate event first (at the same
  // clock: flip and hull events sort before impacts; or a few ulps earlier). Applied first,
  // the flip's new face is clockwise until the impact, which undoes it: a state query in
  // between sees it. Certified mode orders such a tie exactly; the plain engine defers the
  // certificate event past the impact when the impact is due exactly at or before the
  // certificate's exact failure. The impact reschedules every certificate that reads its
  // discs, this one included. Off the common path: only an impact of one of the
  // certificate's discs queued within 2^-30 (relative) of the event is tested exactly.
  if (top.kind != EventKind::flip && top.kind != EventKind::hull) return false;
  const Event<T> e = top;
  // The tie's two times differ only by T's errors: the impact's (a quadratic's root, a few
  // ulps) and the certificate's (a quartic's, up to ~1e5 ulps near a root, docs/verifier.md),
  // far inside 2^-30 relative (~8e6 ulps). The degenerate window 2^-20 would be a thousand
  // times wider: in a gas at t ~ 10 s it holds the next impact of a neighbour at one flip in
  // two, and the exact test below then ran for nothing (13% of gas-1024's time).
  const double window = 0x1p-30 * std::max(1.0, std::fabs(Traits::to_double(e.time)));
  const T horizon = e.time + Traits::from_double(window);
  {
    // Every queued event but the top is at or after the earliest of the root's children
    // (the heap's order): when that lies beyond the window no impact can be near, and the
    // walk over the discs' edges below would find none (the common case, at a few
    // instructions instead of hundreds).
    const std::vector<Event<T>>& heap = queue_.heap();
    const std::size_t end = std::min<std::size_t>(heap.size(), 1 + EventQueue<T>::kArity);
    bool near_any = false;
    for (std::size_t c = 1; c < end && !near_any; ++c) near_any = !(horizon < heap[c].time);
    if (!near_any) return false;
  }
  VertexId v[4];
  const EventKind kind = edge_certificate(e.slot, v);
  const int size = kind == EventKind::flip ? 4 : 3;
  std::uint32_t near[8];
  int count = 0;
  const auto consider = [&](std::uint32_t slot, EventKind impact) {
    if (count == 8 || !queue_.contains(slot)) return;
    const Event<T>& ev = queue_.at(slot);
    if (ev.kind != impact || (impact == EventKind::disc_wall && ev.data == kWallRecheck) || horizon < ev.time) return;
    for (int k = 0; k < count; ++k)
      if (near[k] == slot) return;
    near[count++] = slot;
  };
  for (int k = 0; k < size; ++k) {
    if (v[k] == kInfinite) continue;
    if (wall_k0_ != wall_k1_) consider(wall_slot(v[k]), EventKind::disc_wall);
    tds_.for_each_outgoing(v[k], [&](HalfEdge h) {
      if (tds_.target(h) != kInfinite) consider(edge_slot(h), EventKind::disc_disc);
    });
  }
  if (count == 0) return false;
  using P = polynomial::RationalPolynomial;
  using R = number::Rational;
  const degenerate::ExactDisc d0 = exact_state(v[0]), d1 = exact_state(v[1]), d2 = exact_state(v[2]);
  const P c = kind == EventKind::hull ? polynomial::orient_polynomial(d0, d1, d2)
                                      : -polynomial::power_polynomial(d0, d1, d2, exact_state(v[3]));
  std::optional<polynomial::ExactTime> failure = polynomial::exact_failure(c, R(0), false);
  if (!failure) return false;
  for (int k = 0; k < count; ++k) {
    const Event<T> impact = queue_.at(near[k]);
    P gap;
    if (impact.kind == EventKind::disc_wall) {
      const std::uint32_t wall = impact.data;
      if (number::sign_of(amp_[wall]) != Sign::zero && number::sign_of(omega_[wall]) != Sign::zero) continue;
      const std::uint32_t i = near[k] - wall_slot0_;
      const degenerate::ExactDisc d = exact_state(i);
      const bool x = wall < 2, low = wall % 2 == 0;
      const R g = Traits::to_rational(x ? g_.x : g_.y) / R(2);
      const P centre{x ? d.x : d.y, x ? d.vx : d.vy, g};
      gap = low ? centre - P::constant(d.r) : P::constant(Traits::to_rational(x ? width_ : height_) - d.r) - centre;
    } else {
      gap = polynomial::contact_polynomial(exact_state(tds_.origin(near[k])), exact_state(tds_.target(near[k])));
    }
    std::optional<polynomial::ExactTime> at = polynomial::exact_failure(gap, R(0), false);
    if (!at || polynomial::compare(*at, *failure) > 0) continue;
    queue_.set({physics::detail::neighbour(impact.time, true), e.kind, e.slot, e.data});
    ++deferred_events_;
    return true;
  }
  return false;
}

template <class T>
bool Engine<T>::drop_spurious_flip_at_clock(const Event<T>& top) {
  // Finding 13: a flip event due at the clock itself was scheduled at this very clock with
  // T's certificate reading "fails now" (negative at now_, or a root less than half an ulp
  // after it). Near a cocircular instant that reading can be the rounding of a certificate
  // that is exactly positive and growing: equal discs on a dyadic grid, an impact of one of
  // the quadrilateral's discs while it is cocircular up to ~1e-44 (positions ~1e-6), and T
  // reads both diagonals' certificates negative at now_. The flip then makes the other
  // diagonal, exactly illegal and getting worse, and its certificate, sought after it
  // turns valid as a new diagonal's is, never turns valid in T: no event, an illegal edge
  // for good. So such a flip is decided exactly first, as hull events are (finding 10): it
  // is right iff the exact certificate is negative just after the event time (its exact
  // failure within the window, or now_ when it has failed already). When it is not, the
  // edge is re-queued at its exact failure rounded up (beyond the window, so strictly after
  // the clock: no cycle at one instant) or its contact if earlier, and nothing is flipped
  // (no event, no hash entry). Off the common path: step() calls this only for an event at
  // the clock, and gas-1024 and periodic-gas-1024 have no flip at the clock in their first
  // 60,000 events (gas-1024: none in 2,000,000).
  if (top.kind != EventKind::flip || top.data != 0 || !(top.time == now_)) return false;
  VertexId v[4];
  if (edge_certificate(top.slot, v) != EventKind::flip) return false;
  using R = number::Rational;
  const degenerate::ExactDisc d0 = exact_state(v[0]), d1 = exact_state(v[1]), d2 = exact_state(v[2]);
  const polynomial::RationalPolynomial c = -polynomial::power_polynomial(d0, d1, d2, exact_state(v[3]));
  // An exact time after now_ as the first T after it at or beyond it (as after a rebuild:
  // a wide bracket narrowed first, then now_ plus its upper end, rounded up).
  const auto rounded_up = [&](polynomial::ExactTime f) {
    if (!f.is_point) {
      const auto [lo, hi] = polynomial::enclose(f, R(0));
      if (hi - lo > 0x1p-40 * hi) polynomial::refine(f, R(hi) * R(0x1p-44));
    }
    double up = std::max(polynomial::enclose(f, R(0)).second, std::numeric_limits<double>::denorm_min());
    T when = T(now_ + Traits::from_double(up));
    while (!(now_ < when)) {
      up *= 2;
      when = T(now_ + Traits::from_double(up));
    }
    return when;
  };
  std::optional<polynomial::ExactTime> f;
  if (!c.is_zero()) {
    polynomial::ExactTime t = polynomial::ExactTime::point(R(0));
    if (const std::optional<polynomial::ExactTime> near = near_exact_failure(c)) t = *near;
    if (degenerate::sign_just_after(c, t) == Sign::negative) {
      // T is right: the flip stands. Its new diagonal's certificate is -c, positive just
      // after t, but not necessarily for long: when the old certificate failed before an
      // impact that T applied first (the same grid, another mutant), -c fails again soon
      // after now_ (~5e-16 s there), a root that T's "just flipped" search takes for the
      // flip's own. apply_flip schedules the diagonal at that exact failure when T's event
      // is later by more than the window, or missing.
      if (const std::optional<polynomial::ExactTime> g = polynomial::exact_failure_after(-c, t, false))
        diagonal_failure_ = rounded_up(*g);
      return false;
    }
    f = polynomial::exact_failure(c, R(0), false);
  }
  std::optional<T> when;
  if (f) when = rounded_up(*f);
  ++spurious_flips_;
  const Moving mu = moving(v[0]), mw = moving(v[1]);
  const std::optional<T> tc = contact_time(mu.p, mu.v, mu.r, mw.p, mw.v, mw.r);
  if (tc && (!when || T(now_ + *tc) < *when)) queue_.set({now_ + *tc, EventKind::disc_disc, top.slot, 0});
  else if (when) queue_.set({*when, EventKind::flip, top.slot, 0});
  else queue_.erase(top.slot);
  return true;
}

template <class T>
bool Engine<T>::defer_hull_event_to_exact_failure(const Event<T>& top) {
  // Finding 12 (the finding-7 mutant): a hull event at T's root, a few ulps of the clock
  // before the certificate's exact failure F (T's ordinary root error: double 7 ulps there),
  // with the next event closer than that error (an exactly simultaneous flip at F that
  // rebuilds: 9 ulps later in double, 2^-253 relative in mpfr-256, the same exact instant).
  // Applied first, the spoke flip leaves its new face clockwise until F, and a state query
  // between the two events (check_time(), their midpoint) sees it, in mpfr-256 as in double.
  // So when the next event lies within a few times T's root error of this one, the exact
  // certificate decides: when F comes only after the first T after the event's time, the
  // event is re-queued at F rounded up (or the edge's contact if earlier), as
  // defer_past_impact re-queues; no event, no hash entry. Off the common path: the next
  // event must be queued within 2^-30 max(1, |t|) of this one (the heap root's children,
  // as in defer_past_impact), then the root's error is bounded in double: the orientation
  // c(tau) = c0 + c1 tau + c2 tau^2 at the event's time (tau from now_; differences are
  // linear in time, gravity being common), bounded as in hull_event_is_spurious; T's root
  // lies within err(c0) / (|c1| - err(c1) - 2 c2 limit) of the exact one.
  if (top.data != 0) return false;
  const double scale = std::max(1.0, std::fabs(Traits::to_double(top.time)));
  const double limit = 0x1p-30 * scale;
  double gap = limit;
  {
    const std::vector<Event<T>>& heap = queue_.heap();
    const std::size_t end = std::min<std::size_t>(heap.size(), 1 + EventQueue<T>::kArity);
    bool near_any = false;
    for (std::size_t c = 1; c < end; ++c) {
      const double d = Traits::to_double(T(heap[c].time - top.time));
      if (d <= limit) near_any = true, gap = std::min(gap, d);
    }
    if (!near_any) return false;
  }
  VertexId v[4];
  if (edge_certificate(top.slot, v) != EventKind::hull) return false;
  const double tau = Traits::to_double(T(top.time - now_));
  {
    double x[3], y[3], vx[3], vy[3], m = 0, mv = 0;
    const double g = std::fabs(Traits::to_double(g_.x)) + std::fabs(Traits::to_double(g_.y));
    for (int k = 0; k < 3; ++k) {
      const Moving s = moving(v[k]);
      x[k] = Traits::to_double(s.p.x), y[k] = Traits::to_double(s.p.y);
      vx[k] = Traits::to_double(s.v.x), vy[k] = Traits::to_double(s.v.y);
      const Motion<T>& mo = motion(v[k]);
      const double dt = std::fabs(Traits::to_double(T(now_ - mo.t_ref)));
      const double speed = std::fabs(Traits::to_double(mo.vx)) + std::fabs(Traits::to_double(mo.vy)) + g * dt;
      m = std::max(m, std::fabs(Traits::to_double(mo.x)) + std::fabs(Traits::to_double(mo.y)) + speed * dt + g * dt * dt);
      mv = std::max(mv, speed);
    }
    const double eps = 0x1p-46 * m, ev = 0x1p-46 * mv, u = 0x1p-53;
    // d: the position differences at tau, q: the velocity differences, with their errors.
    double d[4], q[4], e = 0, eq = 0, dmax = 0, qmax = 0;
    for (int k = 0; k < 2; ++k) {
      const double px = x[k + 1] - x[0], py = y[k + 1] - y[0];
      q[2 * k] = vx[k + 1] - vx[0], q[2 * k + 1] = vy[k + 1] - vy[0];
      const double sx = q[2 * k] * tau, sy = q[2 * k + 1] * tau;
      d[2 * k] = px + sx, d[2 * k + 1] = py + sy;
      e = std::max({e, 4 * u * (std::fabs(px) + std::fabs(sx)), 4 * u * (std::fabs(py) + std::fabs(sy))});
      eq = std::max({eq, 2 * u * std::fabs(q[2 * k]), 2 * u * std::fabs(q[2 * k + 1])});
      dmax = std::max({dmax, std::fabs(d[2 * k]), std::fabs(d[2 * k + 1])});
      qmax = std::max({qmax, std::fabs(q[2 * k]), std::fabs(q[2 * k + 1])});
    }
    e += 2 * eps + 2 * ev * std::fabs(tau);
    eq += 2 * ev;
    const double l = d[0] * d[3], r = d[1] * d[2];
    const double err0 = 2 * (4 * e * (dmax * (1 + 0x1p-50) + e) + 4 * u * (std::fabs(l) + std::fabs(r)));
    const double a1 = d[0] * q[3], a2 = d[1] * q[2], a3 = q[0] * d[3], a4 = q[1] * d[2];
    const double c1 = a1 - a2 + a3 - a4;
    const double err1 = 2 * (8 * (e * (qmax + eq) + eq * (dmax + e)) +
                             8 * u * (std::fabs(a1) + std::fabs(a2) + std::fabs(a3) + std::fabs(a4)));
    const double c2 = std::fabs(q[0] * q[3]) + std::fabs(q[1] * q[2]) + 4 * eq * (qmax + eq);
    const double slope = std::fabs(c1) - err1 - 2 * c2 * limit;
    // Skip when the root's error bound, four times over, is below the gap to the next event.
    if (std::isfinite(err0) && std::isfinite(slope) && slope > 0 && 4 * err0 < gap * slope) return false;
  }
  using R = number::Rational;
  const polynomial::RationalPolynomial c =
      polynomial::orient_polynomial(exact_state(v[0]), exact_state(v[1]), exact_state(v[2]));
  if (c.is_zero()) return false;  // flat for ever: hull_event_is_spurious rebuilds
  std::optional<polynomial::ExactTime> f = polynomial::exact_failure(c, R(0), false);
  if (!f) return false;  // never fails: spurious, hull_event_is_spurious rebuilds
  const R now_r = Traits::to_rational(now_);
  const R next = Traits::to_rational(physics::detail::neighbour(top.time, true)) - now_r;
  if (polynomial::compare(*f, next) <= 0) return false;  // failed by the first T after the event: it stands
  if (!f->is_point) {
    const auto [lo, hi] = polynomial::enclose(*f, R(0));
    if (hi - lo > 0x1p-40 * hi) polynomial::refine(*f, R(hi) * R(0x1p-44));
  }
  // f > next: now_ plus its upper end, rounded, is a T after the event's time.
  T when = T(now_ + Traits::from_double(polynomial::enclose(*f, R(0)).second));
  while (!(top.time < when)) when = physics::detail::neighbour(when, true);
  const VertexId u = tds_.origin(top.slot), w = tds_.target(top.slot);
  if (u != kInfinite && w != kInfinite) {
    const Moving mu = moving(u), mw = moving(w);
    const std::optional<T> tc = contact_time(mu.p, mu.v, mu.r, mw.p, mw.v, mw.r);
    if (tc && T(now_ + *tc) < when) {
      queue_.set({now_ + *tc, EventKind::disc_disc, top.slot, 0});
      ++deferred_events_;
      return true;
    }
  }
  queue_.set({when, EventKind::hull, top.slot, 0});
  ++deferred_events_;
  return true;
}

template <class T>
[[gnu::always_inline]] inline typename Engine<T>::FaceFilterDisc Engine<T>::face_filter_disc(
    VertexId v) const {
  return face_filter_disc_of(moving(v).p, disc_[v].motion, now_, g_);
}

template <class T>
[[gnu::always_inline]] inline bool Engine<T>::face_filter_ccw(const FaceFilterDisc& p,
                                                              const FaceFilterDisc& q,
                                                              const FaceFilterDisc& r) {
  return kinetic::face_filter_ccw(p, q, r);
}

template <class T>
bool Engine<T>::face_proven_ccw(VertexId p, VertexId q, VertexId r) const {
  return face_filter_ccw(face_filter_disc(p), face_filter_disc(q), face_filter_disc(r));
}

template <class T>
bool Engine<T>::flip_leaves_flat_face(HalfEdge h) {
  const HalfEdge g = tds_.twin(h);
  const VertexId u = tds_.origin(h), w = tds_.target(h), a = tds_.apex(h), b = tds_.apex(g);
  const auto proven_ccw = [&](VertexId p, VertexId q, VertexId r) { return face_proven_ccw(p, q, r); };
  const auto decide = [&](auto&& wrong) {
    // The filter cannot tell (a nearly flat new face or turn): decide exactly just after the event.
    const std::vector<degenerate::ExactDisc> d = exact_states();
    polynomial::ExactTime t;
    if (!degenerate_event_time(h, d, t)) return false;  // error_ is set; the caller stops
    const degenerate::JustAfterGeometry geometry(d, t);
    if (wrong(geometry)) return true;
    // Right just after the event, but a new face may turn clockwise a moment later, before
    // T's event for it (finding 14): apply_flip takes the exact failures from here.
    if (!certified_) flip_exact_ = FlipExact{d, t};
    return false;
  };
  if (u == kInfinite || w == kInfinite || a == kInfinite || b == kInfinite) {
    // A hull or spoke flip creates no finite face other than the one whose orientation is
    // the event's own (negated) certificate, but it makes new hull turns at the ends of
    // the new hull edges, and these may fail at the event's very instant (finding 8: a
    // hull vertex crossing the line of a permanently collinear hull chain next to it: at
    // the crossing the turns at the chain's first two discs vanish together, the spoke
    // flip at the first makes the turn at the second reflex just after, and T schedules
    // that second hull event a rounding later, the hull reflex or a face clockwise in
    // between). The new turns as (previous, vertex, next), from the structure before the
    // flip; a permanently flat turn is allowed (a chain's middle vertex), reflex is not.
    // A hull edge flip also turns the two finite faces at its new hull edges into hull
    // edge certificates, which vanish at the same instant when the joining disc and the
    // next one are both on the crossing disc's line (the disc crossing the chain's line
    // outwards: the chain's first two discs join the hull together).
    VertexId turns[4][3];
    int count = 2;
    if (u == kInfinite || w == kInfinite) {
      // Spoke x -> inf with apices na = apex, pb = apex of the twin: x leaves the hull,
      // pb -> na becomes a hull edge.
      const HalfEdge k = w == kInfinite ? h : g;
      const VertexId x = tds_.origin(k), na = tds_.apex(k), pb = tds_.apex(tds_.twin(k));
      if (na == kInfinite || pb == kInfinite || na == pb) return false;
      VertexId na_next = kInfinite, pb_prev = kInfinite;
      tds_.for_each_outgoing(na, [&](HalfEdge s) {
        if (tds_.target(s) == kInfinite) na_next = tds_.apex(s);
      });
      tds_.for_each_outgoing(pb, [&](HalfEdge s) {
        if (tds_.target(s) == kInfinite) pb_prev = tds_.apex(tds_.twin(s));
      });
      if (na_next == kInfinite || pb_prev == kInfinite || na_next == x || pb_prev == x) return false;
      turns[0][0] = pb, turns[0][1] = na, turns[0][2] = na_next;
      turns[1][0] = pb_prev, turns[1][1] = pb, turns[1][2] = na;
    } else {
      // Hull edge s -> e of the finite face (s, e, c): c joins the hull between s and e.
      const HalfEdge f = a == kInfinite ? g : h;
      const VertexId s = tds_.origin(f), e = tds_.target(f), c = tds_.apex(f);
      if (c == kInfinite) return false;
      VertexId s_prev = kInfinite, e_next = kInfinite;
      tds_.for_each_outgoing(s, [&](HalfEdge k) {
        if (tds_.target(k) == kInfinite) s_prev = tds_.apex(tds_.twin(k));
      });
      tds_.for_each_outgoing(e, [&](HalfEdge k) {
        if (tds_.target(k) == kInfinite) e_next = tds_.apex(k);
      });
      if (s_prev == kInfinite || e_next == kInfinite || s_prev == c || e_next == c) return false;
      const VertexId y = tds_.apex(tds_.twin(triangulation::prev(f))), x = tds_.apex(tds_.twin(triangulation::next(f)));
      if (x == kInfinite || y == kInfinite) return false;  // an ear: resolved to the spoke flip
      turns[0][0] = s_prev, turns[0][1] = s, turns[0][2] = c;
      turns[1][0] = c, turns[1][1] = e, turns[1][2] = e_next;
      turns[2][0] = s, turns[2][1] = c, turns[2][2] = y;  // new hull edge s -> c
      turns[3][0] = c, turns[3][1] = e, turns[3][2] = x;  // new hull edge c -> e
      count = 4;
    }
    bool proven = true;
    for (int k = 0; k < count && proven; ++k) proven = proven_ccw(turns[k][0], turns[k][1], turns[k][2]);
    if (!proven && decide([&](const degenerate::JustAfterGeometry& geometry) {
          for (int k = 0; k < count; ++k)
            if (geometry.orient(turns[k][0], turns[k][1], turns[k][2]) == Sign::negative) return true;
          return false;
        }))
      return true;
    // The event's own new turn (s, c, e), or new face (pb, na, x), is the certificate
    // negated, which the filter cannot decide at its own root: in the plain engine T's
    // certificate may be noise there (finding 10), so it is decided exactly; a spurious
    // event rebuilds just after now_, where the rebuilt edges take their exact failures.
    // Certified mode applies an event at its exact failure, where the certificate is
    // negative just after by construction.
    return !certified_ && hull_event_is_spurious(h);
  }
  if (proven_ccw(b, w, a) && proven_ccw(a, u, b)) return false;
  return decide([&](const degenerate::JustAfterGeometry& geometry) {
    return geometry.orient(b, w, a) != Sign::positive || geometry.orient(a, u, b) != Sign::positive;
  });
}

template <class T>
bool Engine<T>::defer_flip_to_exact_failure(HalfEdge h) {
  // Finding 15 (the plain engine's part): discs on two lines, a flip among them whose new
  // faces the filter could not prove, right exactly just after its exact failure F; but T's
  // root came before F (double: 2.1e-14 s, mpfr-256: 5e-76 s), and the next event, a hull
  // event of the same geometric zero, only a little after F, so a state query in between
  // (check_time(), the midpoint) fell before F, where the new diagonal is still illegal. When
  // F comes only after the first T after now_, the flip is re-queued at F rounded up, as
  // defer_hull_event_to_exact_failure re-queues hull events: at F it has failed already and
  // stands. Interior flips only (a hull event's slot is not
  // the flipped edge's); flip_exact_ is set only where the filter could not prove a new face.
  const HalfEdge g = tds_.twin(h);
  const VertexId u = tds_.origin(h), w = tds_.target(h);
  if (u == kInfinite || w == kInfinite || tds_.apex(h) == kInfinite || tds_.apex(g) == kInfinite) return false;
  using R = number::Rational;
  polynomial::ExactTime f = flip_exact_->time;
  const R next = Traits::to_rational(physics::detail::neighbour(now_, true)) - Traits::to_rational(now_);
  if (polynomial::compare(f, next) < 0) return false;  // failed by the first T after now_: the flip stands
  if (!f.is_point) {
    const auto [lo, hi] = polynomial::enclose(f, R(0));
    if (hi - lo > 0x1p-40 * hi) polynomial::refine(f, R(hi) * R(0x1p-44));
  }
  // f >= next: now_ plus its upper end, rounded, is a T after now_.
  T when = T(now_ + Traits::from_double(polynomial::enclose(f, R(0)).second));
  while (!(now_ < when)) when = physics::detail::neighbour(when, true);
  flip_exact_.reset();
  // No contact test: u and w cannot touch before F, the edge being legal until then and
  // illegal just after (touching discs share a regular edge). A contact_time call here also
  // made GCC stop inlining collision_time into schedule_edge (+330 instructions an event).
  queue_.set({when, EventKind::flip, edge_slot(h), 0});
  ++deferred_events_;
  return true;
}

template <class T>
bool Engine<T>::take_exact_failures_after_flip(HalfEdge diagonal) {
  // Finding 14: a flip whose new faces (or hull turns) the filter could not prove, decided
  // exactly just after the event (flip_leaves_flat_face), is right there, but a new face may
  // turn clockwise a moment later: five discs exactly on one line, an impact knocks one off
  // it, and the flip's certificate and the hull events of the knocked disc all vanish where
  // it crosses the line of the others, one geometric zero that each certificate computes
  // with its own rounding (double: thousands of ulps apart; mpfr-256: 1e-74 s). T applied
  // the flip first and its hull events 5.7e-12 s later (double), so a state query in between
  // saw the new face clockwise, in mpfr-256 as in double. So, as after an impact (finding
  // 12), each certificate of the new faces' edges takes its exact failure after the event
  // (rounded up to T) when that comes before T's event for it, and one failing before the
  // first T after now_ leaves no T time at which the flipped triangulation is valid: rebuild
  // (the rebuild moves on to that failure, finding 9).
  FlipExact x = std::move(*flip_exact_);
  flip_exact_.reset();
  using R = number::Rational;
  const R next = Traits::to_rational(physics::detail::neighbour(now_, true)) - Traits::to_rational(now_);
  const HalfEdge g = tds_.twin(diagonal);
  const HalfEdge edges[5] = {diagonal, triangulation::next(diagonal), triangulation::prev(diagonal),
                             triangulation::next(g), triangulation::prev(g)};
  for (const HalfEdge k : edges)
    if (!queue_exact_failure(edge_slot(k), x.discs, &x.time, next))
      return rebuild_after_degenerate_event(triangulation::kNoEdge);
  return true;
}

template <class T>
bool Engine<T>::queue_exact_failure(HalfEdge slot, const std::vector<degenerate::ExactDisc>& d,
                                    const polynomial::ExactTime* from, const number::Rational& next) {
  using R = number::Rational;
  VertexId v[4];
  const EventKind kind = edge_certificate(slot, v);
  const polynomial::RationalPolynomial c =
      kind == EventKind::hull ? polynomial::orient_polynomial(d[v[0]], d[v[1]], d[v[2]])
                              : -polynomial::power_polynomial(d[v[0]], d[v[1]], d[v[2]], d[v[3]]);
  if (c.is_zero()) return true;
  std::optional<polynomial::ExactTime> f;
  if (from == nullptr) {
    f = polynomial::exact_failure(c, R(0), false);
  } else {
    polynomial::ExactTime origin = *from;  // exact_failure_after refines its origin: each certificate from *from
    f = polynomial::exact_failure_after(c, origin, false);
  }
  if (!f) return true;
  // A failure before the first T after now_ leaves no T time at which the triangulation is
  // valid: the caller rebuilds (the rebuild moves on to that failure, finding 9).
  if (polynomial::compare(*f, next) < 0) return false;
  if (!f->is_point) {
    const auto [lo, hi] = polynomial::enclose(*f, R(0));
    if (hi - lo > 0x1p-40 * hi) polynomial::refine(*f, R(hi) * R(0x1p-44));
  }
  // f >= next: now_ plus its upper end, rounded, is a T after now_.
  const T when = T(now_ + Traits::from_double(polynomial::enclose(*f, R(0)).second));
  if (queue_.contains(slot) && !(when < queue_.at(slot).time)) return true;  // T's event (or the contact) first
  queue_.set({when, kind, slot, 0});
  return true;
}

template <class T>
bool Engine<T>::hull_flip_leaves_an_imminent_event(HalfEdge diagonal) {
  // Finding 16: a hull disc x crosses the line of a permanently collinear chain (discs at
  // rest and moving along the line under common gravity: 3, 4, 5 there, x = 2), so at one
  // exact instant F the spoke of x (its turn (4, 2, 3)) and the hull edge 4-2 (apex 5:
  // orient(4, 2, 5)) vanish together, and so does the flip certificate of 4-2 (four
  // collinear centres: the power determinant is 0). T applies the spoke event first, right
  // to the clock's resolution (its exact failure lies before the first T after it), which
  // turns 4-2 into an interior edge whose flip certificate has failed exactly at F; T cannot
  // decide it there and queues a recheck two ulps later (double; 1.9e-76 s in mpfr-256,
  // where F is already past), where the flip comes, and a state query in between
  // (check_time(), the midpoint) sees the new face (5, 4, 2) clockwise. The filter proves
  // the new hull turns, so flip_leaves_flat_face sets no flip_exact_ (finding 14's path).
  // So after a hull or spoke flip whose new faces have an event (or a recheck) queued within
  // 2^-30 max(1, |now_|) of now_ (a simultaneous event of the same instant; T's root errors
  // are far inside that window, as in defer_past_impact), their certificates take their
  // exact failures from the event's exact time as after a flip decided exactly
  // (take_exact_failures_after_flip: one failing before the first T after now_ rebuilds).
  // Off the common path: five queue lookups a hull event, the exact work only when one of
  // them is due at once.
  const double window = 0x1p-30 * std::max(1.0, std::fabs(Traits::to_double(now_)));
  const T horizon = now_ + Traits::from_double(window);
  const HalfEdge g = tds_.twin(diagonal);
  const HalfEdge edges[5] = {diagonal, triangulation::next(diagonal), triangulation::prev(diagonal),
                             triangulation::next(g), triangulation::prev(g)};
  bool imminent = false;
  for (const HalfEdge k : edges) {
    const HalfEdge slot = edge_slot(k);
    if (!queue_.contains(slot)) continue;
    const Event<T>& ev = queue_.at(slot);
    // A recheck counts: T could not separate the certificate from zero that close to now_.
    if ((ev.kind == EventKind::flip || ev.kind == EventKind::hull) && !(horizon < ev.time)) imminent = true;
  }
  if (!imminent) return false;
  std::vector<degenerate::ExactDisc> d = exact_states();
  // The new edge's certificate (a hull edge or a spoke) is the event's own negated: the
  // event's exact time is that certificate's near exact failure, as degenerate_event_time
  // decides it (just after now_ when it failed before now_ or is not near).
  VertexId v[4];
  edge_certificate(edge_slot(diagonal), v);
  const polynomial::RationalPolynomial c = -polynomial::orient_polynomial(d[v[0]], d[v[1]], d[v[2]]);
  polynomial::ExactTime t = polynomial::ExactTime::point(number::Rational(0));
  if (const std::optional<polynomial::ExactTime> f = near_exact_failure(c)) t = *f;
  flip_exact_ = FlipExact{std::move(d), std::move(t)};
  return true;
}

template <class T>
bool Engine<T>::repair_faces_after_impact(std::uint32_t i, std::uint32_t j) {
  // An impact changes the motions of i and j. A face at them that is flat at that very
  // instant (e.g. a disc of a collinear chain bounced back onto the chain's line, or the
  // second wall of a corner undoing the first's transient velocity) may stay flat or turn
  // clockwise without any certificate failing: no edge certificate reads a face's own
  // orientation. Decided as for flips, filter first.
  // The same for the hull turns that read i or j (finding 5): a disc of a permanently
  // collinear hull chain moved off the chain's line leaves the flat hull vertex's spoke
  // certificate exactly 0 at the impact and negative just after, but T's certificate,
  // from positions rounded at now, may read a tiny positive value and fail a few ulps
  // later. Spoke x -> inf with apices a (of x -> inf) and b: the turn (b, x, a).
  const auto for_each_turn = [&](std::uint32_t v, auto&& f) {
    tds_.for_each_outgoing(v, [&](HalfEdge h) {
      if (tds_.target(h) != kInfinite) return;
      const VertexId a = tds_.apex(h), b = tds_.apex(tds_.twin(h));
      f(b, v, a, h);  // v's own turn, then its hull neighbours' turns, which read v; with the spoke
      for (const VertexId x : {a, b})
        tds_.for_each_outgoing(x, [&](HalfEdge k) {
          if (tds_.target(k) == kInfinite) f(tds_.apex(tds_.twin(k)), x, tds_.apex(k), k);
        });
    });
  };
  bool suspect = false;
  const auto scan = [&](std::uint32_t v) {
    // The faces at v are (v, q, r) for v's neighbours q, r in counterclockwise order: each
    // face's r is the next face's q, and the last face's r the first's q. So each disc's
    // filter values are computed once a scan, not once a face it is in (the same values,
    // the same decisions).
    const FaceFilterDisc dv = face_filter_disc(v);
    bool on_hull = false;  // v has a spoke: only then has it (and its hull neighbours) turns to check
    bool batched = false;
#ifdef KINETRI_POWER_AVX2
    if constexpr (std::is_same_v<T, double>) {
      if (detail::have_avx2() && !suspect) {
        // The same faces four at a time, or eight where the CPU has AVX-512 (face_batch.hpp,
        // face_batch_avx512.cpp, the same decision for every input). v's neighbours in counterclockwise order are the ring: entry 0 the target
        // of v's first outgoing half-edge h_0, entry k + 1 the apex of h_k (the target of
        // h_k+1), so that face k is (v, entry k, entry k + 1) and entry d = entry 0 closes
        // it (d: v's degree). A face at the infinite vertex is not counted (its entry reads
        // v's own disc). Degree above kFaceBatchMax: the scalar scan.
        const HalfEdge start = tds_.edge_of(v);
        constexpr std::size_t kMax = detail::kFaceBatchMax;
        Vec2<double> ring_at[kMax + 1];  // the ring's positions at now_ (moving()'s)
        const Vec2<double>* ring_p[kMax + 4];
        const Motion<double>* ring_mo[kMax + 8];
        std::uint64_t infinite = 0;  // bit k: entry k is the infinite vertex (a hull disc's spoke)
        // AVX-512: eight faces a vector, the positions computed in the lanes from the motions
        // (face_batch_avx512.cpp, the same decision); ring_at and ring_p stay unset.
        const bool eight = detail::have_avx512();
        const auto put = [&](std::size_t k, VertexId q) __attribute__((always_inline)) {
          if (q == kInfinite) [[unlikely]] {
            infinite |= std::uint64_t{1} << k;
            q = v;
          }
          const DiscState& s = disc_[q];
          if (!eight) {
            ring_at[k] = s.motion.position_at(now_, g_);
            ring_p[k] = &ring_at[k];
          }
          ring_mo[k] = &s.motion;
        };
        std::size_t d = 0;
        if (start != triangulation::kNoEdge) {
          put(0, tds_.target(start));
          HalfEdge h = start;
          do {
            const HalfEdge ph = triangulation::prev(h);
            if (++d > kMax) break;
            put(d, tds_.origin(ph));
            h = tds_.twin(ph);
          } while (h != start);
        }
        if (d > 0 && d <= kMax) {
          batched = true;
          const std::uint64_t all = (std::uint64_t{1} << d) - 1, finite = ~infinite;
          on_hull = (infinite & all) != 0;
          const std::uint64_t faces = finite & (finite >> 1) & all;  // entry d is entry 0
          // The padding the kernels read: up to entry 8 ceil((d + 1) / 8) - 1 (AVX-512),
          // 4 ceil((d + 1) / 4) - 1 (AVX2).
          bool proven;
          if (eight) {
            for (std::size_t k = d + 1; k < d + 8; ++k) ring_mo[k] = ring_mo[0];
            proven = detail::faces_proven_ccw_avx512(dv, ring_mo, d, faces, now_, g_);
          } else {
            for (std::size_t k = d + 1; k < d + 4; ++k) ring_p[k] = ring_p[0], ring_mo[k] = ring_mo[0];
            proven = detail::faces_proven_ccw_avx2(dv, ring_p, ring_mo, d, faces, now_, g_);
          }
          if (!proven) suspect = true;
        }
      }
    }
#endif
    if (!batched) {
      on_hull = false;
      VertexId first = kInfinite, last = kInfinite;  // the first face's q, the previous face's r
      FaceFilterDisc dfirst{}, dlast{};
      tds_.for_each_outgoing(v, [&](HalfEdge h) {
        const VertexId q = tds_.target(h), r = tds_.apex(h);
        if (q == kInfinite) on_hull = true;
        if (suspect || q == kInfinite || r == kInfinite) return;
        const FaceFilterDisc dq = q == last ? dlast : face_filter_disc(q);
        if (first == kInfinite) first = q, dfirst = dq;
        const FaceFilterDisc dr = r == first ? dfirst : face_filter_disc(r);
        last = r, dlast = dr;
        if (!face_filter_ccw(dv, dq, dr)) suspect = true;
      });
    }
    if (!suspect && on_hull)
      for_each_turn(v, [&](VertexId p, VertexId x, VertexId q, HalfEdge) {
        if (!suspect && !face_proven_ccw(p, x, q)) suspect = true;
      });
  };
  scan(i);
  if (j != i) scan(j);
  if (!suspect) return true;
  const std::vector<degenerate::ExactDisc> d = exact_states();
  polynomial::ExactTime t;
  if (!degenerate_event_time(triangulation::kNoEdge, d, t)) return false;
  degenerate::JustAfterGeometry geometry(d, t);
  bool flat = false;
  // The edges whose certificates guard a face or turn the filter could not prove (its three
  // edges' for a face, the spoke for a turn): the candidates of finding 12 below.
  std::vector<HalfEdge> unproven;
  const auto exact_scan = [&](std::uint32_t v) {
    tds_.for_each_outgoing(v, [&](HalfEdge h) {
      const VertexId p = tds_.origin(h), q = tds_.target(h), r = tds_.apex(h);
      if (flat || q == kInfinite || r == kInfinite || face_proven_ccw(p, q, r)) return;
      if (geometry.orient(p, q, r) != Sign::positive) flat = true;
      else unproven.insert(unproven.end(), {h, triangulation::next(h), triangulation::prev(h)});
    });
    // A hull turn may be flat for ever (the chain's middle vertex); reflex is the failure.
    for_each_turn(v, [&](VertexId p, VertexId x, VertexId q, HalfEdge spoke) {
      if (flat || face_proven_ccw(p, x, q)) return;
      if (geometry.orient(p, x, q) == Sign::negative) flat = true;
      else unproven.push_back(spoke);
    });
  };
  exact_scan(i);
  if (j != i) exact_scan(j);
  if (flat) return rebuild_after_degenerate_event(triangulation::kNoEdge);
  if (certified_) return true;
  // Finding 12: every face and turn is right just after the impact, but one the filter
  // could not prove may fail exactly a few ulps later, before T's event for it: the impact
  // leaves a disc of a collinear chain off the chain's line by the rounding of its new
  // position, on the convex side, moving out; T's certificate, from that rounded state,
  // fails later than the exact one (double: 32 ulps of the clock after the impact, the exact
  // crossing within 16), and a state query in between sees the hull reflex or a face
  // clockwise, in mpfr-256 as in double. So each certificate guarding such a face or turn takes its exact failure
  // (rounded up to T) when that comes before T's event for it, as after a rebuild
  // (finding 7). A failure before the first T after now_ leaves no T time at which the
  // triangulation is valid: rebuild (the rebuild moves on to that failure, finding 9).
  using R = number::Rational;
  const R now_r = Traits::to_rational(now_);
  const R next = Traits::to_rational(physics::detail::neighbour(now_, true)) - now_r;
  for (const HalfEdge k : unproven)
    if (!queue_exact_failure(edge_slot(k), d, nullptr, next)) return rebuild_after_degenerate_event(triangulation::kNoEdge);
  return true;
}

template <class T>
bool Engine<T>::rebuild_after_degenerate_event(HalfEdge h) {
  std::vector<degenerate::ExactDisc> d = exact_states();
  polynomial::ExactTime t;
  if (!degenerate_event_time(h, d, t)) return false;
  const std::string at = " at t = " + hexfloat(now_) + " (" + std::to_string(Traits::to_double(now_)) + ")";
  polynomial::ExactTime t_event = t;
  const std::vector<degenerate::ExactDisc> exact = std::move(d);
  // The triangulation of just after the exact time `when` (relative to now_) into tds_.
  const auto build_at = [&](const polynomial::ExactTime& when) {
    triangulation::Tds rebuilt;
    const degenerate::JustAfterGeometry geometry(exact, when);
    const triangulation::BuildResult built = triangulation::build_incremental(rebuilt, geometry);
    // Non-overlapping discs are never redundant, and a set that was two-dimensional cannot be
    // collinear on an open interval of time (its orientations are polynomials); the sphere
    // triangulation of n discs then has 2n - 2 faces, as the current one does.
    if (!built.ok || built.dimension != 2 || !built.hidden.empty() || rebuilt.face_capacity() != tds_.face_capacity()) {
      error_ = "degenerate event" + at + ": rebuilding the triangulation failed (" +
               (built.ok ? std::string(built.dimension != 2 ? "the discs are collinear" : "a disc is hidden") : built.error) +
               ")";
      return false;
    }
    tds_ = std::move(rebuilt);
    return true;
  };
  for (std::uint32_t s = 0; s < wall_slot0_; ++s) queue_.erase(s);
  if (!build_at(t_event)) return false;
  if (!certified_) {
    // The plain engine's state is observed only at times of T: the triangulation it holds
    // after the event must be the one of the first T after now_. When a certificate of the
    // rebuilt triangulation fails exactly before that time, the triangulation of just
    // after the event lives less than one ulp of the clock, no T time sees it valid, and
    // the next state query (check_time() is the first T after now_ when the next event is
    // there) sees a face clockwise or the hull reflex. That happens when an impact leaves
    // a disc of a permanently collinear chain off the chain's line by the rounding of its
    // new position, moving back across it, and the crossing takes less than one ulp of the
    // clock: positions ~2^-13 rounded to 2^-66, crossing at relative speed 2^-17, the clock
    // at 73 with ulp 2^-46 (finding 9, the same ratio in every precision, so mpfr-256 fails
    // alike). So the event's time moves on to the first such failure and the triangulation
    // is rebuilt just after it, until none fails before the next T (a few rounds at most:
    // each moves strictly later, to an exact failure of a sub-ulp interval; after 8 the run
    // goes on with the last one, counted in degenerate_round_limits()).
    const number::Rational now_r = Traits::to_rational(now_);
    const number::Rational next = Traits::to_rational(physics::detail::neighbour(now_, true)) - now_r;
    for (int round = 0;; ++round) {
      std::optional<polynomial::ExactTime> first;
      tds_.for_each_edge([&](HalfEdge k) {
        VertexId v[4];
        const EventKind kind = edge_certificate(edge_slot(k), v);
        const polynomial::RationalPolynomial c =
            kind == EventKind::hull ? polynomial::orient_polynomial(exact[v[0]], exact[v[1]], exact[v[2]])
                                    : -polynomial::power_polynomial(exact[v[0]], exact[v[1]], exact[v[2]], exact[v[3]]);
        if (c.is_zero()) return;
        polynomial::ExactTime from = t_event;
        std::optional<polynomial::ExactTime> f = polynomial::exact_failure_after(c, from, false);
        if (!f || polynomial::compare(*f, next) >= 0) return;
        if (!first || polynomial::compare(*f, *first) < 0) first = std::move(f);
      });
      if (!first) break;
      if (round == 8) {
        // Each round moves strictly later within one ulp of the clock; when 8 do not settle,
        // the run goes on with the last rebuild (valid just after its exact time, so a T
        // time within the ulp may see it invalid: a transient violation, the rounding
        // policy's) and counts it. Stopping here would end runs that are fine afterwards:
        // data/scenes/grid.json in double reaches it at t = 0.9636 and its 1000 events pass
        // every check (DegenerateHull.RoundLimitOnTheGridSceneIsCountedAndTheRunGoesOn).
        ++degenerate_round_limits_;
        break;
      }
      t_event = std::move(*first);
      if (!build_at(t_event)) return false;
    }
  }
  if (certified_) exact_cache_.clear();  // its exact times belong to the old edges
  ++degenerate_rebuilds_;
  // Every certificate is now positive just after the event or identically zero; in T's
  // arithmetic at now_ it may still read negative (the event's own rounding), so each is
  // sought after it turns valid, as a flip's new diagonal is.
  tds_.for_each_edge([&](HalfEdge k) { schedule(k, true); });
  if constexpr (std::is_same_v<T, double>) {
    if (certified_ && event_w_ > 0) {
      // The rebuilt triangulation is that of just after the event's exact time F, but the
      // clock is the event's lower end, up to 2^-25 relative before F (docs/certified.md
      // 2a). When the next event of the same instant has a tight lower end just below F
      // (findings 5 (b), (e): every centre collinear at once, several events at F), a state
      // query between the two, at check_time(), would see the triangulation of after F at a
      // time before it, where its faces are clockwise. So the clock moves on to F rounded
      // down, as a recheck moves it: every queued event's exact time is >= F, the one of
      // the event applied, so nothing is skipped, and a lower end may lie behind the clock.
      const number::Rational at(now_);
      const double lo = detail::exact_time_rounded_down(t_event, now_);
      if (now_ < lo) {
        if (event_exact_) event_exact_ = polynomial::shifted(*event_exact_, at - number::Rational(lo));
        now_ = lo;
        ++stamp_;
        event_w_ = certified::next_up(event_upper_ - now_);  // still > 0: F is decided as before
      }
    }
  }
  if (!certified_) {
    // The plain engine's certificates at a degenerate instant are rounding noise, so a
    // rebuilt edge takes its exact failure after the event (rounded up), or its contact if
    // earlier, instead of T's event, when T's is not the same up to the window
    // 2^-20 max(1, |now_|):
    // - one that reads "fails now" although it is exactly positive just after the event
    //   would flip at once, find the same degeneracy and rebuild the same triangulation,
    //   for ever;
    // - one that is exactly positive just after the event but fails a rounding-sized time
    //   later (finding 7: an impact leaves a disc of a collinear chain off the chain's line
    //   by the rounding of its new position, on the inner side, moving out: the rebuilt
    //   hull edge over it fails ~1e-15 later) is missed by T's "just flipped" search, which
    //   takes that root for the event's own;
    // - the orientation of discs collinear only up to T's rounding (finding 10: impacts
    //   along a chain's line give velocities off it by rounding) is a polynomial at T's
    //   noise level: its exact failure, 2e-5 s after the event in mpfr-256, is no root of
    //   T's certificate, which had no event before it.
    // Earlier only failures within the window were taken exactly (findings 5 (c), 7), which
    // left the third case to T. A T event that agrees with the exact failure up to the
    // window, or comes earlier, stands: the event sequence of a rebuild without noise
    // certificates (default.json has one at t = 0.263) is unchanged.
    const double window = 0x1p-20 * std::max(1.0, std::fabs(Traits::to_double(now_)));
    tds_.for_each_edge([&](HalfEdge k) {
      const HalfEdge slot = edge_slot(k);
      // T's event for the slot, if any: a pointer into the queue, read only before this
      // lambda changes the queue (the queue_.set / erase at its end). (A std::optional copy
      // made GCC warn -Wmaybe-uninitialized on its time, a false positive.)
      const Event<T>* const ev = queue_.contains(slot) ? &queue_.at(slot) : nullptr;
      const bool fails_now = ev && (ev->kind == EventKind::flip || ev->kind == EventKind::hull) &&
                             ev->data == 0 && !(now_ < ev->time);
      VertexId v[4];
      const EventKind kind = edge_certificate(slot, v);
      const polynomial::RationalPolynomial c =
          kind == EventKind::hull ? polynomial::orient_polynomial(exact[v[0]], exact[v[1]], exact[v[2]])
                                  : -polynomial::power_polynomial(exact[v[0]], exact[v[1]], exact[v[2]], exact[v[3]]);
      polynomial::ExactTime from = t_event;
      std::optional<polynomial::ExactTime> f =
          c.is_zero() ? std::nullopt : polynomial::exact_failure_after(c, from, false);
      if (!fails_now) {
        if (!f) return;  // T's event stands (a spurious hull event is caught when it comes)
        const double hi = polynomial::enclose(*f, number::Rational(0)).second;
        // T agrees with the exact failure up to the window: its event stands (a rounding of
        // an ordinary certificate; this keeps the event sequence of scenes whose rebuilds
        // have no noise certificates, e.g. default.json's).
        if (hi > window && ev && Traits::to_double(T(ev->time - now_)) - hi <= window) return;
      }
      std::optional<T> when;
      if (f) {
        // Narrow the root when bisection left it wide (it is usually a bracket of doubles),
        // then take now_ plus its upper end, rounded. Several exact
        // events of one instant can lie within an ulp of now_ (finding 5 (c): five centres
        // collinear again, each crossing a few 1e-16 apart): a failure less than half an
        // ulp after now_ would round to now_ itself, flip "now", and its degenerate event
        // time, decided from now_, would lie before this rebuild's: the triangulation of
        // just after now_, whose certificates fail at this rebuild's time, rebuilt, and so
        // on for ever at one instant. So the event goes to the first T after now_ at least
        // (f > now_: every certificate is positive just after the event, at or after now_).
        if (!f->is_point) {
          const auto [lo, hi] = polynomial::enclose(*f, number::Rational(0));
          if (hi - lo > 0x1p-40 * hi) polynomial::refine(*f, number::Rational(hi) * number::Rational(0x1p-44));
        }
        double up = std::max(polynomial::enclose(*f, number::Rational(0)).second,
                             std::numeric_limits<double>::denorm_min());
        when = T(now_ + Traits::from_double(up));
        while (!(now_ < *when)) {
          up *= 2;
          when = T(now_ + Traits::from_double(up));
        }
        if (!fails_now && ev && !(*when < ev->time)) return;  // T's own event comes first
      }
      const VertexId u = tds_.origin(slot), w = tds_.target(slot);
      if (u != kInfinite && w != kInfinite) {
        const Moving mu = moving(u), mw = moving(w);
        const std::optional<T> tc = contact_time(mu.p, mu.v, mu.r, mw.p, mw.v, mw.r);
        if (tc && (!when || T(now_ + *tc) < *when)) {
          queue_.set({now_ + *tc, EventKind::disc_disc, slot, 0});
          return;
        }
      }
      if (when) queue_.set({*when, kind, slot, 0});
      else queue_.erase(slot);
    });
  }
  return true;
}

}  // namespace kinetri::kinetic
