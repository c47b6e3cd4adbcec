// Same reason as portable_random.cpp: no FMA contraction, so generated scenes are
// bit-identical on every machine.
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

#include "kinetri/scene/generators.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "kinetri/scene/exact_checks.hpp"
#include "kinetri/scene/portable_random.hpp"

namespace kinetri::scene {
namespace {

std::string fmt_g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

SceneDisc make_disc(double x, double y, double r, const DiscStyle& s, Rng* rng) {
  SceneDisc d;
  d.x = x;
  d.y = y;
  d.r = r;
  d.mass = s.mass > 0 ? s.mass : s.density * std::numbers::pi * r * r;
  d.colour = s.colour;
  d.material = s.material;
  d.w = s.w;
  if (s.speed > 0 && rng) {
    double ux = 0, uy = 0;
    rng->unit_vector(ux, uy);
    d.vx = s.speed * ux;
    d.vy = s.speed * uy;
  } else {
    d.vx = s.vx;
    d.vy = s.vy;
  }
  return d;
}

double typical_radius(const Scene& s, double extra) {
  double sum = extra;
  for (const auto& d : s.discs) sum += d.r;
  return sum / static_cast<double>(s.discs.size() + 1);
}

std::string run(const RandomGen& g, Scene& scene) {
  Rng rng(g.seed);
  const BoxAtZero box = scene.box_at_zero();
  const double x0 = std::max(g.x0, box.x0), y0 = std::max(g.y0, box.y0);
  const double x1 = std::min(g.x1, box.x1), y1 = std::min(g.y1, box.y1);
  DiscGrid grid(scene.width, scene.height, typical_radius(scene, 0.5 * (g.rmin + g.rmax)),
                scene.discs.size() + g.count);
  for (std::uint32_t i = 0; i < scene.discs.size(); ++i)
    grid.insert(i, scene.discs[i].x, scene.discs[i].y, scene.discs[i].r);
  std::uint64_t attempts = 0, placed = 0;
  while (placed < g.count) {
    if (attempts >= g.max_attempts)
      return "placed only " + std::to_string(placed) + " of " + std::to_string(g.count) +
             " discs in max_attempts = " + std::to_string(g.max_attempts) +
             " tries; lower count or radius, enlarge the region, or raise max_attempts";
    ++attempts;
    const double r = g.rmin == g.rmax ? g.rmin : rng.uniform(g.rmin, g.rmax);
    if (!(2 * r <= x1 - x0 && 2 * r <= y1 - y0)) continue;
    const double x = rng.uniform(x0 + r, x1 - r), y = rng.uniform(y0 + r, y1 - r);
    if (!inside_rect(x, y, r, x0, y0, x1, y1)) continue;  // rounding at the region's edge
    bool free = true;
    grid.for_each_near(x, y, r, [&](std::uint32_t j) {
      const SceneDisc& o = scene.discs[j];
      if (free && discs_overlap(x, y, r, o.x, o.y, o.r)) free = false;
    });
    if (!free) continue;
    const auto id = static_cast<std::uint32_t>(scene.discs.size());
    scene.discs.push_back(make_disc(x, y, r, g.style, &rng));
    grid.insert(id, x, y, r);
    ++placed;
  }
  return {};
}

std::string run(const GridGen& g, Scene& scene) {
  Rng rng(g.seed);
  for (std::uint64_t row = 0; row < g.rows; ++row)
    for (std::uint64_t col = 0; col < g.cols; ++col) {
      // A single radius draws nothing, so single-radius grids keep their old bits.
      const double r = g.rmin == g.rmax ? g.rmin : rng.uniform(g.rmin, g.rmax);
      scene.discs.push_back(make_disc(g.ox + static_cast<double>(col) * g.dx,
                                      g.oy + static_cast<double>(row) * g.dy, r, g.style, &rng));
    }
  return {};
}

std::string run(const RingGen& g, Scene& scene) {
  Rng rng(g.seed);
  for (std::uint64_t k = 0; k < g.count; ++k) {
    const double a = g.phase + 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(g.count);
    scene.discs.push_back(make_disc(g.cx + g.ring_radius * portable_cos(a),
                                    g.cy + g.ring_radius * portable_sin(a), g.r, g.style, &rng));
  }
  return {};
}

std::string run(const GasGen& g, Scene& scene) {
  Rng rng(g.seed);
  const double W = scene.width, H = scene.height;
  // Radii: sampled in [rmin, rmax]; with a packing fraction they are then scaled by one
  // common factor so that sum(pi r^2) = packing_fraction * W * H.
  std::vector<double> radii(g.count);
  for (auto& r : radii) r = g.rmin == g.rmax ? g.rmin : rng.uniform(g.rmin, g.rmax);
  if (g.packing_fraction > 0) {
    double area = 0;
    for (double r : radii) area += std::numbers::pi * r * r;
    const double s = std::sqrt(g.packing_fraction * W * H / area);
    for (auto& r : radii) r *= s;
  }
  const double rmax = *std::max_element(radii.begin(), radii.end());
  const GasLattice L = choose_gas_lattice(W, H, g.count, rmax);
  if (L.nx == 0) {
    double area = 0;
    for (double r : radii) area += std::numbers::pi * r * r;
    return "the box cannot hold " + std::to_string(g.count) + " discs of radius up to " +
           fmt_g(rmax) + " m (area fraction " + fmt_g(area / (W * H)) +
           "): no square or hexagonal lattice leaves room between them";
  }
  // Which sites stay empty: a deterministic partial shuffle picks `count` of them.
  std::vector<std::uint64_t> sites(L.nx * L.ny);
  std::iota(sites.begin(), sites.end(), 0);
  for (std::uint64_t i = 0; i < g.count; ++i) std::swap(sites[i], sites[i + rng.below(sites.size() - i)]);
  std::sort(sites.begin(), sites.begin() + static_cast<std::ptrdiff_t>(g.count));
  const std::size_t first = scene.discs.size();
  for (std::uint64_t k = 0; k < g.count; ++k) {
    const std::uint64_t i = sites[k] % L.nx, j = sites[k] / L.nx;
    const double shift = (L.hexagonal && j % 2 == 1) ? 0.5 : 0.0;
    const double sx = L.mx + (static_cast<double>(i) + shift) * L.dx;
    const double sy = L.my + static_cast<double>(j) * L.dy;
    // Free room: disc i moves at most 0.49 min(d - 2 r_i, 2 (c - r_i)) (d: neighbour
    // distance, c: wall clearance; docs/scene-format.md), so
    // two neighbours keep d - delta_i - delta_j >= r_i + r_j and walls stay >= r_i away.
    const double r = radii[k];
    const double room = 0.49 * std::min(L.neighbour_distance - 2 * r, 2 * (L.wall_clearance - r));
    double ddx = 0, ddy = 0;
    rng.in_disc(room, ddx, ddy);
    SceneDisc d = make_disc(sx + ddx, sy + ddy, r, g.style, nullptr);
    scene.discs.push_back(d);
  }
  // Maxwell velocities: independent normal components, then zero total momentum, then
  // one scale factor for the requested temperature or rms speed.
  if (g.kT > 0 || g.speed > 0) {
    double px = 0, py = 0, m = 0;
    for (std::size_t k = first; k < scene.discs.size(); ++k) {
      auto& d = scene.discs[k];
      d.vx = rng.normal();
      d.vy = rng.normal();
      px += d.mass * d.vx;
      py += d.mass * d.vy;
      m += d.mass;
    }
    double ke = 0, v2 = 0;
    for (std::size_t k = first; k < scene.discs.size(); ++k) {
      auto& d = scene.discs[k];
      d.vx -= px / m;
      d.vy -= py / m;
      ke += 0.5 * d.mass * (d.vx * d.vx + d.vy * d.vy);
      v2 += d.vx * d.vx + d.vy * d.vy;
    }
    const double n = static_cast<double>(g.count);
    const double s = g.kT > 0 ? std::sqrt(g.kT * n / ke) : g.speed / std::sqrt(v2 / n);
    for (std::size_t k = first; k < scene.discs.size(); ++k) {
      scene.discs[k].vx *= s;
      scene.discs[k].vy *= s;
    }
  }
  return {};
}

}  // namespace

GasLattice choose_gas_lattice(double W, double H, std::uint64_t count, double rmax) {
  // For a lattice with nx sites a row and ny rows, D is the largest spacing that fits:
  // sites at least D apart and at least D/2 from every wall. Square: D = min(W/nx, H/ny).
  // Hexagonal (odd rows shifted by dx/2): dx = (W - D)/(nx - 1/2) >= D and the diagonal
  // hypot(dx/2, dy) >= D and 2 dy >= D with dy = (H - D)/(ny - 1), by bisection (monotone).
  GasLattice best;
  double best_d = 2 * rmax;  // must beat touching: room = D - 2 rmax > 0
  const double n0 = std::sqrt(static_cast<double>(count) * W / H);
  const auto lo = static_cast<std::uint64_t>(std::clamp(n0 / 3, 1.0, static_cast<double>(count)));
  const auto hi = static_cast<std::uint64_t>(std::clamp(3 * n0 + 3, 1.0, static_cast<double>(count)));
  for (std::uint64_t nx = lo; nx <= hi; ++nx) {
    const std::uint64_t ny = (count + nx - 1) / nx;
    if (nx > 1 && (nx - 1) * ny >= count) continue;  // a shorter row holds them as well
    const double fx = static_cast<double>(nx), fy = static_cast<double>(ny);
    {
      const double D = std::min(W / fx, H / fy);
      if (D > best_d) {
        best_d = D;
        best = {false, nx, ny, nx > 1 ? (W - D) / (fx - 1) : 0, ny > 1 ? (H - D) / (fy - 1) : 0,
                nx > 1 ? D / 2 : W / 2, ny > 1 ? D / 2 : H / 2, D, D / 2};
      }
    }
    if (nx >= 2 && ny >= 2) {
      auto fits = [&](double D) {
        const double dx = (W - D) / (fx - 0.5), dy = (H - D) / (fy - 1);
        return dx >= D && 2 * dy >= D && std::hypot(0.5 * dx, dy) >= D;  // rows j, j+2 too
      };
      double a = 0, b = std::min(W / (fx + 0.5), H);
      if (fits(b)) a = b;
      else
        for (int it = 0; it < 60; ++it) {
          const double m = 0.5 * (a + b);
          (fits(m) ? a : b) = m;
        }
      if (a > best_d) {
        best_d = a;
        best = {true, nx, ny, (W - a) / (fx - 0.5), (H - a) / (fy - 1), a / 2, a / 2, a, a / 2};
      }
    }
  }
  return best;
}

std::uint64_t generator_count(const Generator& g) {
  return std::visit([](const auto& x) -> std::uint64_t {
    if constexpr (std::is_same_v<std::decay_t<decltype(x)>, GridGen>) return x.rows * x.cols;
    else return x.count;
  }, g);
}

namespace {

void colour_layers(const Layers& layers, Scene& scene, std::size_t first) {
  if (layers.bands == 0 || layers.colours.empty() || scene.discs.size() == first) return;
  double lo = scene.discs[first].y, hi = lo;
  for (std::size_t k = first; k < scene.discs.size(); ++k)
    lo = std::min(lo, scene.discs[k].y), hi = std::max(hi, scene.discs[k].y);
  const double nb = static_cast<double>(layers.bands);
  for (std::size_t k = first; k < scene.discs.size(); ++k) {
    // Bands of equal height between the lowest and the highest centre; a disc on a
    // boundary goes up (a grid row stays one colour).
    const double t = hi > lo ? (scene.discs[k].y - lo) / (hi - lo) : 0;
    const auto band = static_cast<std::size_t>(std::min(nb - 1, std::floor(nb * t)));
    scene.discs[k].colour = layers.colours[band % layers.colours.size()];
  }
}

}  // namespace

std::string run_generator(const Generator& g, Scene& scene) {
  const std::size_t first = scene.discs.size();
  std::string msg = std::visit([&](const auto& x) { return run(x, scene); }, g);
  if (msg.empty()) std::visit([&](const auto& x) { colour_layers(x.style.layers, scene, first); }, g);
  return msg;
}

}  // namespace kinetri::scene
