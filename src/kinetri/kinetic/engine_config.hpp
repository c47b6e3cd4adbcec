// What the engine is built from: plain doubles, independent of the scene file format
// (the CLI converts a validated Scene into this), and what it reports.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace kinetri::kinetic {

struct DiscInit {
  double x, y, r, mass;
  double vx = 0, vy = 0;
};

struct EngineConfig {
  double width = 1, height = 1;  // the box [0, width] x [0, height], static walls
  double gx = 0, gy = 0;         // uniform gravity
  double restitution = 1;        // normal restitution e for every impact
  /// Collision detection: the kinetic triangulation, or every pair of discs (O(n^2) per
  /// event; the reference that tests compare the triangulation against).
  enum class Detection { triangulation, all_pairs } detection = Detection::triangulation;
  std::vector<DiscInit> discs;
};

struct EventCounts {
  std::uint64_t total = 0, flip = 0, hull = 0, disc_disc = 0, disc_wall = 0;
};

/// Why a run stopped.
enum class StopReason { until_reached, max_events, no_more_events, error };

/// Thrown for a configuration the engine cannot simulate (a clear message for the user).
struct UnsupportedScene : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace kinetri::kinetic
