// Scene: the validated content of a scene file, in plain doubles and SI units (m, kg, s).
// Invariants after read_scene: every disc lies inside [0,width] x [0,height] and no two
// discs overlap, both decided exactly (touching is allowed); masses and radii are > 0.
// The simulator converts these doubles exactly to its number type; nothing here is generic.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace kinetri::scene {

struct SceneDisc {
  double x = 0, y = 0, r = 0;
  double mass = 0;               // kg (density * pi * r^2 when a density was given)
  double vx = 0, vy = 0, w = 0;  // m/s and rad/s
  std::uint32_t colour = 0x5b7fa6;  // 0xRRGGBB
};

/// Where a disc came from, for messages: discs[index] or generators[generator][index].
struct DiscOrigin {
  std::int32_t generator = -1;  // -1: the "discs" array
  std::uint32_t index = 0;
};
std::string origin_path(const DiscOrigin& o);

struct Scene {
  std::string name, description;
  double width = 0, height = 0;
  double gravity_x = 0, gravity_y = 0;
  double restitution = 1;
  std::uint64_t seed = 0;
  std::vector<SceneDisc> discs;
  std::vector<DiscOrigin> origins;  // parallel to discs
};

/// "#rrggbb" for a colour value.
std::string colour_hex(std::uint32_t rgb);

}  // namespace kinetri::scene
