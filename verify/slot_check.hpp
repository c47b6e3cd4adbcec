// One certificate holder (an edge slot or a wall slot of the engine's queue) checked
// exactly: the exact certificates of the slot, built from the engine's state converted
// exactly (dyadic), against what the engine queued for it. Not a template: the number
// type only enters through the dyadic values (shadow_verifier.hpp does the conversion).
//
// A slot has components, in the engine's tie order: an edge its flip (or hull)
// certificate and then its contact, a wall slot the four walls. Each component has an
// exact reference time, with the engine's semantics decided exactly:
//  * first_failure: the first t >= now with p < 0 just after t (now if p < 0 just after
//    now; even roots are touches, no failure);
//  * after_turning_valid: for an edge created by a flip at now, the first failure after p
//    turns positive (if p > 0 just after now: first_failure);
//  * contact: |d + dv s|^2 - sigma^2: approaching and touching or overlapping now, now;
//    approaching and meeting, the smaller root (a grazing double root counts); else never;
//  * wall: the gap to a static wall: positive now, first_failure; touching or past it and
//    approaching, now; receding, after_turning_valid (the engine's wall_contact_time).
// The slot's exact event is the earliest component (ties to the first). The engine's
// queue claims one of: nothing (no component ever fires), an event (that component fires
// at t_q, none earlier), or a recheck at B (no component fires before B).
//
// Claims are first proved cheaply and exactly: signs of p at dyadic times around t_q
// (k = 1, 8, 64, ... 2^21 units in the last place of T), then bisection by signs until
// the error |t_q - t| is known to 25%; Descartes' rule of signs (with bisection) for "no
// root in (0, lo)"; closed forms for degree <= 2. A claim that cannot be proved this way
// (a root more than 2^21 ulps off, a touch, a tie, a missed or spurious root) is decided
// by CGAL's algebraic kernel: exact roots in the absolute time, compared exactly.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "kinetri/kinetic/event_queue.hpp"
#include "verify/dyadic.hpp"
#include "verify/exact_roots.hpp"

namespace kinetri::verify {

enum class Mode : std::uint8_t { first_failure, after_turning_valid, contact, wall };

struct Component {
  kinetic::EventKind kind = kinetic::EventKind::flip;
  std::uint32_t data = 0;  // the wall index of a wall component
  Mode mode = Mode::first_failure;
  DyPoly poly;  // in s = t - now; valid (apart) while positive
  bool check_predicate = true;
};

/// A component's semantics decided at now (exactly, or by the filter when it can).
enum class Resolved { never, now, first_failure, after_turning_valid, contact_root, contact_double };
Resolved resolve(const Component& c);

/// An exact time: never (+infinity), a rational, or an algebraic number.
class ExactTime {
 public:
  static ExactTime never() { return ExactTime(); }
  static ExactTime rational(const Rational& q);
  static ExactTime algebraic(const ExactRoot& r);
  bool finite() const { return kind_ != Kind::never; }
  /// Doubles lo <= t <= hi.
  std::pair<double, double> bounds() const;
  /// An enclosure [lo, hi] as rationals with hi - lo <= 2^-bits |t| (a point if rational).
  std::pair<Rational, Rational> approximate(int bits) const;
  /// Sign of (this - other), +infinity equal to itself.
  friend int compare(const ExactTime& a, const ExactTime& b);
  int compare(const Rational& q) const;
  /// The time as an algebraic number (finite times only).
  ExactRoot root() const;

 private:
  enum class Kind { never, rational, algebraic } kind_ = Kind::never;
  Rational q_;
  std::shared_ptr<ExactRoot> root_;
};

/// A time known exactly, or only enclosed in [lo, hi] (rationals, absolute; a moving-wall
/// contact: not algebraic, enclosed by MPFI, verify/wall_roots_certified.hpp).
struct BoundedTime {
  std::optional<ExactTime> exact;
  Rational lo, hi;
  static BoundedTime of(const ExactTime& t) { return {t, Rational(0), Rational(0)}; }
  static BoundedTime enclosed(const Rational& lo, const Rational& hi) { return {std::nullopt, lo, hi}; }
};
/// compare() of times the enclosures cannot order (they overlap): neither earlier nor tied.
inline constexpr int kUndecided = 2;
/// Sign of (a - b), exact where both are exact; with an enclosure, -1 or 1 when it lies
/// wholly on one side, 0 for equal points, kUndecided otherwise.
int compare(const BoundedTime& a, const BoundedTime& b);

/// The exact reference time of a component, in absolute time, by the algebraic kernel.
ExactTime exact_time(const Component& c, const Dyadic& now);

/// The same, with the semantics decided at `from` (an exact time >= now) instead of now:
/// certified mode decides the slots an event reschedules from that event's exact time,
/// which may lie after the clock (docs/certified.md section 2).
ExactTime exact_time_from(const Component& c, const Dyadic& now, const ExactTime& from);

/// What the engine queued for a slot.
struct Claim {
  enum class Type { none, event, recheck } type = Type::none;
  kinetic::EventKind kind = kinetic::EventKind::flip;
  std::uint32_t data = 0;
  Dyadic t;     // the event's (or recheck's) absolute time
  Dyadic unit;  // one unit in the last place of T at t (the bracket step)
};

/// Counters by event kind class: 0 flip and hull certificates, 1 contacts, 2 walls.
int kind_class(kinetic::EventKind k);

/// The outcome of checking one slot.
struct SlotVerdict {
  // The slot's exact event (the shadow schedule's entry): exists, kind, wall, and an
  // enclosure [lo, hi] of its time; `bounded_below` when only lo is known (a recheck
  // whose claim held: the exact event is after lo, not computed).
  bool exists = false, bounded_below = false;
  kinetic::EventKind kind = kinetic::EventKind::flip;
  std::uint32_t data = 0;
  Dyadic lo, hi;
  std::optional<ExactTime> exact;  // when the algebraic kernel computed it

  // Root check of the queued component: checked, its relative error |t_q - t| / |t|
  // (an upper bound, within 1/16 of the bracket when proved by signs).
  bool root_checked = false;
  int root_class = 0;
  double rel_error = 0;
  // A recheck's "nothing before B" is false (missed), or the engine queued a kind this
  // slot cannot have (spurious): violations at once. A schedule that differs from the
  // exact one otherwise (a root the engine did not find, or found where there is none)
  // is a disagreement; it becomes a violation only if the run reaches it (the order
  // check at each popped event: missed, spurious, order inversion).
  int missed_class = -1, spurious_class = -1, disagreement_class = -1;
  // Predicates: the decisions "fails now" the queue shows, against the exact ones.
  int predicates = 0, wrong_signs = 0;
  bool used_kernel = false;
};

/// Checks the claim against the components (exact state at `now`).
SlotVerdict check_slot(const std::vector<Component>& components, const Dyadic& now, const Claim& claim);

/// No component fires in [now, now + b] (b > 0; the semantics from now), proved by signs
/// and Descartes' rule; false when that cannot be proved. Then every component has the
/// same reference time from any exact time in [now, now + b] as from now.
bool quiet_through(const std::vector<Component>& components, const Dyadic& b);

/// check_slot with every semantics decided at `from` (exact, >= now; the algebraic
/// kernel throughout), for a claim whose queued time is the lower end of the enclosure
/// [claim.t, upper] (certified mode). The "fails at from" decision of a component is the
/// predicate checked: the queue shows it when the queued component is that one and its
/// enclosure holds `from`; such a claim agrees with an exact event just after `from` that
/// the same enclosure holds (an enclosure is all the queue shows).
SlotVerdict check_slot_from(const std::vector<Component>& components, const Dyadic& now, const ExactTime& from,
                            const Claim& claim, const Dyadic& upper);

/// The queued component's root alone: proves by signs that its reference time (semantics
/// r) lies within 2^21 ulps of claim.t, narrows the enclosure and sets root_checked,
/// rel_error, lo and hi (absolute) in v; false when the signs cannot prove it.
bool bracket_root(const Component& c, Resolved r, const Dyadic& now, const Claim& claim, SlotVerdict& v);

/// Exact event of a slot from its components (algebraic kernel): index of the earliest
/// component (ties to the first), or -1 if none fires.
int exact_event(const std::vector<Component>& components, const Dyadic& now, ExactTime& time);

/// Relative error |t - x| / |x| (|t - x| when x = 0) of a dyadic time against an exact one.
double relative_error(const Dyadic& t, const ExactTime& x);

}  // namespace kinetri::verify
