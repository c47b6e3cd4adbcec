// EventQueue: an indexed 4-ary min-heap with one slot per certificate holder (an edge
// slot per half-edge, a wall slot per disc). Setting a slot replaces its event in
// O(log n), so the heap never holds stale events. Ties in time are broken by kind, then
// by the slot id: the order of equal-time events is the same on every run and machine.
#pragma once

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "kinetri/number/number_traits.hpp"

namespace kinetri::kinetic {

enum class EventKind : std::uint8_t { flip = 0, hull = 1, disc_disc = 2, disc_wall = 3 };

inline const char* to_string(EventKind k) {
  switch (k) {
    case EventKind::flip: return "flip";
    case EventKind::hull: return "hull";
    case EventKind::disc_disc: return "disc_disc";
    case EventKind::disc_wall: return "disc_wall";
  }
  return "?";
}

/// One scheduled event. Built as {time, kind, slot, data}. For double it is 16 bytes (kind
/// and data share one word), so four siblings of the 4-ary heap take 64 bytes, where the
/// plain layout (24) took 96: at N = 1e5 the heap (~4N events) outgrows the caches and
/// every sift level costs its lines.
template <class T>
struct Event {
  static constexpr std::uint32_t kDataLimit = 1u << 24;  // data < kDataLimit
  Event() = default;
  Event(T time_, EventKind kind_, std::uint32_t slot_, std::uint32_t data_)
      : time(std::move(time_)), slot(slot_), kind(kind_), data(data_) {
    assert(data_ < kDataLimit);
  }
  T time{};
  std::uint32_t slot = 0;                   // which holder scheduled it
  EventKind kind : 8 = EventKind::flip;
  std::uint32_t data : 24 = 0;              // kind-specific: the wall for disc_wall, rechecks left for a flip
};
static_assert(sizeof(Event<double>) == 16, "kind and data share one word");

template <class T>
class EventQueue {
 public:
  static constexpr std::uint32_t kAbsent = 0xFFFFFFFFu;

  void resize(std::size_t slots) { pos_.resize(slots, kAbsent); }
  std::size_t slots() const { return pos_.size(); }
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  const Event<T>& top() const { return heap_.front(); }
  bool contains(std::uint32_t slot) const { return pos_[slot] != kAbsent; }
  const Event<T>& at(std::uint32_t slot) const { return heap_[pos_[slot]]; }

  /// The heap itself (read only): heap()[0] is the top, and an event's children
  /// (kArity i + 1 ... kArity i + kArity) are never earlier than it.
  const std::vector<Event<T>>& heap() const { return heap_; }
  static constexpr std::uint32_t kArity = 4;

  /// Observers (the verifier) may ask for the slots every set and erase touches.
  void set_log(std::vector<std::uint32_t>* log) { log_ = log; }

  /// Schedules (or reschedules) the event of e.slot.
  void set(const Event<T>& e) {
    if (log_) log_->push_back(e.slot);
    const std::uint32_t i = pos_[e.slot];
    if (i == kAbsent) {
      heap_.emplace_back();
      sift_up(static_cast<std::uint32_t>(heap_.size() - 1), e);
    } else if (less(e, heap_[i])) {
      sift_up(i, e);
    } else {
      sift_down(i, e);
    }
  }

  /// Removes the event of slot, if any. The test for an absent slot is inline: most
  /// erases find none (the engine clears a twin slot at every reschedule, 20 an event).
  [[gnu::always_inline]] void erase(std::uint32_t slot) {
    if (log_) log_->push_back(slot);
    const std::uint32_t i = pos_[slot];
    if (i != kAbsent) erase_at(slot, i);
  }

  /// Starts loading what a set or erase of slot will read first: its heap entry, that
  /// entry's parent and first children (where a sift goes next). Changes nothing. The engine
  /// calls it for the ~20 edges a collision reschedules before it computes any of them: at
  /// N = 1e5 the heap (~3N events) outgrows the caches and each reschedule waited for these
  /// loads one after the other.
  [[gnu::always_inline]] void prefetch(std::uint32_t slot) const {
    const std::uint32_t i = pos_[slot];
    if (i == kAbsent) return;
    const Event<T>* h = heap_.data();
    __builtin_prefetch(h + i);
    if (i > 0) __builtin_prefetch(h + (i - 1) / kArity);
    if (kArity * i + 1 < heap_.size()) __builtin_prefetch(h + kArity * i + 1);
  }
  /// Starts loading slot's heap position (for an erase that will most likely find none).
  [[gnu::always_inline]] void prefetch_position(std::uint32_t slot) const { __builtin_prefetch(&pos_[slot]); }

  void clear() {
    heap_.clear();
    std::fill(pos_.begin(), pos_.end(), kAbsent);
  }

  /// The total order: time, then kind, then slot.
  static bool less(const Event<T>& a, const Event<T>& b) {
    if (a.time < b.time) return true;
    if (b.time < a.time) return false;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.slot < b.slot;
  }

 private:
  [[gnu::noinline]] void erase_at(std::uint32_t slot, std::uint32_t i) {
    pos_[slot] = kAbsent;
    const std::uint32_t last = static_cast<std::uint32_t>(heap_.size() - 1);
    if (i != last) {
      Event<T> moved = std::move(heap_[last]);
      heap_.pop_back();
      if (i > 0 && less(moved, heap_[(i - 1) / kArity])) sift_up(i, std::move(moved));
      else if (last < kPrefetchFrom) sift_hole_to_leaf(i, std::move(moved));
      else sift_down(i, std::move(moved));
    } else {
      heap_.pop_back();
    }
  }

  // A 4-ary heap: half the levels of a binary one, and the four children of a node share
  // one or two cache lines, which matters once the heap outgrows the cache (N = 1e5).
  // Sifts move a hole rather than swapping, writing each moved event and its position once.
  // Any heap gives the same top: the order is total (no two queued events share a slot).

  /// Places e at hole i or above it.
  template <class E>
  void sift_up(std::uint32_t i, E&& e) {
    while (i > 0) {
      const std::uint32_t parent = (i - 1) / kArity;
      if (!less(e, heap_[parent])) break;
      place(i, std::move(heap_[parent]));
      i = parent;
    }
    place(i, std::forward<E>(e));
  }
  /// The least of the children first ... min(first + kArity, n) - 1 (at least one).
  [[gnu::always_inline]] std::uint32_t least_child(std::uint32_t first, std::uint32_t n, bool deep) const {
    const Event<T>* c = heap_.data() + first;
    if constexpr (std::is_same_v<T, double>) {
      // A full node (all but at most one): a tournament of three comparisons of the times,
      // the winners chosen by conditional moves, not branches (a branch on which child is
      // earliest is a coin toss, and was the engine's largest source of mispredictions). If
      // any compared pair is not strictly ordered in time (a tie, or a NaN), the general
      // comparison decides instead: a branch that is almost never taken. Not in a deep heap
      // (kPrefetchFrom events on, beyond the caches): there the branches' speculation starts
      // the next level's loads before the comparisons are done, and the conditional moves'
      // wait for them was measured slower at N = 1e5 (docs/benchmarks.md, eleventh round).
      if (!deep && first + kArity <= n) [[likely]] {
        const double t0 = c[0].time, t1 = c[1].time, t2 = c[2].time, t3 = c[3].time;
        const bool b10 = t1 < t0, b32 = t3 < t2;
        const bool ordered = (b10 | (t0 < t1)) & (b32 | (t2 < t3));
        const std::uint32_t a = b10 ? 1u : 0u;
        const std::uint32_t b = b32 ? 3u : 2u;
        const double ta = c[a].time, tb = c[b].time;
        const bool bwins = tb < ta;
        if (ordered & (bwins | (ta < tb))) [[likely]] return first + (bwins ? b : a);
      }
    }
    std::uint32_t m = 0;
    for (std::uint32_t k = 1; k < kArity && first + k < n; ++k)
      if (less(c[k], c[m])) m = k;
    return first + m;
  }
  /// Places e at hole i or below it.
  template <class E>
  void sift_down(std::uint32_t i, E&& e) {
    const std::uint32_t n = static_cast<std::uint32_t>(heap_.size());
    const bool deep = n >= kPrefetchFrom;
    for (;;) {
      const std::uint32_t first = kArity * i + 1;
      if (first >= n) break;
      if (deep) prefetch_grandchildren(first, n);
      const std::uint32_t m = least_child(first, n, deep);
      if (!less(heap_[m], e)) break;
      place(i, std::move(heap_[m]));
      i = m;
    }
    place(i, std::forward<E>(e));
  }
  /// Places e at hole i or below it, e not earlier than i's parent, in a heap below
  /// kPrefetchFrom events (in a deep one going to the leaf loads lines sift_down would not
  /// need; measured slower at N = 1e5 with the tournament): the hole goes down the
  /// path of least children to a leaf, then e rises from there (Floyd). For the events an
  /// erase moves up from the last leaf, which mostly belong near the leaves (the pop's erase
  /// of the root crosses the whole heap): no comparison with e on the way down, whose
  /// outcome (go on or stop) is a mispredicted branch once a sift, and one fewer comparison a
  /// level. The place is sift_down's (the same path of least children, and e stops below the
  /// first event on it that is earlier), so the layout and heap() are unchanged, as long as
  /// no queued time is NaN (then the comparison is no order and neither sift is exact).
  template <class E>
  void sift_hole_to_leaf(std::uint32_t i, E&& e) {
    const std::uint32_t n = static_cast<std::uint32_t>(heap_.size());
    const bool deep = n >= kPrefetchFrom;
    for (;;) {
      const std::uint32_t first = kArity * i + 1;
      if (first >= n) break;
      if (deep) prefetch_grandchildren(first, n);
      const std::uint32_t m = least_child(first, n, deep);
      place(i, std::move(heap_[m]));
      i = m;
    }
    sift_up(i, std::forward<E>(e));
  }
  // A sift down from near the root (the pop: the applied event's slot rescheduled or erased)
  // crosses about nine levels at N = 1e5, the lower ones beyond the caches, each level's load
  // waiting for the one before. Loading the grandchildren (16 consecutive events, the next
  // level's four candidate sibling groups) while this level's children are compared
  // overlaps those waits. Below kPrefetchFrom events the heap stays in the caches.
  static constexpr std::uint32_t kPrefetchFrom = 1u << 14;
  [[gnu::always_inline]] void prefetch_grandchildren(std::uint32_t first, std::uint32_t n) const {
    const std::uint32_t g = kArity * first + 1;
    if (g >= n) return;
    const std::uint32_t last = std::min(n - 1, g + kArity * kArity - 1);
    const char* p = reinterpret_cast<const char*>(heap_.data() + g);
    const char* end = reinterpret_cast<const char*>(heap_.data() + last);
    for (; p <= end; p += 64) __builtin_prefetch(p);
    __builtin_prefetch(end);
  }
  template <class E>
  void place(std::uint32_t i, E&& e) {
    heap_[i] = std::forward<E>(e);
    pos_[heap_[i].slot] = i;
  }

  std::vector<Event<T>> heap_;
  std::vector<std::uint32_t> pos_;  // heap index of each slot's event, or kAbsent
  std::vector<std::uint32_t>* log_ = nullptr;
};

}  // namespace kinetri::kinetic
