// Scene generators: random (rejection sampling), poured (the same, at rest: the seed
// paper's poured start), grid, ring and gas (a lattice fill at a given area fraction with
// Maxwell velocities); any of them may colour its discs in horizontal layers. Parameters
// arrive validated by the reader; generation is deterministic across machines
// (portable_random.hpp). Each returns an error message (empty on success) and appends its
// discs; placement never overlaps existing discs for random and poured, while grid, ring
// and gas overlaps are left to validation.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "kinetri/scene/scene.hpp"

namespace kinetri::scene {

/// Colours by initial height: the generator's centres span [ymin, ymax]; band b of
/// `bands` equal bands (b = floor(bands (y - ymin) / (ymax - ymin)), the top centre in the
/// last) is coloured colours[b % colours.size()], from the bottom up.
struct Layers {
  std::uint32_t bands = 0;  // 0: no layers
  std::vector<std::uint32_t> colours;
};

/// Per-disc properties shared by all generators.
struct DiscStyle {
  double density = 1;   // kg/m^2, used when mass <= 0
  double mass = 0;      // kg, > 0 overrides density
  std::uint32_t colour = 0x5b7fa6;
  double vx = 0, vy = 0;  // common velocity
  double speed = 0;       // > 0: random direction of this magnitude (replaces v)
  double w = 0;
  std::uint32_t material = kDefaultMaterial;
  Layers layers;  // generators only; replaces colour
};

/// random and poured (poured: the reader refuses v and speed, so the discs start at rest).
struct RandomGen {
  std::uint64_t count = 0;
  double rmin = 0, rmax = 0;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // region (clipped to the box at t = 0)
  std::uint64_t seed = 0;
  std::uint64_t max_attempts = 0;
  DiscStyle style;
};

struct GridGen {
  std::uint64_t rows = 0, cols = 0;
  double ox = 0, oy = 0, dx = 0, dy = 0;
  double rmin = 0, rmax = 0;  // equal: one radius; else each disc's drawn uniformly, row by row
  std::uint64_t seed = 0;
  DiscStyle style;
};

struct RingGen {
  std::uint64_t count = 0;
  double cx = 0, cy = 0, ring_radius = 0, r = 0, phase = 0;
  std::uint64_t seed = 0;
  DiscStyle style;
};

struct GasGen {
  std::uint64_t count = 0;
  double packing_fraction = 0;  // > 0 when given
  double rmin = 0, rmax = 0;    // 0: derived from packing_fraction
  double kT = -1, speed = -1;   // at most one >= 0
  std::uint64_t seed = 0;
  DiscStyle style;
};

using Generator = std::variant<RandomGen, GridGen, RingGen, GasGen>;

std::uint64_t generator_count(const Generator& g);

/// Appends the generator's discs to scene.discs (origins are set by the caller), then
/// colours them in layers if the style asks for it.
std::string run_generator(const Generator& g, Scene& scene);

/// The chosen lattice of a gas fill (exposed for tests and documentation).
struct GasLattice {
  bool hexagonal = false;
  std::uint64_t nx = 0, ny = 0;
  double dx = 0, dy = 0;           // site (i, j) is at (mx + (i + s_j) dx, my + j dy),
  double mx = 0, my = 0;           // s_j = 1/2 on odd rows of a hexagonal lattice, else 0
  double neighbour_distance = 0;   // lower bound on the site-to-site distance
  double wall_clearance = 0;       // lower bound on the site-to-wall distance
};
/// The lattice (square or hexagonal, any row length) with the largest spacing for
/// `count` sites, or nx == 0 when none leaves room (spacing > 2 rmax, clearance > rmax).
GasLattice choose_gas_lattice(double width, double height, std::uint64_t count, double rmax);

}  // namespace kinetri::scene
