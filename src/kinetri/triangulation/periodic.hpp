// The regular triangulation on the flat torus [0, Lx) x [0, Ly) (periodic in x and y), as
// CGAL's Periodic_2_triangulation_2 represents it: the Tds is a combinatorial
// triangulation of the N discs with no infinite vertex (V - E + F = 0), and every face
// corner carries a lattice cell c = (cx, cy): the face is the triangle of the images
// p_v + (cx Lx, cy Ly) of its three discs. Translating a face's three cells by the same
// vector changes nothing geometric, so only differences of cells within one face (and
// across an edge, after matching the shared corners) mean anything. Positions are the
// discs' unwrapped trajectories, so the cells never change in free flight: only flips
// make new faces, whose cells come from the quadrilateral's. See docs/periodic.md.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "kinetri/geometry/predicates.hpp"
#include "kinetri/number/types.hpp"
#include "kinetri/triangulation/tds.hpp"

namespace kinetri::triangulation {

/// A lattice cell, in periods.
struct Cell {
  std::int32_t x = 0, y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
  Cell operator+(const Cell& o) const { return {x + o.x, y + o.y}; }
  Cell operator-(const Cell& o) const { return {x - o.x, y - o.y}; }
};

/// The corner cells of a periodic Tds: corner[h] is the cell of origin(h) in the frame
/// of h's face (one entry per half-edge slot).
using Corners = std::vector<Cell>;

/// The cell of target(h) relative to origin(h): the geometric edge runs from p_origin to
/// p_target + offset L.
inline Cell edge_offset(const Corners& c, HalfEdge h) { return c[next(h)] - c[h]; }

/// The cells of the quadrilateral of h, relative to origin(h) = u (so cell[0] = 0):
/// u, w = target(h), a = apex(h), b = apex(twin(h)), all in h's face frame.
void quad_cells(const Tds& tds, const Corners& c, HalfEdge h, Cell out[4]);

/// 2-2 flip of h (as Tds::flip) keeping the corner cells consistent; returns the new
/// diagonal a -> b. Each new face is normalized so that its first corner is cell 0 (the
/// numbers stay as small as the discs' relative drift).
HalfEdge flip_periodic(Tds& tds, Corners& c, HalfEdge h);

struct PeriodicBuildResult {
  bool ok = true;
  std::string error;
  std::uint64_t repair_flips = 0;  // exact Lawson flips after the 3x3 construction
};

/// Builds the regular triangulation of the discs (centres in [0, Lx) x [0, Ly)) on the
/// torus: the regular triangulation of the 3 x 3 periodic copies (build_incremental),
/// keeping each face whose lowest-index disc is a copy in the central cell; checks that
/// the kept faces close up into a torus (every half-edge twinned with the reversed
/// offset, Euler characteristic 0, total area Lx Ly), then makes it exactly regular with
/// Lawson flips decided on `exact` (the same discs as rationals; the copies were shifted
/// in double). Fails (ok = false, a message saying why) for a scene too small or sparse
/// for that: a face whose power circle reaches past the copies, or discs that overlap.
PeriodicBuildResult build_periodic(Tds& tds, Corners& corners,
                                   const std::vector<geometry::Disc<double>>& discs,
                                   const std::vector<geometry::Disc<number::Rational>>& exact, double lx,
                                   double ly);

/// Full exact check of a periodic triangulation of `discs` (rational, unwrapped): the
/// combinatorics (twins mutual and reversed with opposite offsets, one umbrella per
/// vertex, every disc present, no infinite vertex, V - E + F = 0), every face strictly
/// counterclockwise, every edge regular (power <= 0), and the faces' areas summing to
/// exactly Lx Ly (so the triangles cover the torus once). Explains the first failure.
bool periodic_is_valid(const Tds& tds, const Corners& corners,
                       const std::vector<geometry::Disc<number::Rational>>& discs, const number::Rational& lx,
                       const number::Rational& ly, std::ostream* out = nullptr);

}  // namespace kinetri::triangulation
