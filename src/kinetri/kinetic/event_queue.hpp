// EventQueue: an indexed binary min-heap with one slot per certificate holder (an edge
// slot per half-edge, a wall slot per disc). Setting a slot replaces its event in
// O(log n), so the heap never holds stale events. Ties in time are broken by kind, then
// by the slot id: the order of equal-time events is the same on every run and machine.
#pragma once

#include <cassert>
#include <cstdint>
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

template <class T>
struct Event {
  T time;
  EventKind kind;
  std::uint32_t slot;  // which holder scheduled it
  std::uint32_t data;  // kind-specific: the wall for disc_wall
};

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
  /// (2i + 1, 2i + 2) are never earlier than it.
  const std::vector<Event<T>>& heap() const { return heap_; }

  /// Observers (the verifier) may ask for the slots every set and erase touches.
  void set_log(std::vector<std::uint32_t>* log) { log_ = log; }

  /// Schedules (or reschedules) the event of e.slot.
  void set(const Event<T>& e) {
    if (log_) log_->push_back(e.slot);
    std::uint32_t i = pos_[e.slot];
    if (i == kAbsent) {
      i = static_cast<std::uint32_t>(heap_.size());
      heap_.push_back(e);
      pos_[e.slot] = i;
      sift_up(i);
    } else {
      const bool earlier = less(e, heap_[i]);
      heap_[i] = e;
      earlier ? sift_up(i) : sift_down(i);
    }
  }

  /// Removes the event of slot, if any.
  void erase(std::uint32_t slot) {
    if (log_) log_->push_back(slot);
    const std::uint32_t i = pos_[slot];
    if (i == kAbsent) return;
    pos_[slot] = kAbsent;
    const std::uint32_t last = static_cast<std::uint32_t>(heap_.size() - 1);
    if (i != last) {
      heap_[i] = heap_[last];
      pos_[heap_[i].slot] = i;
      heap_.pop_back();
      sift_down(i);
      sift_up(i);
    } else {
      heap_.pop_back();
    }
  }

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
  void sift_up(std::uint32_t i) {
    while (i > 0) {
      const std::uint32_t parent = (i - 1) / 2;
      if (!less(heap_[i], heap_[parent])) break;
      swap_nodes(i, parent);
      i = parent;
    }
  }
  void sift_down(std::uint32_t i) {
    const std::uint32_t n = static_cast<std::uint32_t>(heap_.size());
    for (;;) {
      const std::uint32_t l = 2 * i + 1, r = l + 1;
      std::uint32_t m = i;
      if (l < n && less(heap_[l], heap_[m])) m = l;
      if (r < n && less(heap_[r], heap_[m])) m = r;
      if (m == i) return;
      swap_nodes(i, m);
      i = m;
    }
  }
  void swap_nodes(std::uint32_t i, std::uint32_t j) {
    std::swap(heap_[i], heap_[j]);
    pos_[heap_[i].slot] = i;
    pos_[heap_[j].slot] = j;
  }

  std::vector<Event<T>> heap_;
  std::vector<std::uint32_t> pos_;  // heap index of each slot's event, or kAbsent
  std::vector<std::uint32_t>* log_ = nullptr;
};

}  // namespace kinetri::kinetic
