// Scene: the validated content of a scene file, in plain doubles and SI units (m, kg, s).
// Invariants after read_scene: every disc lies inside the box with its walls at their
// t = 0 positions and no two discs overlap, both decided exactly (touching is allowed);
// masses and radii are > 0; every material index is valid; `laws` is empty or holds
// materials^2 symmetric entries with e in [0, 1], mu >= 0, beta0 in [-1, 1]; no pair of
// opposite walls' normal oscillations can close the box on its largest disc.
// The simulator converts these doubles exactly to its number type; nothing here is generic.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace kinetri::scene {

/// The two materials every scene has: discs that name none, walls that name none.
inline constexpr std::uint32_t kDefaultMaterial = 0;
inline constexpr std::uint32_t kWallMaterial = 1;

struct SceneDisc {
  double x = 0, y = 0, r = 0;
  double mass = 0;               // kg (density * pi * r^2 when a density was given)
  double vx = 0, vy = 0, w = 0;  // m/s and rad/s
  std::uint32_t colour = 0x5b7fa6;  // 0xRRGGBB
  std::uint32_t material = kDefaultMaterial;  // index into Scene::materials
};

/// Where a disc came from, for messages: discs[index] or generators[generator][index].
struct DiscOrigin {
  std::int32_t generator = -1;  // -1: the "discs" array
  std::uint32_t index = 0;
};
std::string origin_path(const DiscOrigin& o);

struct SceneMaterial {
  std::string name;
  double density = 1;  // kg/m^2 for discs of this material that give neither density nor mass
  double bulk_density = 0, thickness = 0;   // kg/m^3 and m when given so (density = product)
  std::optional<std::uint32_t> colour;      // for discs of this material without a colour
};

/// The impact law of one pair of materials (the engine's ContactLaw).
struct SceneContactLaw {
  double e = 1, mu = 0, beta0 = 0;
};

/// A sinusoidal displacement A sin(2 pi f t + phase). With A = 0 or f = 0 there is no
/// motion at all (the wall stays on its line whatever the phase), as in the engine.
struct SceneOscillation {
  double amplitude = 0, frequency = 0, phase = 0;
  bool active() const { return amplitude != 0 && frequency != 0; }
  /// A sin(phase) (0 when inactive), from portable_sin: the same bits on every machine.
  double displacement_at_zero() const;
  /// Peak acceleration A (2 pi f)^2 in m/s^2.
  double peak_acceleration() const;
};

enum WallSide : int { kLeft = 0, kRight = 1, kBottom = 2, kTop = 3 };
inline constexpr const char* kWallNames[4] = {"left", "right", "bottom", "top"};

/// A wall: `normal` moves it along +x (left, right) or +y (bottom, top); `tangential`
/// along the wall itself, +y (left, right) or +x (bottom, top).
struct SceneWall {
  SceneOscillation normal, tangential;
  std::uint32_t material = kWallMaterial;
};

/// The box at t = 0: [x0, x1] x [y0, y1] with each wall displaced by its normal oscillation.
struct BoxAtZero {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct Scene {
  std::string name, description;
  double width = 0, height = 0;
  double gravity_x = 0, gravity_y = 0;
  /// Defaults of the impact law for every pair of materials not listed in "contacts".
  double restitution = 1, friction = 0, beta0 = 0;
  std::uint64_t seed = 0;
  /// [0] "default", [1] "wall", then the file's other materials in name order.
  std::vector<SceneMaterial> materials = {{"default", 1, 0, 0, std::nullopt},
                                         {"wall", 1, 0, 0, std::nullopt}};
  /// laws[a * materials.size() + b] (symmetric); empty when the file gives no friction,
  /// beta0 or contacts: then every impact is frictionless with e = restitution (format
  /// version 1 before materials existed).
  std::vector<SceneContactLaw> laws;
  std::array<SceneWall, 4> walls;  // left, right, bottom, top
  double tc = 1e-5;                // TC model duration (s); 0 disables it
  std::vector<SceneDisc> discs;
  std::vector<DiscOrigin> origins;  // parallel to discs
  /// Periodic boundaries (docs/periodic.md). Both: no walls and no gravity, disc centres
  /// in [0, width) x [0, height), a disc may straddle the seam. One (a cylinder): that
  /// direction as on the torus, the other walled (its two walls, gravity along it allowed).
  bool periodic_x = false, periodic_y = false;

  BoxAtZero box_at_zero() const;
  /// The law between two materials (the default law when `laws` is empty).
  SceneContactLaw law(std::uint32_t a, std::uint32_t b) const;
  /// The index of a material by name, if any.
  std::optional<std::uint32_t> material_index(const std::string& name) const;
};

/// "#rrggbb" for a colour value.
std::string colour_hex(std::uint32_t rgb);

}  // namespace kinetri::scene
