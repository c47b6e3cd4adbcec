// What the engine is built from: plain doubles, independent of the scene file format
// (the CLI converts a validated Scene into this), and what it reports.
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace kinetri::kinetic {

struct DiscInit {
  double x, y, r, mass;
  double vx = 0, vy = 0;
  double w = 0;                // angular velocity, rad/s (counterclockwise positive)
  std::uint32_t material = 0;  // index into EngineConfig::materials
};

/// The impact law between two materials (Walton: normal restitution e, Coulomb friction
/// mu, tangential restitution beta0 in [-1, 1]; beta0 = 0 with mu > 0 is rigid Coulomb).
struct ContactLaw {
  double e = 1, mu = 0, beta0 = 0;
};

/// A sinusoidal displacement A sin(2 pi f t + phase) (metres, hertz, radians).
struct Oscillation {
  double amplitude = 0, frequency = 0, phase = 0;
  bool active() const { return amplitude != 0 && frequency != 0; }
  /// The displacement at time t in double (for checks and pictures; the engine evaluates
  /// it in its own number type).
  double displacement_at(double t) const {
    return active() ? amplitude * std::sin(2 * 3.14159265358979323846 * frequency * t + phase) : 0.0;
  }
};

/// One wall of the box: at rest on its line (x = 0, x = width, y = 0, y = height) and
/// displaced by `normal` along the positive axis it is normal to (+x for the left and
/// right walls, +y for the bottom and top: a box shaken as a whole has equal normal
/// oscillations on opposite walls) and by `tangential` along the positive axis it lies
/// on (+y for the left and right walls, +x for the bottom and top). The tangential motion
/// changes no gap; it enters impacts through the wall's velocity (friction).
struct WallInit {
  Oscillation normal, tangential;
  std::uint32_t material = 0;  // index into EngineConfig::materials
};

struct EngineConfig {
  double width = 1, height = 1;  // the box [0, width] x [0, height], static walls
  double gx = 0, gy = 0;         // uniform gravity
  double restitution = 1;        // e for every impact when `laws` is empty (frictionless)
  /// Impact laws by pair of materials: laws[a * materials + b], symmetric, materials^2
  /// entries; empty means every impact is frictionless with e = restitution.
  std::uint32_t materials = 1;
  std::vector<ContactLaw> laws;
  /// Walls in the order left, right, bottom, top.
  WallInit walls[4];
  /// The TC model (Luding & McNamara): an impact is elastic and frictionless when either
  /// disc had an impact within the last tc seconds. 0 disables it.
  double tc = 1e-5;
  /// Collision detection: the kinetic triangulation, or every pair of discs (O(n^2) per
  /// event; the reference that tests compare the triangulation against).
  enum class Detection { triangulation, all_pairs } detection = Detection::triangulation;
  /// Certified mode (`--number certified`, double only): every decision the engine takes
  /// (event order, whether and when a certificate fails, signs at now) is the exact one for
  /// the state it holds; the double filter decides when it can prove its answer, exact
  /// rational arithmetic decides the rest (docs/certified.md).
  bool certified = false;
  std::vector<DiscInit> discs;
  /// Periodic boundaries (docs/periodic.md): no walls in a periodic direction, the box is
  /// one cell of the lattice. Only both directions together are supported.
  bool periodic_x = false, periodic_y = false;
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
