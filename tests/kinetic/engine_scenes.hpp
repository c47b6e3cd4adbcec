// Small engine configurations for the kinetic tests, built in code so the tests do not
// depend on the scene reader.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "kinetri/kinetic/engine_config.hpp"

namespace kinetri::kinetic::testing {

/// n discs on a jittered square lattice filling a box of side `side`, radii in
/// [r_min, r_max], random velocities of scale `speed`. Non-overlapping by construction.
inline EngineConfig lattice_gas(int n, double side, double r_min, double r_max, double speed,
                                std::uint64_t seed, double gy = 0) {
  EngineConfig c;
  c.width = c.height = side;
  c.gy = gy;
  std::mt19937_64 rng(seed);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1p-53; };
  const int k = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double cell = side / k;
  for (int i = 0; i < n; ++i) {
    const int row = i / k, col = i % k;
    const double r = r_min + (r_max - r_min) * uniform();
    const double room = cell / 2 - r;  // > 0 required
    const double x = (col + 0.5) * cell + (2 * uniform() - 1) * room * 0.9;
    const double y = (row + 0.5) * cell + (2 * uniform() - 1) * room * 0.9;
    const double angle = 2 * M_PI * uniform();
    c.discs.push_back({x, y, r, r * r, speed * std::cos(angle), speed * std::sin(angle)});
  }
  return c;
}

}  // namespace kinetri::kinetic::testing
