// The engine's configuration from a validated scene: the one place where scene doubles
// become engine input (the CLI, benchmarks and tests share it).
#pragma once

#include "kinetri/kinetic/engine_config.hpp"
#include "kinetri/scene/scene.hpp"

namespace kinetri::kinetic {

inline Oscillation engine_oscillation(const scene::SceneOscillation& o) {
  return {o.amplitude, o.frequency, o.phase};
}

inline EngineConfig engine_config(const scene::Scene& s) {
  EngineConfig c;
  c.width = s.width;
  c.height = s.height;
  c.gx = s.gravity_x;
  c.gy = s.gravity_y;
  c.restitution = s.restitution;
  c.materials = static_cast<std::uint32_t>(s.materials.size());
  // Empty laws (a scene without friction, beta0 or contacts) keep the engine's
  // frictionless e = restitution path; otherwise the full symmetric table.
  c.laws.reserve(s.laws.size());
  for (const scene::SceneContactLaw& l : s.laws) c.laws.push_back({l.e, l.mu, l.beta0});
  for (int w = 0; w < 4; ++w)
    c.walls[w] = {engine_oscillation(s.walls[w].normal), engine_oscillation(s.walls[w].tangential),
                  s.walls[w].material};
  c.tc = s.tc;
  c.discs.reserve(s.discs.size());
  for (const scene::SceneDisc& d : s.discs) c.discs.push_back({d.x, d.y, d.r, d.mass, d.vx, d.vy, d.w, d.material});
  return c;
}

}  // namespace kinetri::kinetic
