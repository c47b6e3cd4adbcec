// The engine's configuration from a validated scene: the one place where scene doubles
// become engine input (the CLI, benchmarks and tests share it).
#pragma once

#include "kinetri/kinetic/engine_config.hpp"
#include "kinetri/scene/scene.hpp"

namespace kinetri::kinetic {

inline EngineConfig engine_config(const scene::Scene& s) {
  EngineConfig c;
  c.width = s.width;
  c.height = s.height;
  c.gx = s.gravity_x;
  c.gy = s.gravity_y;
  c.restitution = s.restitution;
  c.discs.reserve(s.discs.size());
  for (const scene::SceneDisc& d : s.discs) c.discs.push_back({d.x, d.y, d.r, d.mass, d.vx, d.vy});
  return c;
}

}  // namespace kinetri::kinetic
