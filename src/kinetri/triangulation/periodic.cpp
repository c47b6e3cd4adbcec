#include "kinetri/triangulation/periodic.hpp"

#include <algorithm>
#include <map>
#include <ostream>
#include <sstream>
#include <tuple>

#include "kinetri/number/number_traits.hpp"
#include "kinetri/triangulation/regular_triangulation.hpp"
#include "kinetri/triangulation/static_geometry.hpp"

namespace kinetri::triangulation {

namespace {
using R = number::Rational;
using RDisc = geometry::Disc<R>;

RDisc image(const RDisc& d, const Cell& c, const R& lx, const R& ly) {
  return {d.x + R(c.x) * lx, d.y + R(c.y) * ly, d.r};
}

/// Twice the signed area of the face of h (its three images in the face's frame).
R face_area2(const Tds& tds, const Corners& c, const std::vector<RDisc>& d, FaceId f, const R& lx,
             const R& ly) {
  const RDisc a = image(d[tds.vertex(f, 0)], c[3 * f], lx, ly);
  const RDisc b = image(d[tds.vertex(f, 1)], c[3 * f + 1], lx, ly);
  const RDisc e = image(d[tds.vertex(f, 2)], c[3 * f + 2], lx, ly);
  return (b.x - a.x) * (e.y - a.y) - (b.y - a.y) * (e.x - a.x);
}

/// The images of h's quadrilateral u, w, a, b (origin, target, apex, apex across) in the
/// lattice cells its corners give.
void quad_images(const Tds& tds, const Corners& c, const std::vector<RDisc>& d, HalfEdge h, const R& lx,
                 const R& ly, RDisc p[4]) {
  Cell q[4];
  quad_cells(tds, c, h, q);
  const VertexId v[4] = {tds.origin(h), tds.target(h), tds.apex(h), tds.apex(tds.twin(h))};
  for (int i = 0; i < 4; ++i) p[i] = image(d[v[i]], q[i], lx, ly);
}

/// The power test of h's quadrilateral: positive iff b (across h) is in conflict with h's face.
Sign edge_power(const Tds& tds, const Corners& c, const std::vector<RDisc>& d, HalfEdge h, const R& lx,
                const R& ly) {
  RDisc p[4];
  quad_images(tds, c, d, h, lx, ly, p);
  return geometry::power_test(p[0], p[1], p[2], p[3]);
}

/// Whether both faces after flipping h are strictly counterclockwise.
bool flippable(const Tds& tds, const Corners& c, const std::vector<RDisc>& d, HalfEdge h, const R& lx,
               const R& ly) {
  RDisc p[4];
  quad_images(tds, c, d, h, lx, ly, p);
  // New faces (b, w, a) and (a, u, b).
  return geometry::orient2d(p[3], p[1], p[2]) == Sign::positive &&
         geometry::orient2d(p[2], p[0], p[3]) == Sign::positive;
}
}  // namespace

void quad_cells(const Tds& tds, const Corners& c, HalfEdge h, Cell out[4]) {
  const HalfEdge g = tds.twin(h);
  const Cell base = c[h];
  out[0] = {0, 0};
  out[1] = c[next(h)] - base;
  out[2] = c[prev(h)] - base;
  // g's face is (w, u, b): its frame differs from h's by the shift that maps its u corner
  // onto h's u corner.
  out[3] = c[prev(g)] - c[next(g)];
}

HalfEdge flip_periodic(Tds& tds, Corners& c, HalfEdge h) {
  const HalfEdge g = tds.twin(h);
  Cell q[4];
  quad_cells(tds, c, h, q);  // u, w, a, b relative to u
  const HalfEdge a1 = next(h), a2 = prev(h), b1 = next(g), b2 = prev(g);
  const HalfEdge diagonal = tds.flip(h);
  // Tds::flip: h's face becomes (b, w, a) on half-edges h, a1, a2; g's face (a, u, b) on
  // g, b1, b2. Each normalized to first corner 0.
  c[h] = {0, 0};
  c[a1] = q[1] - q[3];
  c[a2] = q[2] - q[3];
  c[g] = {0, 0};
  c[b1] = q[0] - q[2];
  c[b2] = q[3] - q[2];
  return diagonal;
}

bool periodic_is_valid(const Tds& tds, const Corners& corners, const std::vector<RDisc>& discs, const R& lx,
                       const R& ly, std::ostream* out) {
  auto fail = [&](auto&&... parts) {
    if (out) {
      ((*out << parts), ...);
      *out << '\n';
    }
    return false;
  };
  if (tds.vertex_slots() != discs.size())
    return fail("vertex slots ", tds.vertex_slots(), " != ", discs.size(), " discs");
  if (corners.size() < 3 * tds.face_capacity()) return fail("fewer corner cells than half-edges");
  if (tds.contains(kInfinite)) return fail("a periodic triangulation has no infinite vertex");
  std::size_t live = 0;
  for (HalfEdge h = 0; h < 3 * tds.face_capacity(); ++h) {
    if (!tds.face_alive(face_of(h))) continue;
    ++live;
    const HalfEdge t = tds.twin(h);
    if (t == kNoEdge || t >= 3 * tds.face_capacity() || !tds.face_alive(face_of(t)))
      return fail("half-edge ", h, " has no live twin");
    if (tds.twin(t) != h) return fail("twin of twin of half-edge ", h, " is ", tds.twin(t));
    if (tds.origin(t) != tds.target(h) || tds.target(t) != tds.origin(h))
      return fail("half-edge ", h, " and its twin ", t, " are not reversed");
    if (!(edge_offset(corners, t) == Cell{0, 0} - edge_offset(corners, h)))
      return fail("half-edge ", h, " and its twin ", t, " disagree on the edge's periodic offset");
    if (tds.origin(h) >= discs.size())
      return fail("half-edge ", h, " starts at unknown vertex ", tds.origin(h));
  }
  std::size_t reached = 0;
  for (VertexId v = 0; v < discs.size(); ++v) {
    const HalfEdge start = tds.edge_of(v);
    if (start == kNoEdge) return fail("disc ", v, " is not in the triangulation");
    HalfEdge h = start;
    bool closed = false;
    for (std::size_t steps = 0; steps <= live; ++steps) {
      if (h >= 3 * tds.face_capacity() || tds.origin(h) != v)
        return fail("umbrella of vertex ", v, " is broken");
      ++reached;
      h = tds.twin(prev(h));
      if (h == start) {
        closed = true;
        break;
      }
    }
    if (!closed) return fail("umbrella of vertex ", v, " does not close");
  }
  if (reached != live) return fail("vertex umbrellas cover ", reached, " of ", live, " half-edges");
  const long V = static_cast<long>(discs.size()), E = static_cast<long>(live / 2),
             F = static_cast<long>(tds.num_faces());
  if (V - E + F != 0) return fail("Euler characteristic V - E + F = ", V - E + F, ", not 0 (a torus)");
  R area(0);
  for (FaceId f = 0; f < tds.face_capacity(); ++f) {
    if (!tds.face_alive(f)) continue;
    const R a2 = face_area2(tds, corners, discs, f, lx, ly);
    if (a2.sign() <= 0)
      return fail("face ", f, " (", tds.vertex(f, 0), ", ", tds.vertex(f, 1), ", ", tds.vertex(f, 2),
                  ") is not counterclockwise");
    area += a2;
  }
  if (area != R(2) * lx * ly) return fail("the faces cover ", static_cast<double>(area / (R(2) * lx * ly)),
                                          " times the torus, not once");
  bool ok = true;
  tds.for_each_edge([&](HalfEdge h) {
    if (ok && edge_power(tds, corners, discs, h, lx, ly) == Sign::positive)
      ok = fail("edge ", tds.origin(h), "-", tds.target(h), " (offset ", edge_offset(corners, h).x, ", ",
                edge_offset(corners, h).y, ") is not regular (illegal)");
  });
  return ok;
}

PeriodicBuildResult build_periodic(Tds& tds, Corners& corners,
                                   const std::vector<geometry::Disc<double>>& discs,
                                   const std::vector<RDisc>& exact, double lx, double ly) {
  PeriodicBuildResult res;
  auto fail = [&](std::string msg) {
    res.ok = false;
    res.error = std::move(msg);
    tds.clear(0);
    corners.clear();
    return res;
  };
  const std::size_t n = discs.size();
  const std::string too_small =
      " (the scene is too small or sparse for a periodic triangulation: use more discs)";
  std::vector<geometry::Disc<double>> copies;
  copies.reserve(9 * n);
  for (int k = 0; k < 9; ++k)
    for (const auto& d : discs) copies.push_back({d.x + (k % 3 - 1) * lx, d.y + (k / 3 - 1) * ly, d.r});
  Tds big;
  const StaticGeometry geometry(copies);
  const BuildResult built = build_incremental(big, geometry);
  if (!built.ok) return fail("triangulation of the periodic copies failed: " + built.error);
  if (built.dimension != 2) return fail("the periodic copies have no 2-D triangulation" + too_small);
  if (!built.hidden.empty())
    return fail("disc " + std::to_string(built.hidden[0] % n) + " is hidden: discs overlap across the seam");
  tds.clear(n);
  corners.clear();
  big.for_each_face([&](FaceId f) {
    if (!res.ok || big.is_infinite(f)) return;
    VertexId v[3];
    Cell c[3];
    for (int i = 0; i < 3; ++i) {
      const VertexId id = big.vertex(f, i);
      v[i] = static_cast<VertexId>(id % n);
      const int k = static_cast<int>(id / n);
      c[i] = {k % 3 - 1, k / 3 - 1};
    }
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
      // Long triangles along the hull of the copies join a disc's images; harmless unless
      // the triangle reaches the central cell, where the torus is read off.
      if (!(c[0] == Cell{0, 0}) && !(c[1] == Cell{0, 0}) && !(c[2] == Cell{0, 0})) return;
      res.ok = false;
      res.error = "a triangle joins disc " + std::to_string(v[0] == v[1] || v[0] == v[2] ? v[0] : v[1]) +
                  " to its own periodic image" + too_small;
      return;
    }
    const int low = v[0] < v[1] ? (v[0] < v[2] ? 0 : 2) : (v[1] < v[2] ? 1 : 2);
    if (!(c[low] == Cell{0, 0})) return;
    const FaceId t = tds.add_face(v[0], v[1], v[2]);
    corners.resize(3 * tds.face_capacity());
    for (int i = 0; i < 3; ++i) corners[3 * t + i] = c[i];
  });
  if (!res.ok) return fail(res.error);
  // Twins: the half-edge origin -> target with offset o pairs with target -> origin, -o.
  std::map<std::tuple<VertexId, VertexId, std::int32_t, std::int32_t>, HalfEdge> half;
  for (HalfEdge h = 0; h < 3 * tds.face_capacity(); ++h) {
    const Cell o = edge_offset(corners, h);
    if (!half.emplace(std::tuple{tds.origin(h), tds.target(h), o.x, o.y}, h).second)
      return fail("two triangles share the edge " + std::to_string(tds.origin(h)) + "-" +
                  std::to_string(tds.target(h)) + too_small);
  }
  for (HalfEdge h = 0; h < 3 * tds.face_capacity(); ++h) {
    const Cell o = edge_offset(corners, h);
    const auto it = half.find(std::tuple{tds.target(h), tds.origin(h), -o.x, -o.y});
    if (it == half.end())
      return fail("the edge " + std::to_string(tds.origin(h)) + "-" + std::to_string(tds.target(h)) +
                  " has a triangle on one side only" + too_small);
    tds.link(h, it->second);
    tds.set_edge_of(tds.origin(h), h);
  }
  const R rx(lx), ry(ly);
  // Exact Lawson repair: the copies were shifted in double, so a near-degenerate
  // quadrilateral across the seam may be illegal for the exact positions.
  for (FaceId f = 0; f < tds.face_capacity(); ++f)
    if (face_area2(tds, corners, exact, f, rx, ry).sign() <= 0)
      return fail("a triangle across the seam is flat for the exact positions (near-degenerate start)");
  std::vector<HalfEdge> stack;
  tds.for_each_edge([&](HalfEdge h) { stack.push_back(h); });
  const std::uint64_t cap = 10 * static_cast<std::uint64_t>(n) + 100;
  while (!stack.empty()) {
    const HalfEdge h = stack.back();
    stack.pop_back();
    if (edge_power(tds, corners, exact, h, rx, ry) != Sign::positive) continue;
    if (!flippable(tds, corners, exact, h, rx, ry))
      return fail("an illegal edge " + std::to_string(tds.origin(h)) + "-" + std::to_string(tds.target(h)) +
                  " cannot be flipped (overlapping discs?)");
    if (++res.repair_flips > cap) return fail("the exact repair of the periodic triangulation does not end");
    const HalfEdge g = tds.twin(h);
    flip_periodic(tds, corners, h);
    // The quadrilateral's four sides (h and g are two of them after Tds::flip).
    for (HalfEdge k : {h, g, next(h), next(g)}) stack.push_back(k);
  }
  std::ostringstream why;
  if (!periodic_is_valid(tds, corners, exact, rx, ry, &why))
    return fail("the periodic triangulation is not valid: " + why.str() + too_small);
  return res;
}

}  // namespace kinetri::triangulation
