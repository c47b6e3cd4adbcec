// Regular (weighted Delaunay) triangulation on a Tds: geometric tests on its edges, the
// two constructions, and the full validity check. Generic on a Geometry that answers the
// predicates for vertex ids (all finite; the infinite vertex is handled here):
//
//   struct Geometry {
//     std::size_t size() const;                                  // vertex ids 0 .. size-1
//     Sign orient(VertexId a, VertexId b, VertexId c) const;     // > 0: counterclockwise
//     Sign power(VertexId p, VertexId q, VertexId r, VertexId s) const;
//         // for ccw p, q, r: > 0 iff s is strictly inside their power circle (conflict)
//     Sign power_collinear(VertexId p, VertexId q, VertexId t) const;
//         // p, q, t collinear: > 0 iff t is in conflict with segment pq
//     bool less_xy(VertexId a, VertexId b) const;               // lexicographic order
//     double x(VertexId v) const; double y(VertexId v) const;   // approximate, for sorting
//   };
//
// StaticGeometry (static_geometry.hpp) answers them exactly for doubles; the kinetic
// engine answers them "just after now" for moving discs. Theory: Edelsbrunner & Shah,
// "Incremental topological flipping works for regular triangulations", Algorithmica 1996.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "kinetri/number/sign.hpp"
#include "kinetri/triangulation/tds.hpp"

namespace kinetri::triangulation {

/// Legality of the edge of half-edge h: positive when it is illegal (the apex of the
/// twin's face is in conflict with h's face, or a hull vertex is reflex), zero when the
/// four vertices are co-power-circular (both diagonals are regular), negative when legal.
/// With h in face (u, w, a) and its twin in (w, u, b): all finite -> power(u, w, a, b);
/// a or b infinite (finite hull edge) -> negative; u or w infinite (spoke x - inf, faces
/// (a', x, inf) and (x, b', inf)) -> orient(a', x, b'), and when that is zero (x flat on
/// the hull) -power_collinear(a', b', x): positive iff x lies above the lifted chord a'b'
/// (redundant), the decision CGAL's stack_flip takes. See docs/triangulation.md.
template <class Geometry>
Sign edge_conflict(const Tds& tds, const Geometry& g, HalfEdge h);

/// Whether flipping h's edge yields two properly oriented faces (convex quadrilateral).
template <class Geometry>
bool is_flippable(const Tds& tds, const Geometry& g, HalfEdge h);

struct BuildResult {
  bool ok = true;
  std::string error;                 // set when !ok: what went wrong, naming the vertices
  int dimension = 2;                 // 2 when a triangulation was built; < 2 if degenerate
  std::vector<VertexId> hidden;      // redundant vertices, not in the Tds (sorted)
  std::uint64_t flips = 0;           // 2-2 flips performed
  std::uint64_t removals = 0;        // 3-1 flips performed (vertices that became hidden)
};

/// The seed paper's construction: sweep the centres left to right, connect each to the
/// hull edges it sees, then Lawson-flip illegal edges from a stack until none is left.
/// Requires no redundant vertex; an illegal edge that cannot be flipped makes it stop
/// with !ok and an error naming the edge (it never loops).
template <class Geometry>
BuildResult build_sweep(Tds& tds, const Geometry& g);

/// Incremental insertion with flips (Edelsbrunner & Shah): never gets stuck, hides
/// redundant vertices exactly as CGAL's Regular_triangulation_2 does (its symbolic
/// perturbation on four-point ties; equal weighted points keep the smaller id). Vertices
/// are inserted in Hilbert order; `order` (if not empty) fixes it instead.
/// Both builds: dimension < 2 (under 3 distinct centres, or all collinear) gives ok,
/// that dimension, an empty Tds and no hidden list. The sweep rejects equal centres.
template <class Geometry>
BuildResult build_incremental(Tds& tds, const Geometry& g,
                              const std::vector<VertexId>& order = {});

/// Full check: combinatorial validity (Tds::is_valid), every finite face counterclockwise,
/// every edge legal (edge_conflict <= 0), the hull convex, every non-hidden vertex present,
/// all decided by the Geometry's (exact) predicates. Explains the first failure on *out.
template <class Geometry>
bool is_valid(const Tds& tds, const Geometry& g, std::ostream* out = nullptr);

}  // namespace kinetri::triangulation

#include "kinetri/triangulation/regular_triangulation_impl.hpp"
#include "kinetri/triangulation/static_geometry.hpp"

namespace kinetri::triangulation {

// Instantiated once, in regular_triangulation.cpp.
extern template Sign edge_conflict<StaticGeometry>(const Tds&, const StaticGeometry&, HalfEdge);
extern template bool is_flippable<StaticGeometry>(const Tds&, const StaticGeometry&, HalfEdge);
extern template BuildResult build_sweep<StaticGeometry>(Tds&, const StaticGeometry&);
extern template BuildResult build_incremental<StaticGeometry>(Tds&, const StaticGeometry&,
                                                              const std::vector<VertexId>&);
extern template bool is_valid<StaticGeometry>(const Tds&, const StaticGeometry&, std::ostream*);

}  // namespace kinetri::triangulation
