// Periodic test scenes built in code (the torus and the cylinder, docs/periodic.md) and the
// whole-state checks the periodic engine tests run after events; shared by
// tests/kinetic/periodic_test.cpp, tests/kinetic/periodic_cylinder_test.cpp and
// tests/verify/periodic_verifier_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>

#include "kinetic/engine_scenes.hpp"
#include "kinetri/kinetic/engine.hpp"

namespace kinetri::kinetic::testing {

/// A jittered lattice gas made periodic: shifted by half a lattice cell and wrapped, so a
/// column and a row of discs straddle the seams at t = 0; zero total momentum.
inline EngineConfig periodic_gas(int n, double side, double r_min, double r_max, double speed,
                                 std::uint64_t seed) {
  EngineConfig c = lattice_gas(n, side, r_min, r_max, speed, seed);
  c.periodic_x = c.periodic_y = true;
  const double k = std::ceil(std::sqrt(static_cast<double>(n)));
  const double shift = 0.5 * side / k;
  double px = 0, py = 0, m = 0;
  for (DiscInit& d : c.discs) {
    d.x = std::fmod(d.x + shift, side);
    d.y = std::fmod(d.y + shift, side);
    px += d.mass * d.vx, py += d.mass * d.vy, m += d.mass;
  }
  for (DiscInit& d : c.discs) d.vx -= px / m, d.vy -= py / m;
  return c;
}

enum class Axis { x, y };

/// A jittered lattice gas of nx x ny discs in a width x height box, periodic along `axis`
/// with walls along the other (a cylinder): shifted by half a lattice cell along the
/// periodic axis and wrapped, so a column (or row) of discs straddles the seam at t = 0;
/// zero total momentum.
inline EngineConfig cylinder_gas(Axis axis, int nx, int ny, double width, double height, double r_min,
                                 double r_max, double speed, std::uint64_t seed) {
  EngineConfig c;
  c.width = width;
  c.height = height;
  (axis == Axis::x ? c.periodic_x : c.periodic_y) = true;
  std::mt19937_64 rng(seed);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1p-53; };
  const double cw = width / nx, ch = height / ny;
  double px = 0, py = 0, m = 0;
  for (int row = 0; row < ny; ++row)
    for (int col = 0; col < nx; ++col) {
      const double r = r_min + (r_max - r_min) * uniform();
      const double rx = cw / 2 - r, ry = ch / 2 - r;  // > 0 required
      double x = (col + 0.5) * cw + (2 * uniform() - 1) * rx * 0.9;
      double y = (row + 0.5) * ch + (2 * uniform() - 1) * ry * 0.9;
      if (axis == Axis::x) x = std::fmod(x + cw / 2, width);
      else y = std::fmod(y + ch / 2, height);
      const double angle = 2 * M_PI * uniform();
      c.discs.push_back({x, y, r, r * r, speed * std::cos(angle), speed * std::sin(angle)});
      px += r * r * speed * std::cos(angle), py += r * r * speed * std::sin(angle), m += r * r;
    }
  for (DiscInit& d : c.discs) d.vx -= px / m, d.vy -= py / m;
  return c;
}

/// sum m |v|: the scale of momentum tolerances.
template <class T>
double momentum_scale(const Engine<T>& engine) {
  using Tr = number::NumberTraits<T>;
  double s = 0;
  for (std::uint32_t i = 0; i < engine.size(); ++i)
    s += Tr::to_double(engine.mass(i)) *
         std::hypot(Tr::to_double(engine.velocity(i).x), Tr::to_double(engine.velocity(i).y));
  return s;
}

/// Runs `events` events of a periodic engine (torus or cylinder), calling on_event(e, ev)
/// after each; after every check_every-th event, at the engine's check time (when it lies
/// after now), the triangulation is valid and regular, every pair near contact is an edge
/// and nothing overlaps. Then every event ran, without an engine error, and more than half
/// of the checks were made. Returns the number of checks made.
template <class T, class OnEvent>
std::uint64_t run_checking_periodic_state(Engine<T>& engine, std::uint64_t events, int check_every,
                                          OnEvent on_event) {
  std::uint64_t seen = 0, checked = 0;
  engine.run(1e9, events, [&](const Engine<T>& e, const Event<T>& ev) {
    ++seen;
    on_event(e, ev);
    if (seen % check_every) return;
    const T t = e.check_time();
    if (!(t > e.now())) return;
    ++checked;
    std::ostringstream out;
    ASSERT_TRUE(e.triangulation_is_valid(&out, t)) << "after event " << seen << ": " << out.str();
    ASSERT_TRUE(e.contact_edge_violations(1e-9, t).empty()) << "after event " << seen;
    ASSERT_LE(e.current_max_overlap(t), 1e-12) << "after event " << seen;
  });
  EXPECT_EQ(engine.counts().total, events) << engine.error();
  EXPECT_TRUE(engine.error().empty()) << engine.error();
  EXPECT_GT(checked, events / check_every / 2);
  return checked;
}

/// A flip event's quadrilateral on the engine's images: the cells of its four corners
/// (origin's first) and its discs (origin, target, the two apexes).
struct FlipQuad {
  triangulation::Cell cells[4];
  triangulation::VertexId discs[4];
};
template <class T>
FlipQuad flip_quad(const Engine<T>& e, triangulation::HalfEdge h) {
  FlipQuad f;
  triangulation::quad_cells(e.tds(), e.corner_cells(), h, f.cells);
  const triangulation::Tds& tds = e.tds();
  f.discs[0] = tds.origin(h);
  f.discs[1] = tds.target(h);
  f.discs[2] = tds.apex(h);
  f.discs[3] = tds.apex(tds.twin(h));
  return f;
}

}  // namespace kinetri::kinetic::testing
