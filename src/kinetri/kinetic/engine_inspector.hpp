// EngineInspector<T>: the verifier's window into Engine<T> (its friend). Read access to
// the state every certificate is built from (motions, radii, gravity, walls, the
// triangulation, the queue), one recheck processed exactly as step() processes it (so
// the verifier sees each recheck's now and rescheduled slot on its own), and, for tests
// only, fault injection: edits of the queue that stand for wrong decisions of the
// arithmetic. The engine holds no checking code; everything here is outside it.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "kinetri/kinetic/engine.hpp"

namespace kinetri::kinetic {

template <class T>
struct EngineInspector {
  using E = Engine<T>;

  // --- the state certificates are built from ---
  static const EventQueue<T>& queue(const E& e) { return e.queue_; }
  /// Every disc's motion and radius, indexed by disc (views of the engine's per-disc
  /// records: motions(e)[i], radii(e)[i], size()).
  struct Motions {
    const E* e;
    std::size_t size() const { return e->size(); }
    const Motion<T>& operator[](std::size_t i) const { return e->motion(static_cast<std::uint32_t>(i)); }
  };
  struct Radii {
    const E* e;
    std::size_t size() const { return e->size(); }
    const T& operator[](std::size_t i) const { return e->radius(static_cast<std::uint32_t>(i)); }
  };
  static Motions motions(const E& e) { return {&e}; }
  static Radii radii(const E& e) { return {&e}; }
  static const std::vector<T>& masses(const E& e) { return e.m_; }
  static const Vec2<T>& gravity(const E& e) { return e.g_; }
  static const T& width(const E& e) { return e.width_; }
  static const T& height(const E& e) { return e.height_; }
  static const EngineConfig& config(const E& e) { return e.config_; }
  static const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs(const E& e) { return e.pairs_; }
  static bool triangulated(const E& e) { return e.triangulated_; }
  static std::uint32_t wall_slot0(const E& e) { return e.wall_slot0_; }
  /// Wall k's normal oscillation amplitude (0: static) and angular frequency.
  static const T& wall_amplitude(const E& e, std::uint32_t k) { return e.amp_[k]; }
  static const T& wall_omega(const E& e, std::uint32_t k) { return e.omega_[k]; }
  static const T& wall_phase(const E& e, std::uint32_t k) { return e.phase_[k]; }
  /// Angular velocities when they are state (friction), else the scene's constant ones.
  static const std::vector<T>& spins(const E& e) { return e.model_.friction ? e.w_ : e.w0_; }
  static const T& rotational_constant(const E& e) { return e.rot_const_; }
  static const T& dissipated(const E& e) { return e.dissipated_; }
  static const T& wall_work(const E& e) { return e.wall_work_; }

  /// Disc v's position, velocity and radius at now in T, as the engine's certificates see it.
  static MovingDisc<T> moving(const E& e, triangulation::VertexId v) { return e.moving(v); }
  static std::uint32_t edge_slot(const E& e, triangulation::HalfEdge h) { return e.edge_slot(h); }
  /// The edge a hull event of h flips (h itself, or the spoke of an ear's middle vertex).
  static triangulation::HalfEdge resolve_hull_event(const E& e, triangulation::HalfEdge h) {
    return e.resolve_hull_event(h);
  }
  static constexpr std::uint32_t kRechecks = E::kRechecks;
  static constexpr std::uint32_t kWallRecheck = E::kWallRecheck;

  static bool is_recheck(const Event<T>& ev) {
    return (ev.kind == EventKind::flip && ev.data != 0) ||
           (ev.kind == EventKind::disc_wall && ev.data == E::kWallRecheck);
  }
  /// Whether step(until) would start by processing a recheck.
  static bool recheck_due(const E& e, const T& until) {
    return !e.queue_.empty() && !(until < e.queue_.top().time) && is_recheck(e.queue_.top());
  }
  /// Processes the recheck at the top of the queue exactly as the loop at the start of
  /// Engine::step does (same operations, same order): a run driven through this and
  /// step() is the run step() alone makes (a test compares event hashes).
  static void process_recheck(E& e) {
    const Event<T> r = e.queue_.top();
    e.now_ = r.time;
    ++e.stamp_;
    ++e.rechecks_;
    if (r.kind == EventKind::flip)
      e.schedule_edge(r.slot, false, r.data - 1);
    else
      e.schedule_wall(r.slot - e.wall_slot0_);
  }
  /// Certified mode (Engine::choose_certified): rechecks are processed, and the event the
  /// next step() applies is chosen, one at a time (0 nothing by until, 1 a recheck, 2
  /// `chosen`); step() then applies that very event.
  static int certified_choose(E& e, const T& until, std::uint32_t& chosen) {
    return e.choose_certified(until, chosen);
  }
  /// The queue's change log (EventQueue::set_log); nullptr stops logging.
  static void set_log(E& e, std::vector<std::uint32_t>* log) { e.queue_.set_log(log); }

  // --- fault injection, for tests of the verifier only ---
  /// Replaces the time of slot's queued event; false if the slot has none.
  static bool set_event_time(E& e, std::uint32_t slot, const T& time) {
    if (!e.queue_.contains(slot)) return false;
    Event<T> ev = e.queue_.at(slot);
    ev.time = time;
    e.queue_.set(ev);
    return true;
  }
  /// Swaps the times of two slots' queued events; false unless both have one.
  static bool swap_event_times(E& e, std::uint32_t a, std::uint32_t b) {
    if (a == b || !e.queue_.contains(a) || !e.queue_.contains(b)) return false;
    Event<T> ea = e.queue_.at(a), eb = e.queue_.at(b);
    std::swap(ea.time, eb.time);
    e.queue_.set(ea);
    e.queue_.set(eb);
    return true;
  }
  /// Removes slot's queued event (a skipped flip); false if there was none.
  static bool erase_event(E& e, std::uint32_t slot) {
    if (!e.queue_.contains(slot)) return false;
    e.queue_.erase(slot);
    return true;
  }
  /// Schedules an arbitrary event (e.g. a flip at now of a legal edge: a predicate
  /// decision turned around).
  static void set_event(E& e, const Event<T>& ev) { e.queue_.set(ev); }
};

}  // namespace kinetri::kinetic
