// An exact recount of the engine's event decisions, independent of the engine's own exact
// code: every holder's certificate is rebuilt from the engine's state (doubles converted
// exactly; trajectories followed exactly) as a polynomial in absolute time, its event
// decided with CGAL's algebraic kernel (not the engine's Sturm sequences), and every
// popped event is checked to be the exact earliest of all holders, of the right kind,
// and (certified mode) not later than its exact time.
//
// Shadow rule: after each step, the holders whose schedule changed (the queue's change
// log) are recomputed from the engine's state at its new time; the others keep their
// exact event, since nothing they read changed. The edge a flip creates is recognized as
// the one edge that was not in the triangulation before the step (its certificate is
// sought after it turns valid, as the engine does).
#pragma once

#include <CGAL/Algebraic_kernel_d_1.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Gmpz.h>

#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "kinetri/kinetic/engine.hpp"
#include "kinetri/polynomial/certificates.hpp"

namespace kinetri::certified_test {

using number::Rational;
using RPoly = polynomial::Polynomial<Rational>;
using Kernel = CGAL::Algebraic_kernel_d_1<CGAL::Gmpz>;
using Algebraic = Kernel::Algebraic_real_1;
using Bound = Kernel::Bound;

inline const Kernel& kernel() {
  static const Kernel k;
  return k;
}
inline Bound to_bound(const Rational& q) { return Bound(q.backend().data()); }

/// p with its denominators cleared (same roots).
inline Kernel::Polynomial_1 integer_polynomial(const RPoly& p) {
  using Integer = boost::multiprecision::number<boost::multiprecision::gmp_int, boost::multiprecision::et_off>;
  Integer l = 1;
  for (int i = 0; i <= p.degree(); ++i) l = boost::multiprecision::lcm(l, Integer(denominator(p[i])));
  std::vector<CGAL::Gmpz> coeffs;
  for (int i = 0; i <= p.degree(); ++i)
    coeffs.emplace_back((Integer(numerator(p[i])) * (l / Integer(denominator(p[i])))).backend().data());
  return Kernel::Polynomial_1(coeffs.begin(), coeffs.end());
}

inline Algebraic point(const Rational& q) { return kernel().construct_algebraic_real_1_object()(to_bound(q)); }
inline int cmp(const Algebraic& a, const Algebraic& b) {
  const CGAL::Comparison_result c = kernel().compare_1_object()(a, b);
  return c == CGAL::SMALLER ? -1 : c == CGAL::LARGER ? 1 : 0;
}

/// Real roots of p (not zero) with multiplicities, increasing.
inline std::vector<std::pair<Algebraic, int>> roots_of(const RPoly& p) {
  std::vector<std::pair<Algebraic, int>> roots;
  if (p.degree() <= 0) return roots;
  kernel().solve_1_object()(integer_polynomial(p), std::back_inserter(roots));
  std::sort(roots.begin(), roots.end(), [](const auto& a, const auto& b) { return cmp(a.first, b.first) < 0; });
  return roots;
}

/// Sign of p at an algebraic time, and just after it (the first nonzero derivative).
inline Sign sign_at(const RPoly& p, const Algebraic& t) {
  if (p.is_zero()) return Sign::zero;
  if (p.degree() == 0) return number::sign_of(p[0]);
  const CGAL::Sign s = kernel().sign_at_1_object()(integer_polynomial(p), t);
  return s == CGAL::NEGATIVE ? Sign::negative : s == CGAL::POSITIVE ? Sign::positive : Sign::zero;
}
inline Sign sign_after(RPoly p, const Algebraic& t) {
  while (!p.is_zero()) {
    const Sign s = sign_at(p, t);
    if (s != Sign::zero) return s;
    p = p.derivative();
  }
  return Sign::zero;
}

/// The first time >= t0 at which p turns negative (first_failure's semantics); with
/// `after_turning_valid` and p < 0 just after t0, the first one after p turns positive.
inline std::optional<Algebraic> failure(const RPoly& p, const Algebraic& start, bool after_turning_valid) {
  if (p.is_zero()) return std::nullopt;
  const Sign s = sign_after(p, start);
  if (s == Sign::negative && !after_turning_valid) return start;
  bool skip = s == Sign::negative;  // the first odd root turns it valid
  for (const auto& [r, m] : roots_of(p)) {
    if (cmp(r, start) <= 0 || m % 2 == 0) continue;
    if (skip) {
      skip = false;
      continue;
    }
    return r;
  }
  return std::nullopt;
}
inline std::optional<Algebraic> failure(const RPoly& p, const Rational& t0, bool after_turning_valid) {
  return failure(p, point(t0), after_turning_valid);
}

/// A disc's exact trajectory minus the common free fall g t^2 / 2 (linear in absolute
/// time t; differences between discs are those of the real trajectories).
struct Linear {
  Rational x, y, vx, vy, r;
};

/// An event's exact time and what it is.
struct ExactEvent {
  kinetic::EventKind kind;
  std::uint32_t data;
  Algebraic time;
  double approx_lo, approx_hi;  // doubles enclosing time
};

struct Report {
  std::uint64_t events = 0, recomputed = 0;
  std::uint64_t inversions = 0;   // a holder's exact event strictly before the popped one
  std::uint64_t tie_order = 0;    // an exactly simultaneous one popped in the wrong (kind, slot) order
  std::uint64_t wrong_kind = 0;   // popped as the wrong kind (or wall) for its holder
  std::uint64_t spurious = 0;     // popped although its holder has no exact event
  std::uint64_t late = 0;         // the clock passed the popped event's exact time
  double max_time_error = 0;      // |clock - exact time| / max(1, |exact time|)
  double max_error_by_kind[4] = {0, 0, 0, 0};  // the same per EventKind
  std::string first_problem;  // the first inversion, wrong kind or spurious event
  std::string first_late;
  std::string summary() const {
    std::ostringstream o;
    o << events << " events, " << recomputed << " holders recomputed: inversions " << inversions << ", tie order "
      << tie_order << ", wrong kind " << wrong_kind << ", spurious " << spurious << ", late " << late
      << ", max time error " << max_time_error << " (flip " << max_error_by_kind[0] << ", hull " << max_error_by_kind[1]
      << ", disc-disc " << max_error_by_kind[2] << ", wall " << max_error_by_kind[3] << ")";
    return o.str();
  }
  bool clean() const { return inversions == 0 && tie_order == 0 && wrong_kind == 0 && spurious == 0 && late == 0; }
};

class Recount {
 public:
  explicit Recount(kinetic::Engine<double>& engine) : e_(engine) {
    const std::size_t slots = e_.queue().slots();
    shadow_.resize(slots);
    pair_of_.assign(slots, kNoPair);
    const Algebraic start = point(Rational(e_.now()));
    for (std::uint32_t s = 0; s < slots; ++s) {
      refresh(s, false, start);
      if (e_.has_triangulation() && s < e_.wall_slot_base()) {
        pair_of_[s] = current_pair(s);
        if (pair_of_[s] != kNoPair) edges_.insert(pair_of_[s]);
      }
    }
    e_.set_queue_log(&log_);
  }
  ~Recount() { e_.set_queue_log(nullptr); }
  Recount(const Recount&) = delete;
  Recount& operator=(const Recount&) = delete;

  /// Checks the event just processed (call from the engine's observer), then brings the
  /// shadow up to date.
  void check(const kinetic::Event<double>& popped) {
    ++report_.events;
    const std::optional<ExactEvent>& mine = shadow_[popped.slot];
    std::ostringstream why;
    if (!mine) {
      ++report_.spurious;
      why << "event " << report_.events << ": " << kinetic::to_string(popped.kind) << " of slot " << popped.slot
          << " at " << popped.time << " but its holder has no exact event";
    } else {
      if (mine->kind != popped.kind || (popped.kind == kinetic::EventKind::disc_wall && mine->data != popped.data)) {
        ++report_.wrong_kind;
        why << "event " << report_.events << ": slot " << popped.slot << " popped as " << kinetic::to_string(popped.kind)
            << " but exactly it is " << kinetic::to_string(mine->kind) << " (data " << mine->data << ")";
      }
      bool inverted = false;
      for (std::uint32_t s = 0; s < shadow_.size(); ++s) {
        if (s == popped.slot || !shadow_[s]) continue;
        const ExactEvent& other = *shadow_[s];
        if (other.approx_lo > mine->approx_hi) continue;  // certainly later
        const int c = other.approx_hi < mine->approx_lo ? -1 : cmp(other.time, mine->time);
        if (c < 0 && !inverted) {
          inverted = true;
          ++report_.inversions;
          if (why.str().empty())
            why << "event " << report_.events << ": popped " << kinetic::to_string(popped.kind) << " slot " << popped.slot
                << " (exact ~" << mine->approx_lo << ") but slot " << s << " (" << kinetic::to_string(other.kind)
                << ", exact ~" << other.approx_lo << ") is earlier";
        }
        if (c == 0 && (other.kind < mine->kind || (other.kind == mine->kind && s < popped.slot))) ++report_.tie_order;
      }
      const Rational now(e_.now());
      if (cmp(mine->time, point(now)) < 0) {
        // Rounding's ulp for double; a violation of the clock invariant in certified mode.
        ++report_.late;
        if (report_.first_late.empty())
          report_.first_late = "event " + std::to_string(report_.events) + ": clock " + std::to_string(e_.now()) +
                               " is past the exact time";
      }
      const double t = 0.5 * (mine->approx_lo + mine->approx_hi);
      const double err = std::fabs(e_.now() - t) / std::max(1.0, std::fabs(t));
      report_.max_time_error = std::max(report_.max_time_error, err);
      double& by_kind = report_.max_error_by_kind[static_cast<int>(popped.kind)];
      by_kind = std::max(by_kind, err);
    }
    if (report_.first_problem.empty()) report_.first_problem = why.str();
    // The edge a flip created: a pair that was not an edge before the step.
    std::vector<std::uint32_t> changed = log_;
    log_.clear();
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    std::unordered_set<std::uint64_t> created;
    if (e_.has_triangulation()) {
      for (std::uint32_t s : changed)
        if (s < e_.wall_slot_base()) {
          const std::uint64_t p = current_pair(s);
          if (p != kNoPair && !edges_.count(p)) created.insert(p);
        }
      for (std::uint32_t s : changed)
        if (s < e_.wall_slot_base() && pair_of_[s] != kNoPair) edges_.erase(pair_of_[s]);
      for (std::uint32_t s : changed)
        if (s < e_.wall_slot_base()) {
          pair_of_[s] = current_pair(s);
          if (pair_of_[s] != kNoPair) edges_.insert(pair_of_[s]);
        }
    }
    // The holders the event rescheduled are decided from its exact time (just after it);
    // those a recheck in the same step rescheduled have no failure before it either.
    const Algebraic from = mine ? mine->time : point(Rational(e_.now()));
    for (std::uint32_t s : changed) {
      const bool just_flipped =
          e_.has_triangulation() && s < e_.wall_slot_base() && created.count(current_pair(s)) > 0;
      refresh(s, just_flipped, from);
    }
  }

  const Report& report() const { return report_; }

 private:
  static constexpr std::uint64_t kNoPair = ~std::uint64_t(0);
  using VertexId = triangulation::VertexId;

  /// The edge held by slot s now (canonical half-edge of a live face), as a vertex pair.
  std::uint64_t current_pair(std::uint32_t s) const {
    const triangulation::Tds& t = e_.tds();
    if (!t.face_alive(triangulation::face_of(s)) || !(s < t.twin(s))) return kNoPair;
    const VertexId u = t.origin(s), w = t.target(s);
    return (static_cast<std::uint64_t>(std::min(u, w)) << 32) | std::max(u, w);
  }

  Linear linear(std::uint32_t i) const {
    const kinetic::Motion<double>& m = e_.motion(i);
    const Rational g_x(e_.gravity().x), g_y(e_.gravity().y), tr(m.t_ref);
    const Rational vx(m.vx), vy(m.vy);
    // x + vx (t - tr) + g/2 (t - tr)^2 - g/2 t^2 = (x - vx tr + g tr^2 / 2) + (vx - g tr) t.
    return {Rational(m.x) - vx * tr + g_x * tr * tr / 2, Rational(m.y) - vy * tr + g_y * tr * tr / 2, vx - g_x * tr,
            vy - g_y * tr, Rational(e_.radius(i))};
  }
  static polynomial::MovingDisc<Rational> as_moving(const Linear& l) { return {l.x, l.y, l.vx, l.vy, l.r}; }

  std::optional<Algebraic> contact(std::uint32_t i, std::uint32_t j, const Algebraic& t0) const {
    const Linear a = linear(i), b = linear(j);
    const RPoly q = polynomial::contact_polynomial(as_moving(a), as_moving(b));  // absolute time
    if (sign_at(q.derivative(), t0) != Sign::negative) return std::nullopt;    // receding
    if (sign_at(q, t0) != Sign::positive) return t0;                           // touching: now
    if (q[1] * q[1] - 4 * q[2] * q[0] < 0) return std::nullopt;                // missing
    // Positive at t0 and decreasing: both roots are after t0; the smaller one (a graze:
    // the double root).
    return roots_of(q).front().first;
  }

  std::optional<Algebraic> wall(std::uint32_t i, std::uint32_t k, const Algebraic& t0) const {
    const kinetic::Motion<double>& m = e_.motion(i);
    const bool x_axis = k < 2;
    const Rational g(x_axis ? e_.gravity().x : e_.gravity().y), tr(m.t_ref);
    const Rational p(x_axis ? m.x : m.y), v(x_axis ? m.vx : m.vy), r(e_.radius(i));
    // Position p + v (t - tr) + g/2 (t - tr)^2 in absolute t.
    const RPoly pos{p - v * tr + g * tr * tr / 2, v - g * tr, g / 2};
    const Rational far(x_axis ? e_.config().width : e_.config().height);
    const RPoly gap = k % 2 == 0 ? pos - RPoly::constant(r) : RPoly::constant(far - r) - pos;
    const Sign c0 = sign_at(gap, t0);
    if (g == 0 && c0 == Sign::positive) {
      if (!(gap[1] < 0)) return std::nullopt;
      return point(gap[0] / -gap[1]);
    }
    if (c0 == Sign::positive) return failure(gap, t0, false);
    if (sign_after(gap.derivative(), t0) == Sign::negative) return t0;
    return failure(gap, t0, true);
  }

  std::optional<ExactEvent> event_of(std::uint32_t s, bool just_flipped, const Algebraic& now) {
    using kinetic::EventKind;
    std::optional<Algebraic> t;
    EventKind kind = EventKind::disc_disc;
    std::uint32_t data = 0;
    if (s >= e_.wall_slot_base()) {
      const std::uint32_t i = s - e_.wall_slot_base();
      if (i >= e_.size()) return std::nullopt;
      for (std::uint32_t k = 0; k < 4; ++k) {
        const std::optional<Algebraic> w = wall(i, k, now);
        if (w && (!t || cmp(*w, *t) < 0)) {
          t = w;
          data = k;
        }
      }
      kind = EventKind::disc_wall;
    } else if (!e_.has_triangulation()) {
      if (s >= e_.pairs().size()) return std::nullopt;
      t = contact(e_.pairs()[s].first, e_.pairs()[s].second, now);
    } else {
      if (current_pair(s) == kNoPair) return std::nullopt;
      const triangulation::Tds& tds = e_.tds();
      const VertexId u = tds.origin(s), w = tds.target(s), a = tds.apex(s), b = tds.apex(tds.twin(s));
      const VertexId inf = triangulation::kInfinite;
      RPoly cert;
      if (u == inf || w == inf) {
        const VertexId x = u == inf ? w : u, p = u == inf ? a : b, q = u == inf ? b : a;
        cert = polynomial::orient_polynomial(as_moving(linear(p)), as_moving(linear(x)), as_moving(linear(q)));
        kind = EventKind::hull;
      } else if (a == inf || b == inf) {
        cert = b == inf ? polynomial::orient_polynomial(as_moving(linear(u)), as_moving(linear(w)), as_moving(linear(a)))
                        : polynomial::orient_polynomial(as_moving(linear(w)), as_moving(linear(u)), as_moving(linear(b)));
        kind = EventKind::hull;
      } else {
        cert = -polynomial::power_polynomial(as_moving(linear(u)), as_moving(linear(w)), as_moving(linear(a)),
                                             as_moving(linear(b)));
        kind = EventKind::flip;
      }
      t = failure(cert, now, just_flipped);
      if (u != inf && w != inf) {
        const std::optional<Algebraic> c = contact(u, w, now);
        if (c && (!t || cmp(*c, *t) < 0)) {
          t = c;
          kind = EventKind::disc_disc;
        }
      }
    }
    if (!t) return std::nullopt;
    const auto [lo, hi] = kernel().approximate_relative_1_object()(*t, 40);
    return ExactEvent{kind, data, *t, CGAL::to_interval(lo).first, CGAL::to_interval(hi).second};
  }

  void refresh(std::uint32_t s, bool just_flipped, const Algebraic& from) {
    ++report_.recomputed;
    shadow_[s] = event_of(s, just_flipped, from);
  }

  kinetic::Engine<double>& e_;
  std::vector<std::optional<ExactEvent>> shadow_;
  std::vector<std::uint64_t> pair_of_;
  std::unordered_set<std::uint64_t> edges_;
  std::vector<std::uint32_t> log_;
  Report report_;
};

}  // namespace kinetri::certified_test
