// Engine<T>: the event-driven simulation of discs in a box, its collision detection a
// kinetic regular triangulation (seed paper), generic on the number type T. One schedule
// holds, per edge, the earlier of its flip (or hull) failure and its contact time, and
// per disc its first wall contact. An event touches only its discs; the certificates
// that depend on them are recomputed. Scenes with fewer than three discs, or with all
// centres collinear, have no 2-D triangulation: they run with all-pairs detection,
// and so do scenes of three discs (a lone triangle turning over cannot be flipped).
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kinetri/geometry/predicates.hpp"
#include "kinetri/kinetic/certified.hpp"
#include "kinetri/kinetic/engine_config.hpp"
#include "kinetri/kinetic/event_queue.hpp"
#include "kinetri/kinetic/face_batch.hpp"
#include "kinetri/kinetic/motion.hpp"
#include "kinetri/triangulation/periodic.hpp"
#include "kinetri/triangulation/tds.hpp"

namespace kinetri::kinetic {

/// Called after every processed event (tests use it to check invariants; it must not
/// change the engine).
template <class T>
class Engine;
template <class T>
using EventObserver = std::function<void(const Engine<T>&, const Event<T>&)>;

/// One impact as the impact law applied it, for measurements (the collision virial,
/// wall momentum flux, collision rates: src/kinetri/measure/). Receding pairs that the
/// law leaves alone are not reported.
template <class T>
struct ImpactRecord {
  T time;
  std::uint32_t disc;     // i
  std::uint32_t partner;  // disc j, or wall k (0 left, 1 right, 2 bottom, 3 top) when `wall`
  bool wall;
  /// Disc-disc: c_i - c_j at contact, the very vector the impact law was given (with
  /// periodic boundaries the nearest image, not the raw positions). Wall: c_i minus the
  /// contact point on the wall.
  Vec2<T> r;
  Vec2<T> centre;  // c_i at contact, as the engine stores it
  Vec2<T> dp;      // momentum the impact gave disc i, m_i (v_i' - v_i); disc j got -dp
};
/// Called inside every applied impact; like EventObserver it must not change the engine.
template <class T>
using ImpactObserver = std::function<void(const ImpactRecord<T>&)>;

/// What the engine models for a scene: only what the scene requires (no rotation state
/// without friction, no sinusoid search without moving walls, no TC bookkeeping for
/// elastic frictionless impacts).
struct Model {
  bool gravity = false;
  bool friction = false;          // some pair has mu > 0: angular velocities are state
  bool inelastic = false;         // some pair has e < 1 or mu > 0: impacts dissipate
  bool moving_walls = false;      // some wall oscillates along its normal
  bool sliding_walls = false;     // some wall oscillates along itself (felt through friction only)
  double tc = 0;                  // TC model duration when inelastic, else 0
};

/// How certified mode took its decisions (EngineConfig::certified; docs/certified.md).
struct CertifiedStats {
  std::uint64_t filtered = 0;           // holders scheduled by the double filter alone
  std::uint64_t exact_slots = 0;        // holders the filter could not decide: scheduled exactly
  std::uint64_t close_calls = 0;        // pops whose enclosure overlapped another event's
  std::uint64_t exact_orders = 0;       // pairs of events ordered by exact comparison
  std::uint64_t known_ties = 0;         // pairs equal because they are the same certificate
  std::uint64_t exact_until = 0;        // events compared exactly with the run's end time
  std::uint64_t tightened = 0;          // popped events whose wide enclosure was made exact
  std::uint64_t uncertified_walls = 0;  // moving-wall contacts (transcendental; not certified)
  // Why holders went to exact arithmetic (they sum to exact_slots):
  std::uint64_t exact_contact = 0;      // an edge's or a pair's contact the filter left uncertain
  std::uint64_t exact_certificate = 0;  // an edge's flip or hull certificate left uncertain
  std::uint64_t exact_overlap = 0;      // an edge's contact and certificate enclosures overlap
  std::uint64_t exact_near_event = 0;   // an answer inside the applied event's enclosure
  std::uint64_t exact_wall = 0;         // a wall slot left uncertain (a touch, walls that tie)
  std::uint64_t still_hulls = 0;        // hull certificates decided at degree 1 (orient_ball_still)
};

/// The energy ledger at one instant: E = kinetic + rotational + potential, and the sums
/// over all impacts so far of the closed-form dissipation and of the walls' work.
template <class T>
struct Ledger {
  T kinetic, rotational, potential, dissipated, wall_work;
  T total() const { return kinetic + rotational + potential; }
};

template <class T>
class Engine {
 public:
  using Traits = number::NumberTraits<T>;

  /// Builds the initial triangulation and schedule. Throws UnsupportedScene for what
  /// this engine cannot simulate yet (inelastic impacts under gravity: the physics issue).
  explicit Engine(const EngineConfig& config);

  /// Processes events in time order while their time is <= until and fewer than
  /// max_events have been processed by this call; then advances the clock to `until`
  /// if no event is left before it.
  StopReason run(double until, std::uint64_t max_events, const EventObserver<T>& observer = {});

  /// Processes the next event if its time is <= until. Returns false if there was none.
  bool step(const T& until, const EventObserver<T>& observer = {});

  /// Reports every applied impact from now on (an empty function stops the reports).
  void set_impact_observer(ImpactObserver<T> observer) { impact_observer_ = std::move(observer); }

  const T& now() const { return now_; }
  std::size_t size() const { return disc_.size(); }
  const EventCounts& counts() const { return counts_; }
  /// Flip certificates revisited because their no-root bound ran out (not events; the
  /// last of kRechecks revisits solves the certificate exactly).
  std::uint64_t rechecks() const { return rechecks_; }
  /// Degenerate events repaired by rebuilding the triangulation (degenerate_event.hpp).
  std::uint64_t degenerate_rebuilds() const { return degenerate_rebuilds_; }
  /// Rebuilds whose exact failures within one ulp of the clock did not settle in 8 rounds
  /// (degenerate_event.hpp): the run went on with the last one.
  std::uint64_t degenerate_round_limits() const { return degenerate_round_limits_; }
  /// Plain engine: certificate events deferred past an impact tied with them exactly.
  std::uint64_t deferred_events() const { return deferred_events_; }
  /// Plain engine: flip events due at the clock that the exact certificate refuted (not
  /// applied; the edge was re-queued at its exact failure).
  std::uint64_t spurious_flips() const { return spurious_flips_; }
  std::uint64_t event_hash() const { return hash_; }
  /// Largest r1 + r2 - distance seen at a disc-disc collision (and r - gap at a wall), 0 if none.
  double max_overlap() const { return max_overlap_; }
  bool has_triangulation() const { return triangulated_; }
  const triangulation::Tds& tds() const { return tds_; }
  const std::string& error() const { return error_; }

  /// Certified mode: true when every decision is the exact one (EngineConfig::certified).
  bool certified() const { return certified_; }
  const CertifiedStats& certified_stats() const { return cstats_; }
  /// Certified mode: the scheduled event of `slot` happens at an exact time in
  /// [queue().at(slot).time, certified_upper(slot)] (+infinity for a recheck, which is no
  /// event); it was computed at time certified_origin(slot), after the certificate turns
  /// valid when certified_just_flipped(slot) (an edge created by a flip then).
  double certified_upper(std::uint32_t slot) const { return upper_[slot]; }
  double certified_origin(std::uint32_t slot) const { return origin_[slot]; }
  bool certified_just_flipped(std::uint32_t slot) const { return (flags_[slot] & kJustFlipped) != 0; }
  /// The schedule (read only), the first wall slot (wall slot of disc i: base + i), the
  /// discs' motions and the all-pairs list: what an observer needs to recompute every
  /// scheduled certificate exactly.
  const EventQueue<T>& queue() const { return queue_; }
  std::uint32_t wall_slot_base() const { return wall_slot0_; }
  const Motion<T>& motion(std::uint32_t i) const { return disc_[i].motion; }
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs() const { return pairs_; }
  const Vec2<T>& gravity() const { return g_; }
  const EngineConfig& config() const { return config_; }
  /// Observers may ask for the slots every queue change touches (EventQueue::set_log).
  void set_queue_log(std::vector<std::uint32_t>* log) { queue_.set_log(log); }

  /// Kinetic + rotational + potential energy at now.
  T energy() const;
  /// The energy ledger at now.
  Ledger<T> ledger() const;
  const Model& model() const { return model_; }
  /// Impacts made elastic and frictionless by the TC model (disc-disc and disc-wall).
  std::uint64_t tc_impacts() const { return tc_impacts_; }
  /// Impacts that took the sticking branch of the friction law.
  std::uint64_t sticking_impacts() const { return sticking_impacts_; }
  /// Impacts with friction that took the sliding branch.
  std::uint64_t sliding_impacts() const { return sliding_impacts_; }
  /// Angular velocity of disc i (constant without friction: the scene's value).
  T angular_velocity(std::uint32_t i) const { return model_.friction ? w_[i] : w0_[i]; }
  /// Displacement of wall k (left, right, bottom, top) along the axis it is normal to,
  /// and its velocity (normal and tangential components along +x / +y), at time t.
  T wall_offset(std::uint32_t k, const T& t) const;
  Vec2<T> wall_velocity(std::uint32_t k, const T& t) const;
  /// Total momentum at now.
  Vec2<T> momentum() const;
  Vec2<T> position(std::uint32_t i) const { return disc_[i].motion.position_at(now_, g_); }
  Vec2<T> velocity(std::uint32_t i) const { return disc_[i].motion.velocity_at(now_, g_); }
  const T& radius(std::uint32_t i) const { return disc_[i].r; }
  const T& mass(std::uint32_t i) const { return m_[i]; }
  /// Time of the next scheduled event, if any.
  std::optional<T> next_event_time() const;
  /// Halfway between now and the next event (now + 1 if there is none): where the
  /// invariants are checked. At an event time itself the edge just flipped is
  /// co-power-circular up to the rounding of its root, so its exact sign there is noise.
  T check_time() const;

  /// Positions (at time t, default now) and radii, converted to double.
  std::vector<geometry::Disc<double>> discs_as_double(const std::optional<T>& t = {}) const;
  /// Positions at time t (default now) on the exact trajectories of the engine's state,
  /// and radii, as rationals.
  std::vector<geometry::Disc<number::Rational>> discs_exact(const std::optional<T>& t = {}) const;

  /// Whether the triangulation is valid and regular for the positions at time t (default
  /// now), decided with exact predicates on the positions converted exactly to rationals,
  /// and every edge event sits at its edge's slot (events_at_edge_slots). An observer: it
  /// changes nothing.
  bool triangulation_is_valid(std::ostream* out = nullptr, const std::optional<T>& t = {}) const;
  /// Whether every queued edge event sits at its edge's slot, the smaller of its two
  /// half-edges (schedule_edge relies on it: it never erases the twin's).
  bool events_at_edge_slots(std::ostream* out = nullptr) const;
  /// Pairs of discs whose gap (distance - r1 - r2) at time t is <= tolerance * (r1 + r2)
  /// and that are not an edge of the triangulation; decided exactly.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> contact_edge_violations(
      double tolerance, const std::optional<T>& t = {}) const;
  /// Largest overlap at time t (0 if none): r1 + r2 - distance over all pairs, and how
  /// far a disc reaches past a wall.
  double current_max_overlap(const std::optional<T>& t = {}) const;

  /// Periodic boundaries in x, y or both (docs/periodic.md): positions are unwrapped
  /// (continuous trajectories), the triangulation lives on the torus with a lattice cell per
  /// face corner. Periodic in one direction only (a cylinder), the walled direction's period
  /// is padded (period_x / period_y below) so that the walls keep every disc away from its
  /// images there.
  bool periodic() const { return periodic_; }
  bool periodic_x() const { return config_.periodic_x; }
  bool periodic_y() const { return config_.periodic_y; }
  /// The torus's periods: the box on the torus; on a cylinder the walled direction's is the
  /// box plus the padding (docs/periodic.md). Without periodic boundaries, the box.
  const T& period_x() const { return period_x_; }
  const T& period_y() const { return period_y_; }
  const triangulation::Corners& corner_cells() const { return cells_; }
  /// Position of disc i at now wrapped into the box [0, width) x [0, height) along its
  /// periodic directions (for display; the unwrapped position() without periodic boundaries).
  Vec2<T> wrapped_position(std::uint32_t i) const;
  const T& box_width() const { return width_; }
  const T& box_height() const { return height_; }

 private:
  /// Read access (and test-only fault injection) for the verifier in verify/; it lives
  /// outside the engine so the engine stays free of checking code.
  template <class U>
  friend struct EngineInspector;
  /// Saves and restores the state for checkpoints (checkpoint.cpp).
  template <class U>
  friend struct CheckpointAccess;
  using Moving = MovingDisc<T>;
  /// Disc v's state at now_. Always inlined (the attribute here, where GCC heeds it: on the
  /// definition alone GCC kept it a call in schedule_edge).
  [[gnu::always_inline]] inline Moving moving(triangulation::VertexId v) const;
  /// Starts loading what moving(v) reads (v may be kInfinite: nothing). Changes nothing.
  void prefetch_disc(triangulation::VertexId v) const;
  /// Starts loading the discs of the event most likely to come next (the earliest of the heap
  /// root's children), while the top one is applied. Changes nothing. Only from
  /// kPrefetchNextFrom discs: below that everything stays in the caches.
  void prefetch_next_event() const;
  static constexpr std::size_t kPrefetchNextFrom = 8192;
  std::uint32_t wall_slot(std::uint32_t disc) const { return wall_slot0_ + disc; }
  std::uint32_t edge_slot(triangulation::HalfEdge h) const { return std::min(h, tds_.twin(h)); }

  void build_schedule();
  /// Schedules the earlier of the edge's certificate failure and its contact. An interior
  /// edge's flip time is first bounded cheaply (a recheck event at the bound, Event::data
  /// = rechecks left) up to kRechecks times before it is solved exactly.
  void schedule_edge(triangulation::HalfEdge h, bool just_flipped, std::uint32_t rechecks_left = kRechecks);
  static constexpr std::uint32_t kRechecks = 3;
  /// schedule_edge, or its certified counterpart in certified mode (the test sits in the
  /// callers so that the plain function stays as it was).
  void schedule(triangulation::HalfEdge h, bool just_flipped) {
    if (certified_) schedule_edge_certified(h, just_flipped, kRechecks);
    else schedule_edge(h, just_flipped);
  }
  void schedule_pair(std::uint32_t slot, std::uint32_t i, std::uint32_t j);
  void schedule_wall(std::uint32_t i);
  /// Reschedules every certificate that reads disc i or j (each edge once).
  void reschedule_discs(std::uint32_t i, std::uint32_t j);
  /// Certified mode on the plane: touched_ = the edges whose certificates read i or j,
  /// sorted, each once; false when j != i is not adjacent to i (touched_ then undefined).
  bool collect_edges_sorted(std::uint32_t i, std::uint32_t j);
  /// schedule_edge(h, false) for each h of touched_, in order (the torus's reschedule_discs;
  /// the plane has schedule_touched_plane). For double on an AVX2 CPU the edges' flip
  /// certificates, bounds and contact times are computed first, four edges at a time (eight
  /// on an AVX-512 CPU: flip_batch.hpp and flip_batch_avx512.cpp, the same bits), then each
  /// edge is decided and queued in touched_'s order, so the queue sees the calls of the
  /// scalar loop.
  void schedule_touched();
  /// An edge a plane's reschedule takes: its canonical slot, the slot's twin, and the
  /// quadrilateral schedule_edge(slot) reads: u = origin(slot), w = target(slot),
  /// a = apex(slot), b = apex(twin) (any may be kInfinite).
  struct TouchedEdge {
    triangulation::HalfEdge slot, twin;
    triangulation::VertexId u, w, a, b;
  };
  /// Pushes h's edge onto touched_plane_, read from the triangulation.
  void touch_edge(triangulation::HalfEdge h);
  /// Pushes the edges at c and those opposite c in its faces onto touched_plane_, in the order
  /// of tds_.for_each_outgoing(c) (h then next(h) for each h leaving c), each read off the
  /// walk; skip_at(x) and skip_opposite(x, y) (x, y: the ends of next(h)) drop h's edge and
  /// next(h)'s. Calls seen(x, y) on every face.
  template <class SkipAt, class SkipOpposite, class Seen>
  void touch_link(triangulation::VertexId c, SkipAt&& skip_at, SkipOpposite&& skip_opposite, Seen&& seen);
  /// schedule_touched on the plane (reschedule_discs and apply_flip, not certified):
  /// schedule_edge(e.slot, false) for each e of touched_plane_, in order; for double on an
  /// AVX2 CPU the interior edges (no vertex at infinity) batched as schedule_touched batches
  /// the torus's (the same bits, the same queue calls in the same order).
  void schedule_touched_plane();
  /// schedule_edge's last step, shared by the batch: the earlier of contact and certificate
  /// failure goes into the queue (a tentative certificate as a recheck), or nothing.
  /// set_edge_event from a flip batch's fields r of one edge (flip_batch_index(edge, 0)): the
  /// interior branch of schedule_edge; contact_allowed false drops the contact (a padded seam).
  void set_batched_edge_event(std::uint32_t slot, const double* r, bool contact_allowed);
  void set_edge_event(std::uint32_t slot, const std::optional<T>& t_contact, const std::optional<T>& t_cert,
                      EventKind kind, bool tentative, std::uint32_t rechecks_left);
  void collect_edges(std::uint32_t i);
  /// Flips h's edge and reschedules its quadrilateral; false (with error_) if the flip
  /// would duplicate an edge.
  bool apply_flip(triangulation::HalfEdge h);
  /// The edge a hull event must flip: the event's own, or for an ear the spoke at the
  /// ear's middle vertex.
  triangulation::HalfEdge resolve_hull_event(triangulation::HalfEdge h) const;
  // Degenerate events (degenerate_event.hpp): a flip that no single flip can repair.
  /// The exact states (rationals) of the discs' trajectories at now_.
  std::vector<polynomial::MovingDisc<number::Rational>> exact_states() const;
  polynomial::MovingDisc<number::Rational> exact_state(std::uint32_t i) const;
  /// The plain engine's exact event time of certificate c (relative to now_): its exact
  /// failure when that lies within the degenerate window ahead of now_, else nullopt.
  std::optional<polynomial::ExactTime> near_exact_failure(const polynomial::RationalPolynomial& c) const;
  /// Plain engine: whether hull or spoke event h's exact certificate still holds just
  /// after the event (its flip would leave the event's own turn reflex).
  bool hull_event_is_spurious(triangulation::HalfEdge h) const;
  /// Plain engine: defers flip or hull event e past an impact of one of its discs due
  /// exactly at or before the certificate's exact failure (true: e was re-queued).
  bool defer_past_impact(const Event<T>& e);
  std::uint64_t deferred_events_ = 0;
  /// Plain engine: when flip event e is due at the clock itself (T's certificate read
  /// "fails now") but the exact certificate holds just after now_, re-queues the edge at
  /// its exact failure, or its contact, instead of flipping (true: e was replaced).
  bool drop_spurious_flip_at_clock(const Event<T>& e);
  std::uint64_t spurious_flips_ = 0;
  /// Set by drop_spurious_flip_at_clock for a flip at the clock that stands: the exact
  /// failure (rounded up) of its new diagonal, which apply_flip schedules when T's is later.
  std::optional<T> diagonal_failure_;
  /// Set by flip_leaves_flat_face (plain engine) when the filter could not prove a new face
  /// or hull turn and the exact test passed: the exact states and the event's exact time,
  /// from which apply_flip takes the new faces' certificates' exact failures (finding 14).
  struct FlipExact {
    std::vector<polynomial::MovingDisc<number::Rational>> discs;
    polynomial::ExactTime time;
  };
  std::optional<FlipExact> flip_exact_;
  /// After a flip with flip_exact_ set: each certificate of the two new faces' edges takes its
  /// exact failure when T's event is later; one failing before the first T after now_
  /// rebuilds (false with error_ if that fails).
  bool take_exact_failures_after_flip(triangulation::HalfEdge diagonal);
  /// The step of take_exact_failures_after_flip and of repair_faces_after_impact's finding
  /// 12 for the edge certificate in `slot` (hull: orient, else the negated power
  /// determinant, of the exact discs d): its exact failure after the exact time *from
  /// (relative to now_; nullptr: from 0, i.e. now_), rounded up to T, queued unless T's event
  /// for the slot comes first. False when that failure comes before `next` (the first T
  /// after now_, relative to now_): nothing is queued and the caller must rebuild.
  bool queue_exact_failure(triangulation::HalfEdge slot, const std::vector<polynomial::MovingDisc<number::Rational>>& d,
                           const polynomial::ExactTime* from, const number::Rational& next);
  /// Plain engine, after hull or spoke flip (new edge `diagonal`) without flip_exact_: when
  /// an event of the new faces' edges is queued within 2^-30 max(1, |now_|) of now_, sets
  /// flip_exact_ (the exact states and the event's exact time) so that apply_flip takes
  /// their exact failures (finding 16; true: flip_exact_ was set).
  bool hull_flip_leaves_an_imminent_event(triangulation::HalfEdge diagonal);
  /// Before interior flip h with flip_exact_ set: when the exact failure comes only after the
  /// first T after now_, re-queues the flip there instead
  /// of flipping (true: nothing was flipped; counted in deferred_events()).
  bool defer_flip_to_exact_failure(triangulation::HalfEdge h);
  /// Plain engine: when hull event e's T certificate is too ill-conditioned for T's root to
  /// be trusted to the clock's resolution and the exact certificate fails only after the
  /// first T after e's time, re-queues e at that exact failure, rounded up (true: e was
  /// re-queued; counted in deferred_events()).
  bool defer_hull_event_to_exact_failure(const Event<T>& e);
  /// The exact time, relative to now_, just after which the event of edge h is repaired
  /// (false with error_ when certified mode has none).
  bool degenerate_event_time(triangulation::HalfEdge h, const std::vector<polynomial::MovingDisc<number::Rational>>& d,
                             polynomial::ExactTime& t);
  /// Whether flipping interior edge h leaves a new face flat or clockwise just after the event.
  bool flip_leaves_flat_face(triangulation::HalfEdge h);
  /// The double filter: face (p, q, r) is certainly counterclockwise at now_.
  bool face_proven_ccw(triangulation::VertexId p, triangulation::VertexId q, triangulation::VertexId r) const;
  /// What the filter reads of one disc at now_ (face_batch.hpp's face_filter_disc_of).
  using FaceFilterDisc = kinetic::FaceFilterDisc;
  FaceFilterDisc face_filter_disc(triangulation::VertexId v) const;
  /// face_proven_ccw from the three discs' filter values (face_batch.hpp's face_filter_ccw).
  static bool face_filter_ccw(const FaceFilterDisc& p, const FaceFilterDisc& q, const FaceFilterDisc& r);
  /// After an impact of i and j: rebuilds if a face at them is flat or clockwise just after
  /// now_ (false with error_ if that fails).
  bool repair_faces_after_impact(std::uint32_t i, std::uint32_t j);
  /// Rebuilds the triangulation just after the event and reschedules every edge; false
  /// (with error_) if it cannot. h: the edge of a flip or hull event, kNoEdge after an impact.
  bool rebuild_after_degenerate_event(triangulation::HalfEdge h);
  std::uint64_t degenerate_rebuilds_ = 0;
  std::uint64_t degenerate_round_limits_ = 0;
  void apply_collision(std::uint32_t i, std::uint32_t j);
  void apply_wall(std::uint32_t i, std::uint32_t wall);
  /// The impact law between discs i and j (wall: j = kWallPartner + k), after the TC model.
  struct LawT {
    T e, mu, beta0;
  };
  LawT law(std::uint32_t i, std::uint32_t j, bool wall);
  static constexpr std::uint32_t kWallRecheck = 4;  // Event::data of a wall search that ran out
  void record(const Event<T>& e, std::uint32_t a, std::uint32_t b);
  /// Applies event e at now_ (flip, collision or wall impact); false on an inconsistent flip.
  bool apply_event(const Event<T>& e, std::uint32_t& a, std::uint32_t& b);

  // Certified mode (engine_certified.hpp). Each slot's event time lies in
  // [Event::time, upper_[slot]]; origin_[slot] is the now_ it was computed at.
  void schedule_edge_certified(triangulation::HalfEdge h, bool just_flipped, std::uint32_t rechecks_left);
  /// Its body; kBatched: an interior edge of schedule_touched_certified's batch (just_flipped
  /// false, rechecks_left kRechecks, on the plane), with dd its four discs and pre its power
  /// ball, tentative bound and contact from certified_bounds_avx2 (certified_batch.hpp: the
  /// same doubles as the scalar calls).
  template <bool kBatched>
  void schedule_edge_certified_impl(triangulation::HalfEdge h, bool just_flipped, std::uint32_t rechecks_left,
                                    const double* pre, const triangulation::VertexId* dd);
  /// schedule_edge_certified(h, false, kRechecks) for each h of touched_, in order (the
  /// plane's reschedule_discs and apply_flip in certified mode). On an AVX2 CPU the interior
  /// edges' power balls, tentative bounds and contacts are computed first, four edges at a
  /// time (certified_batch.hpp, the same bits), then each edge is decided in touched_'s order.
  void schedule_touched_certified();
  void schedule_pair_certified(std::uint32_t slot, std::uint32_t i, std::uint32_t j);
  void schedule_wall_certified(std::uint32_t i);
  bool step_certified(const T& until, const EventObserver<T>& observer);
  /// The certified pop without applying anything: 0 nothing to do by `until` (or an
  /// error), 1 one recheck was processed (or one tentative bound solved; the state changed,
  /// look again), 2 `chosen` holds the slot whose event step_certified applies next.
  int choose_certified(const T& until, std::uint32_t& chosen);
  /// moving(v) and its error bound, from one cache (certified mode).
  [[gnu::always_inline]] inline const certified::CertDisc& cmoving(triangulation::VertexId v) const;
  /// Schedules slot's event at the relative enclosure (lo, hi) of now_ (lo == hi == 0: now);
  /// false (nothing set) when it is not beyond the event being applied (beyond_event).
  [[gnu::always_inline]] inline bool set_relative(std::uint32_t slot, EventKind kind, std::uint32_t data, double lo,
                                                 double hi);
  /// While an event with a non-point enclosure is applied, the holders it reschedules are
  /// decided from its exact time F in [now_, event_upper_]: a filter answer at relative
  /// time rel stands iff rel >= event_upper_ - now_ (it is then the same from F).
  bool beyond_event(double rel) const { return rel >= event_w_; }
  /// The exact event of a slot, from its origin (t0 = origin - now_ <= 0), as the plain
  /// rules define it, in time relative to now_.
  struct ExactEvent {
    EventKind kind;
    std::uint32_t data;
    polynomial::ExactTime time;
  };
  std::optional<ExactEvent> exact_event(std::uint32_t slot, bool just_flipped) const;
  /// The same from the origin t0 (relative to now_; a point, or an event's exact time).
  std::optional<ExactEvent> exact_event_from(std::uint32_t slot, bool just_flipped, const polynomial::ExactTime& t0) const;
  /// The exact time (relative to now_) of the event being applied, computed on demand from
  /// what step_certified saved before applying it; nullptr (with error_) if it has none.
  polynomial::ExactTime* event_time_exact();
  /// Schedules slot from its exact event (the filter could not decide).
  void schedule_exact(std::uint32_t slot, bool just_flipped);
  /// The certificate's discs and kind of an edge slot (hull: orient(d0, d1, d2); flip:
  /// -power(d0, d1, d2, d3)).
  EventKind edge_certificate(triangulation::HalfEdge slot, triangulation::VertexId d[4]) const;
  /// Sign of F(x) - F(y) for the scheduled events of slots x and y, exactly.
  int exact_order(std::uint32_t x, std::uint32_t y);
  /// The exact time (relative to now_) of slot's scheduled event, cached for this step;
  /// nullptr (with error_ set) if the exact event is not the scheduled one.
  polynomial::ExactTime* exact_time(std::uint32_t slot);

  EngineConfig config_;
  Model model_;
  Vec2<T> g_;
  T width_, height_, e_;
  /// Per disc, its motion and radius (FreeDisc), one cache line for double. Its state at now
  /// is computed at each lookup (moving()), in the batch kernels in their lanes: a cache of
  /// that state (kept until the tenth round) made a disc two lines (88 bytes in 128), which at
  /// N = 1e5 doubled the lines an event's first lookups miss, and its freshness test was a
  /// branch the predictor missed about twelve times an event.
  struct alignas(64) DiscState : FreeDisc<T> {
    // The scene's material, in the line an impact has just read (law(): config_.discs, 64
    // bytes a disc, was one more line an impact).
    std::uint32_t material = 0;
  };
  static_assert(!std::is_same_v<T, double> || sizeof(DiscState) == 64, "a double disc is one cache line");
  std::vector<DiscState> disc_;
  std::vector<T> m_;
  std::vector<T> w_;                   // angular velocities (friction only)
  std::vector<T> w0_;                  // the scene's angular velocities (constant without friction)
  T rot_const_;                        // rotational energy when it is constant (no friction)
  std::vector<T> last_impact_;         // per disc, for the TC model (inelastic only)
  T tc_;
  std::vector<LawT> laws_;             // materials x materials, row-major
  std::uint32_t materials_ = 1;
  T omega_[4], amp_[4], phase_[4];     // normal oscillation of each wall (omega 0: static)
  T omega_t_[4], amp_t_[4], phase_t_[4];  // tangential oscillation
  T wall_horizon_;                     // longest stretch one moving-wall search covers
  T dissipated_, wall_work_;
  std::uint64_t tc_impacts_ = 0, sticking_impacts_ = 0, sliding_impacts_ = 0;
  triangulation::Tds tds_;
  bool triangulated_ = false;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_;  // all-pairs mode
  EventQueue<T> queue_;
  std::uint32_t wall_slot0_ = 0;
  T now_;
  EventCounts counts_;
  std::uint64_t hash_ = 1469598103934665603ull;  // FNV-1a offset basis
  double max_overlap_ = 0;
  std::uint64_t same_time_events_ = 0;
  std::uint64_t rechecks_ = 0;
  std::vector<triangulation::HalfEdge> touched_;  // scratch for reschedule_discs
  std::vector<TouchedEdge> touched_plane_;        // the same on the plane (not certified)
  // Scratch for schedule_touched's batch: per touched edge its index among the interior
  // edges (or kNotBatched), their discs (p, q, r, s of flip_coefficients, four an edge), and
  // the kernel's results (laid out as detail::flip_batch_index says, flip_batch.hpp).
  static constexpr std::uint32_t kNotBatched = ~std::uint32_t(0);
  std::vector<std::uint32_t> batch_index_;
  std::vector<const Moving*> batch_discs_;          // the torus: its images' states
  std::vector<const FreeDisc<T>*> batch_free_;      // the plane: the discs' records
  std::vector<double> batch_out_;
  // On the torus: the quadrilaterals' images (four an edge, which batch_discs_ points at)
  // and per batched edge whether it crosses a cylinder's padded seam (no contact there).
  std::vector<Moving> batch_images_;
  std::vector<std::uint8_t> batch_padded_;
  std::uint64_t stamp_ = 1;                         // bumped when now_ or a motion changes
  std::string error_;
  ImpactObserver<T> impact_observer_;
  bool wall_search_stuck_ = false;  // a moving-wall search could not advance the clock (error_ says where)

  // Periodic boundaries (periodic_impl.hpp): the torus triangulation's corner cells, and the
  // shift of the partner's image in the collision being applied (zero without them).
  bool periodic_ = false;
  triangulation::Corners cells_;
  Vec2<T> image_;
  T period_x_, period_y_;            // the torus's periods (cell_shift, image_of)
  double period_xd_ = 0, period_yd_ = 0;  // the same, as the doubles they were made from
  // A cylinder: the padded (walled) direction, {0, 1} when periodic in x only, {1, 0} in y
  // only, {0, 0} otherwise. An edge whose offset has a component along it crosses the
  // padded seam, where the walls keep its discs at least 2 r_max beyond contact.
  triangulation::Cell padded_{0, 0};
  // The walls that exist, [wall_k0_, wall_k1_) of left, right, bottom, top (schedule_wall).
  std::uint32_t wall_k0_ = 0, wall_k1_ = 4;
  void check_periodic_config();
  void build_periodic_triangulation();
  Moving image_of(triangulation::VertexId v, const triangulation::Cell& c) const;
  Vec2<T> cell_shift(const triangulation::Cell& c) const;
  void schedule_periodic_edge(triangulation::HalfEdge h, bool just_flipped, std::uint32_t rechecks_left);
  /// Whether flipping h would duplicate an edge of the torus (same discs, same offset).
  bool periodic_diagonal_exists(triangulation::HalfEdge h) const;
  /// Whether flipping h would join a disc to its own image (sets error_ if so): the Tds
  /// cannot hold that edge; it takes an empty power circle as wide as a period.
  bool periodic_flip_joins_an_image(triangulation::HalfEdge h);
  bool periodic_triangulation_is_valid(std::ostream* out, const std::optional<T>& t) const;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> periodic_contact_edge_violations(
      double tolerance, const std::optional<T>& t) const;
  double periodic_max_overlap(const std::optional<T>& t) const;
  /// Certified mode on the torus: the cells of edge slot's certificate discs, in
  /// edge_certificate's order (all zero without periodic boundaries); true when the edge
  /// crosses a cylinder's padded seam (no contact is sought there).
  bool certificate_cells(triangulation::HalfEdge slot, triangulation::Cell q[4]) const;
  /// cmoving(v) at its image in cell c: the cached entry itself for c = 0, else `store`,
  /// shifted by c times the periods in double with the shift's roundings in the bound.
  const certified::CertDisc& cimage(triangulation::VertexId v, const triangulation::Cell& c,
                                    certified::CertDisc& store) const;
  /// An exact state shifted exactly to its image in cell c (c times the double periods).
  void shift_exact(polynomial::MovingDisc<number::Rational>& d, const triangulation::Cell& c) const;
  // Certified mode
  bool certified_ = false;
  std::vector<double> upper_, origin_;
  // kProven: slot's flip event came from the filter's first_failure: the certificate is then
  // proven positive from its origin to the event's lower end, so after the flip the new
  // diagonal's certificate (the old one negated) is exactly negative at the flip time.
  // Per slot, one byte: kJustFlipped (its certificate is sought after turning valid),
  // kProven (see below), kExact (slot_exact_ holds its exact event).
  std::vector<std::uint8_t> flags_;
  static constexpr std::uint8_t kJustFlipped = 1, kProven = 2, kExact = 4;
  /// Starts a slot's scheduling at now_: origin, semantics, no proof, no exact event kept.
  /// Always inlined (about 12 calls an event's batch; GCC kept it a call), its rare
  /// release of a kept exact event out of line.
  [[gnu::always_inline]] void begin_slot(std::uint32_t slot, bool just_flipped) {
    origin_[slot] = Traits::to_double(now_);  // certified mode: T is double
    if (flags_[slot] & kExact) [[unlikely]] release_slot_exact(slot);
    flags_[slot] = just_flipped ? kJustFlipped : 0;
  }
  [[gnu::noinline]] void release_slot_exact(std::uint32_t slot) { slot_exact_[slot].reset(); }
  bool diagonal_negative_ = false;  // set while such a flip is applied
  triangulation::VertexId popped_[4] = {0, 0, 0, 0};  // that flip's certificate discs
  int popped_size_ = 0;
  CertifiedStats cstats_;
  mutable std::vector<certified::CertDisc> ccache_;
  mutable std::vector<std::uint64_t> ccache_stamp_;
  // Scratch for schedule_touched_certified's batch: four CertDiscs an interior edge (into
  // ccache_) and the kernel's results (detail::certified_batch_index).
  std::vector<const certified::CertDisc*> cbatch_discs_;
  std::vector<triangulation::HalfEdge> cbatch_ids_;  // each batched edge's slot
  std::vector<double> cbatch_out_;
  std::vector<std::uint32_t> candidates_, scratch_;
  struct CachedExact {
    std::uint32_t slot;
    std::optional<ExactEvent> event;
  };
  std::deque<CachedExact> exact_cache_;  // per step (a deque: references stay valid as it grows)
  struct MovingWallHit {
    double time;         // absolute; +infinity when none
    std::uint32_t wall;
  };
  std::vector<MovingWallHit> moving_wall_;  // per disc: its moving-wall contact (not certified)
  // The event being applied (for its exact time, if a holder needs it).
  double event_upper_ = 0;
  double event_w_ = 0;  // next_up(event_upper_ - now_) while such an event is applied, else 0
  struct Processed {
    EventKind kind = EventKind::flip;
    std::uint32_t slot = 0, data = 0, i = 0, j = 0;
    triangulation::VertexId d[4] = {0, 0, 0, 0};
    triangulation::Cell q[4] = {};  // periodic: the images' cells of d (flips), of j (q[1], collisions)
    Motion<T> mi{}, mj{};
    double origin = 0, time = 0;
    bool just_flipped = false;
    std::shared_ptr<const ExactEvent> exact;  // its holder's exact event, when decided from an algebraic origin
  } processed_;
  std::optional<polynomial::ExactTime> event_exact_;
  // Holders decided exactly from an algebraic origin keep their exact event (absolute time):
  // it cannot be recomputed from a double origin.
  std::vector<std::shared_ptr<const ExactEvent>> slot_exact_;
};

extern template class Engine<double>;
extern template class Engine<long double>;
extern template class Engine<number::Float128>;
extern template class Engine<number::Mpfr>;

}  // namespace kinetri::kinetic
