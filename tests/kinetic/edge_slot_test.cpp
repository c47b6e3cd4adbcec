// Every queued edge event sits at its edge's slot (the smaller half-edge): schedule_edge
// relies on it and never erases the twin's event (engine_impl.hpp). Checked after every
// event on the plane and on the torus, and the check itself shown to catch a misplaced event.
#include <gtest/gtest.h>

#include <sstream>

#include "kinetic/engine_scenes.hpp"
#include "kinetri/kinetic/engine.hpp"
#include "kinetri/kinetic/engine_inspector.hpp"
#include "support/periodic_scenes.hpp"

namespace kinetri::kinetic {
namespace {

void expect_events_at_edge_slots(const EngineConfig& config, std::uint64_t events) {
  Engine<double> engine(config);
  ASSERT_TRUE(engine.has_triangulation());
  for (std::uint64_t seen = 1; seen <= events; ++seen) {
    ASSERT_EQ(engine.run(1e9, 1, {}), StopReason::max_events) << engine.error();
    std::ostringstream why;
    ASSERT_TRUE(engine.events_at_edge_slots(&why)) << "after event " << seen << ": " << why.str();
  }
  EXPECT_EQ(engine.counts().total, events);
  EXPECT_GT(engine.counts().flip, 100u);
  EXPECT_TRUE(engine.error().empty()) << engine.error();
}

TEST(EdgeSlots, EveryEventSitsAtItsEdgesSlotOnThePlane) {
  expect_events_at_edge_slots(testing::lattice_gas(60, 1.0, 0.005, 0.06, 1.0, 2), 20000);
  expect_events_at_edge_slots(testing::lattice_gas(50, 1.0, 0.02, 0.05, 1.0, 3, -9.81), 20000);
}

TEST(EdgeSlots, EveryEventSitsAtItsEdgesSlotOnTheTorus) {
  expect_events_at_edge_slots(testing::periodic_gas(64, 1.0, 0.03, 0.05, 1.0, 4), 20000);
}

TEST(EdgeSlots, AnEventAtTheOtherHalfEdgeFailsTheCheck) {
  Engine<double> engine(testing::lattice_gas(40, 1.0, 0.05, 0.05, 1.0, 1));
  engine.run(1e9, 500, {});
  ASSERT_TRUE(engine.events_at_edge_slots());
  ASSERT_TRUE(engine.triangulation_is_valid());
  // Move the first queued interior edge event to its edge's other half-edge.
  using I = EngineInspector<double>;
  const auto& tds = engine.tds();
  bool moved = false;
  for (triangulation::HalfEdge h = 0; h < 3 * tds.face_capacity() && !moved; ++h) {
    if (!tds.face_alive(h / 3)) continue;
    const triangulation::HalfEdge tw = tds.twin(h);
    if (!(h < tw) || !I::queue(engine).contains(h)) continue;
    Event<double> ev = I::queue(engine).at(h);
    ASSERT_TRUE(I::erase_event(engine, h));
    ev.slot = tw;
    I::set_event(engine, ev);
    moved = true;
  }
  ASSERT_TRUE(moved);
  std::ostringstream why;
  EXPECT_FALSE(engine.events_at_edge_slots(&why));
  EXPECT_NE(why.str().find("not at its edge's slot"), std::string::npos) << why.str();
  EXPECT_FALSE(engine.triangulation_is_valid());
}

}  // namespace
}  // namespace kinetri::kinetic
