// Tds: the combinatorial triangulation of the sphere formed by the disc centres plus one
// infinite vertex (the outer face becomes ordinary triangles with a vertex at infinity).
// Flat arrays of half-edges, three per face: half-edge h lies in face h / 3, runs from
// origin(h) to origin(next(h)), and twin(h) is the same edge seen from the other face.
// Faces are counterclockwise; an infinite face (p, q, inf) stands for the hull edge q -> p.
// Invariants (checked by is_valid): twins are mutual and reversed, every live vertex's
// stored half-edge starts at it, V - E + F = 2.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <vector>

namespace kinetri::triangulation {

using VertexId = std::uint32_t;
using HalfEdge = std::uint32_t;
using FaceId = std::uint32_t;

inline constexpr VertexId kInfinite = 0xFFFFFFFEu;
inline constexpr VertexId kNoVertex = 0xFFFFFFFFu;
inline constexpr HalfEdge kNoEdge = 0xFFFFFFFFu;

constexpr HalfEdge next(HalfEdge h) { return h % 3 == 2 ? h - 2 : h + 1; }
constexpr HalfEdge prev(HalfEdge h) { return h % 3 == 0 ? h + 2 : h - 1; }
constexpr FaceId face_of(HalfEdge h) { return h / 3; }

class Tds {
 public:
  /// An empty structure with vertex slots 0 .. num_vertices - 1, none of them in it yet.
  explicit Tds(std::size_t num_vertices = 0) : vertex_edge_(num_vertices, kNoEdge) {}

  std::size_t vertex_slots() const { return vertex_edge_.size(); }
  void resize_vertex_slots(std::size_t n) { vertex_edge_.resize(n, kNoEdge); }

  VertexId origin(HalfEdge h) const { return he_[h].v; }
  VertexId target(HalfEdge h) const { return he_[next(h)].v; }
  /// The vertex of h's face opposite h.
  VertexId apex(HalfEdge h) const { return he_[prev(h)].v; }
  HalfEdge twin(HalfEdge h) const { return he_[h].twin; }
  VertexId vertex(FaceId f, int i) const { return he_[3 * f + i].v; }

  /// A half-edge starting at v, or kNoEdge when v is not a vertex (absent or hidden).
  HalfEdge edge_of(VertexId v) const { return v == kInfinite ? inf_edge_ : vertex_edge_[v]; }
  bool contains(VertexId v) const { return edge_of(v) != kNoEdge; }

  bool is_infinite(FaceId f) const {
    return he_[3 * f].v == kInfinite || he_[3 * f + 1].v == kInfinite || he_[3 * f + 2].v == kInfinite;
  }
  bool face_alive(FaceId f) const { return he_[3 * f].v != kNoVertex; }
  std::size_t face_capacity() const { return he_.size() / 3; }
  std::size_t num_faces() const { return face_capacity() - free_faces_.size(); }
  std::size_t num_half_edges() const { return 3 * num_faces(); }
  /// Number of vertices in the structure, the infinite one included.
  std::size_t num_vertices() const;

  // --- building blocks for constructions ---
  void clear(std::size_t num_vertices);
  /// Appends (or recycles) a face (a, b, c), counterclockwise, with unset twins.
  FaceId add_face(VertexId a, VertexId b, VertexId c);
  void link(HalfEdge a, HalfEdge b) { he_[a].twin = b; he_[b].twin = a; }
  void set_edge_of(VertexId v, HalfEdge h) { (v == kInfinite ? inf_edge_ : vertex_edge_[v]) = h; }

  // --- the local operations ---
  /// 2-2 flip of edge h: faces (u, w, a) and (w, u, b) become (b, w, a) and (a, u, b).
  /// Returns the half-edge a -> b of the new diagonal. The caller checks geometry.
  HalfEdge flip(HalfEdge h);
  /// 1-3 flip: vertex p (not yet in the structure) splits face f into three.
  /// Returns a half-edge starting at p.
  HalfEdge split_face(FaceId f, VertexId p);
  /// 3-1 flip: removes vertex p, which must have degree 3, merging its three faces.
  /// Returns the merged face.
  FaceId remove_degree_3(VertexId p);

  /// Renames vertex v (in the structure) to p (not in it): p takes v's place in every
  /// face and v leaves the structure. Used when a heavier disc at v's centre hides v.
  void replace_vertex(VertexId v, VertexId p);

  /// Degree of v (number of incident edges), v in the structure.
  int degree(VertexId v) const;

  /// Calls f(h) for each undirected edge once (h < twin(h)).
  template <class F>
  void for_each_edge(F&& f) const {
    for (HalfEdge h = 0; h < he_.size(); ++h)
      if (he_[h].v != kNoVertex && h < he_[h].twin) f(h);
  }
  /// Calls f(h) for each half-edge h leaving v, counterclockwise around v.
  template <class F>
  void for_each_outgoing(VertexId v, F&& f) const {
    const HalfEdge start = edge_of(v);
    if (start == kNoEdge) return;
    HalfEdge h = start;
    do {
      f(h);
      h = he_[prev(h)].twin;  // the next half-edge leaving v, counterclockwise
    } while (h != start);
  }
  template <class F>
  void for_each_face(F&& f) const {
    for (FaceId t = 0; t < face_capacity(); ++t)
      if (face_alive(t)) f(t);
  }

  /// Combinatorial checks only (twins, vertex half-edges, Euler relation on the sphere).
  /// Writes what failed to *out when given.
  bool is_valid(std::ostream* out = nullptr) const;

 private:
  // A half-edge's origin and twin side by side: a walk around a vertex reads both of each
  // half-edge it visits, so at N = 1e5 (arrays beyond the caches) one line holds what two
  // separate arrays held in two.
  struct HalfEdgeRecord {
    VertexId v;     // origin; kNoVertex for a free face
    HalfEdge twin;  // twin
  };
  std::vector<HalfEdgeRecord> he_;
  std::vector<HalfEdge> vertex_edge_;  // a half-edge leaving each finite vertex
  HalfEdge inf_edge_ = kNoEdge;   // a half-edge leaving the infinite vertex
  std::vector<FaceId> free_faces_;
};

}  // namespace kinetri::triangulation
