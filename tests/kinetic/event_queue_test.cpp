// EventQueue against a reference: random sets, reschedules and erases, with many time
// ties, checked after every operation against a std::set ordered by EventQueue::less.
// The engine's event sequence depends only on the top of this order, so any heap layout
// must give the same top, contents and positions as the reference.
#include "kinetri/kinetic/event_queue.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <random>
#include <set>
#include <tuple>

namespace kinetri::kinetic {
namespace {

template <class T>
class EventQueueTest : public ::testing::Test {
 protected:
  void SetUp() override { number::set_mpfr_bits(200); }
};

using FloatTypes = ::testing::Types<double, long double, number::Float128, number::Mpfr>;
TYPED_TEST_SUITE(EventQueueTest, FloatTypes);

template <class T>
struct ByLess {
  bool operator()(const Event<T>& a, const Event<T>& b) const { return EventQueue<T>::less(a, b); }
};

TYPED_TEST(EventQueueTest, MatchesAnOrderedSetUnderRandomOperations) {
  using T = TypeParam;
  for (const std::uint32_t slots : {1u, 2u, 5u, 17u, 300u}) {
    std::mt19937 rng(slots);
    EventQueue<T> q;
    q.resize(slots);
    std::set<Event<T>, ByLess<T>> ref;
    std::map<std::uint32_t, Event<T>> of_slot;
    std::vector<std::uint32_t> log;
    q.set_log(&log);
    std::size_t logged = 0;
    for (int op = 0; op < 4000; ++op) {
      const std::uint32_t s = static_cast<std::uint32_t>(rng() % slots);
      const int what = static_cast<int>(rng() % 10);
      std::uint32_t touched = s;
      if (what < 6) {
        // Few distinct times, so ties in time (broken by kind, then slot) are common.
        const Event<T> e{T(static_cast<double>(rng() % 16) / 4), static_cast<EventKind>(rng() % 4), s,
                         static_cast<std::uint32_t>(rng() % 3)};
        if (of_slot.count(s)) ref.erase(of_slot.at(s));
        ref.insert(e);
        of_slot.insert_or_assign(s, e);
        q.set(e);
      } else if (what < 9) {
        if (of_slot.count(s)) {
          ref.erase(of_slot.at(s));
          of_slot.erase(s);
        }
        q.erase(s);
      } else {
        // Pop the top, as the engine does.
        if (ref.empty()) continue;
        const Event<T> top = *ref.begin();
        ASSERT_EQ(q.top().slot, top.slot);
        touched = top.slot;
        ref.erase(ref.begin());
        of_slot.erase(top.slot);
        q.erase(top.slot);
      }
      ASSERT_EQ(log.size(), ++logged) << "every set and erase is logged once";
      ASSERT_EQ(log.back(), touched);
      ASSERT_EQ(q.size(), ref.size());
      ASSERT_EQ(q.empty(), ref.empty());
      if (!ref.empty()) {
        const Event<T>& top = q.top();
        const Event<T>& want = *ref.begin();
        ASSERT_TRUE(top.time == want.time && top.kind == want.kind && top.slot == want.slot &&
                    top.data == want.data)
            << "slots " << slots << ", operation " << op;
      }
      for (std::uint32_t k = 0; k < slots; ++k) {
        ASSERT_EQ(q.contains(k), of_slot.count(k) == 1) << "slot " << k;
        if (q.contains(k)) {
          const Event<T>& e = q.at(k);
          const Event<T>& want = of_slot.at(k);
          ASSERT_EQ(e.slot, k);
          ASSERT_TRUE(e.time == want.time && e.kind == want.kind && e.data == want.data) << "slot " << k;
        }
      }
    }
    // Draining gives the reference order.
    while (!ref.empty()) {
      ASSERT_EQ(q.top().slot, ref.begin()->slot);
      q.erase(ref.begin()->slot);
      ref.erase(ref.begin());
    }
    EXPECT_TRUE(q.empty());
    q.set({T(1), EventKind::flip, 0, 0});
    q.clear();
    EXPECT_TRUE(q.empty());
    EXPECT_FALSE(q.contains(0));
  }
}

// The order itself, against std::tuple's lexicographic order of (time, kind, slot), which
// owes nothing to EventQueue::less: every pair of events built from times with ties, signed
// zeros, subnormals and infinities, every kind, slots at the ends of their range and data
// (which never decides) at both ends of its own.
template <class T>
std::tuple<T, int, std::uint32_t> ordered_as(const Event<T>& e) {
  return {e.time, static_cast<int>(e.kind), e.slot};
}

template <class T>
std::vector<double> awkward_times() {
  const double inf = std::numeric_limits<double>::infinity();
  const double sub = std::numeric_limits<double>::denorm_min();
  return {-inf, -1e300, -1.5, -sub, -0.0, 0.0, sub, 0.25, 1.0, 1.0 + 0x1p-52, 1e300, inf};
}

TYPED_TEST(EventQueueTest, LessIsTheLexicographicOrderOfTimeKindSlot) {
  using T = TypeParam;
  const std::uint32_t data_max = Event<T>::kDataLimit - 1;
  std::vector<Event<T>> events;
  for (const double t : awkward_times<T>())
    for (int k = 0; k < 4; ++k)
      for (const std::uint32_t slot : {0u, 1u, 0xFFFFFFu, 0x1000000u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFEu})
        for (const std::uint32_t data : {0u, 1u, data_max}) events.push_back({T(t), static_cast<EventKind>(k), slot, data});
  for (const Event<T>& a : events)
    for (const Event<T>& b : events) {
      const bool want = ordered_as(a) < ordered_as(b);
      ASSERT_EQ(EventQueue<T>::less(a, b), want)
          << "times " << number::NumberTraits<T>::to_double(a.time) << ", " << number::NumberTraits<T>::to_double(b.time)
          << "; kinds " << int(a.kind) << ", " << int(b.kind) << "; slots " << a.slot << ", " << b.slot << "; data "
          << a.data << ", " << b.data;
    }
  // -0.0 and +0.0 are the same time: kind, then slot decide, either way round.
  EXPECT_TRUE(EventQueue<T>::less({T(0.0), EventKind::flip, 9, 0}, {T(-0.0), EventKind::hull, 1, 0}));
  EXPECT_TRUE(EventQueue<T>::less({T(-0.0), EventKind::flip, 9, 0}, {T(0.0), EventKind::hull, 1, 0}));
  EXPECT_TRUE(EventQueue<T>::less({T(0.0), EventKind::hull, 1, 0}, {T(-0.0), EventKind::hull, 2, 0}));
  EXPECT_TRUE(EventQueue<T>::less({T(-0.0), EventKind::hull, 1, 0}, {T(0.0), EventKind::hull, 2, 0}));
}

// The queue against a reference that shares nothing with it: a std::set of (time, kind,
// slot) tuples. Random sets (new slots and reschedules), erases (of queued and absent
// slots), pops, the engine's pop-and-reschedule of the top's slot, and erases followed by
// a set of the same slot, with times drawn from a small pool of ties, signed zeros and
// infinities. After every operation: the top, the size, every slot's event, and the heap
// property over heap(); at the end, draining gives the reference order.
TYPED_TEST(EventQueueTest, MatchesATupleSetWithSignedZerosInfinitiesAndTies) {
  using T = TypeParam;
  const std::vector<double> times = awkward_times<T>();
  for (const std::uint32_t slots : {1u, 3u, 4u, 5u, 21u, 85u, 200u}) {
    std::mt19937 rng(1000 + slots);
    EventQueue<T> q;
    q.resize(slots);
    std::set<std::tuple<T, int, std::uint32_t>> ref;
    std::map<std::uint32_t, Event<T>> of_slot;
    const auto draw = [&](std::uint32_t s) {
      return Event<T>{T(times[rng() % times.size()]), static_cast<EventKind>(rng() % 4), s,
                      static_cast<std::uint32_t>(rng() % 2 ? rng() % 7 : Event<T>::kDataLimit - 1)};
    };
    const auto set = [&](const Event<T>& e) {
      if (of_slot.count(e.slot)) ref.erase(ordered_as(of_slot.at(e.slot)));
      ref.insert(ordered_as(e));
      of_slot.insert_or_assign(e.slot, e);
      q.set(e);
    };
    const auto erase = [&](std::uint32_t s) {
      if (of_slot.count(s)) {
        ref.erase(ordered_as(of_slot.at(s)));
        of_slot.erase(s);
      }
      q.erase(s);
    };
    for (int op = 0; op < 3000; ++op) {
      const std::uint32_t s = static_cast<std::uint32_t>(rng() % slots);
      const int what = static_cast<int>(rng() % 16);
      if (what < 7) {
        set(draw(s));
      } else if (what < 10) {
        erase(s);
      } else if (what < 12) {
        erase(s);
        set(draw(s));
      } else if (!ref.empty()) {
        const std::uint32_t top = std::get<2>(*ref.begin());
        ASSERT_EQ(q.top().slot, top) << "slots " << slots << ", operation " << op;
        erase(top);
        if (what < 15) set(draw(top));  // the engine reschedules the applied event's edge
      }
      ASSERT_EQ(q.size(), ref.size());
      if (!ref.empty()) ASSERT_EQ(ordered_as(q.top()), *ref.begin()) << "slots " << slots << ", operation " << op;
      const std::vector<Event<T>>& heap = q.heap();
      for (std::size_t c = 1; c < heap.size(); ++c)
        ASSERT_FALSE(ordered_as(heap[c]) < ordered_as(heap[(c - 1) / EventQueue<T>::kArity]))
            << "heap property at " << c << ", slots " << slots << ", operation " << op;
      for (std::uint32_t k = 0; k < slots; ++k) {
        ASSERT_EQ(q.contains(k), of_slot.count(k) == 1) << "slot " << k;
        if (q.contains(k)) {
          const Event<T>& e = q.at(k);
          const Event<T>& want = of_slot.at(k);
          ASSERT_TRUE(e.slot == k && ordered_as(e) == ordered_as(want) && e.data == want.data) << "slot " << k;
        }
      }
    }
    while (!ref.empty()) {
      ASSERT_EQ(ordered_as(q.top()), *ref.begin());
      q.erase(q.top().slot);
      ref.erase(ref.begin());
    }
    EXPECT_TRUE(q.empty());
  }
}

// A heap past EventQueue's prefetch threshold (16,384 events: the sift down then also loads
// the grandchildren), with the largest data an Event holds: the same top as the reference
// after every operation, and every slot's event at the end.
TEST(EventQueueLarge, MatchesAnOrderedSetBeyondThePrefetchThreshold) {
  using T = double;
  const std::uint32_t slots = 60000;
  std::mt19937 rng(7);
  EventQueue<T> q;
  q.resize(slots);
  std::set<Event<T>, ByLess<T>> ref;
  std::map<std::uint32_t, Event<T>> of_slot;
  const std::uint32_t data_max = Event<T>::kDataLimit - 1;
  for (int op = 0; op < 400000; ++op) {
    const std::uint32_t s = static_cast<std::uint32_t>(rng() % slots);
    const int what = op < 100000 ? 0 : static_cast<int>(rng() % 20);  // 70% sets, 15% erases, 15% pops
    if (what < 14) {
      const std::uint32_t data = rng() % 2 ? data_max : static_cast<std::uint32_t>(rng() % 5);
      const Event<T> e{static_cast<double>(rng() % 4096) / 64, static_cast<EventKind>(rng() % 4), s, data};
      ASSERT_EQ(e.data, data);
      if (of_slot.count(s)) ref.erase(of_slot.at(s));
      ref.insert(e);
      of_slot.insert_or_assign(s, e);
      q.set(e);
    } else if (what < 17) {
      if (of_slot.count(s)) {
        ref.erase(of_slot.at(s));
        of_slot.erase(s);
      }
      q.erase(s);
    } else if (!ref.empty()) {
      const Event<T> top = *ref.begin();
      ASSERT_EQ(q.top().slot, top.slot) << "operation " << op;
      ref.erase(ref.begin());
      of_slot.erase(top.slot);
      q.erase(top.slot);
    }
    ASSERT_EQ(q.size(), ref.size());
    if (!ref.empty()) {
      const Event<T>& top = q.top();
      const Event<T>& want = *ref.begin();
      ASSERT_TRUE(top.time == want.time && top.kind == want.kind && top.slot == want.slot && top.data == want.data)
          << "operation " << op;
    }
  }
  EXPECT_GE(q.size(), 16384u) << "the heap should have been past the prefetch threshold";
  for (std::uint32_t k = 0; k < slots; ++k) {
    ASSERT_EQ(q.contains(k), of_slot.count(k) == 1) << "slot " << k;
    if (q.contains(k)) {
      const Event<T>& e = q.at(k);
      const Event<T>& want = of_slot.at(k);
      ASSERT_TRUE(e.slot == k && e.time == want.time && e.kind == want.kind && e.data == want.data) << "slot " << k;
    }
  }
  while (!ref.empty()) {
    ASSERT_EQ(q.top().slot, ref.begin()->slot);
    q.erase(ref.begin()->slot);
    ref.erase(ref.begin());
  }
  EXPECT_TRUE(q.empty());
}

}  // namespace
}  // namespace kinetri::kinetic
