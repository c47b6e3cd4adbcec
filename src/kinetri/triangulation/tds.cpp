#include "kinetri/triangulation/tds.hpp"

#include <cassert>
#include <ostream>

namespace kinetri::triangulation {

void Tds::clear(std::size_t num_vertices) {
  he_.clear();
  free_faces_.clear();
  vertex_edge_.assign(num_vertices, kNoEdge);
  inf_edge_ = kNoEdge;
}

std::size_t Tds::num_vertices() const {
  std::size_t n = inf_edge_ != kNoEdge ? 1 : 0;
  for (HalfEdge h : vertex_edge_) n += h != kNoEdge;
  return n;
}

FaceId Tds::add_face(VertexId a, VertexId b, VertexId c) {
  FaceId f;
  if (!free_faces_.empty()) {
    f = free_faces_.back();
    free_faces_.pop_back();
  } else {
    f = static_cast<FaceId>(face_capacity());
    he_.resize(he_.size() + 3);
  }
  he_[3 * f].v = a;
  he_[3 * f + 1].v = b;
  he_[3 * f + 2].v = c;
  he_[3 * f].twin = he_[3 * f + 1].twin = he_[3 * f + 2].twin = kNoEdge;
  return f;
}

HalfEdge Tds::flip(HalfEdge h) {
  const HalfEdge g = he_[h].twin;
  const HalfEdge a1 = next(h), a2 = prev(h);
  const HalfEdge b1 = next(g), b2 = prev(g);
  const VertexId u = he_[h].v, w = he_[a1].v, pa = he_[a2].v, pb = he_[b2].v;
  assert(he_[g].v == w && he_[b1].v == u);
  // Face of h becomes (pb, w, pa), face of g becomes (pa, u, pb); a2/b2 are the diagonal.
  const HalfEdge tb2 = he_[b2].twin, ta2 = he_[a2].twin;
  he_[h].v = pb;
  he_[g].v = pa;
  link(h, tb2);
  link(g, ta2);
  link(a2, b2);
  set_edge_of(u, b1);
  set_edge_of(w, a1);
  return a2;
}

HalfEdge Tds::split_face(FaceId f, VertexId p) {
  const HalfEdge e0 = 3 * f, e1 = e0 + 1, e2 = e0 + 2;
  const VertexId a = he_[e0].v, b = he_[e1].v, c = he_[e2].v;
  const HalfEdge t1 = he_[e1].twin, t2 = he_[e2].twin;
  const FaceId f1 = add_face(b, c, p);
  const FaceId f2 = add_face(c, a, p);
  he_[e2].v = p;  // f becomes (a, b, p)
  const HalfEdge g0 = 3 * f1, g1 = g0 + 1, g2 = g0 + 2;  // b->c, c->p, p->b
  const HalfEdge k0 = 3 * f2, k1 = k0 + 1, k2 = k0 + 2;  // c->a, a->p, p->c
  link(g0, t1);
  link(k0, t2);
  link(e1, g2);  // b->p with p->b
  link(g1, k2);  // c->p with p->c
  link(k1, e2);  // a->p with p->a
  set_edge_of(p, e2);
  set_edge_of(b, e1);
  set_edge_of(c, g1);
  set_edge_of(a, e0);
  return e2;
}

FaceId Tds::remove_degree_3(VertexId p) {
  assert(degree(p) == 3);
  HalfEdge out[3];
  int k = 0;
  for_each_outgoing(p, [&](HalfEdge h) { out[k++] = h; });
  // Counterclockwise around p the faces are (p, x0, x1), (p, x1, x2), (p, x2, x0): their
  // outer edges next(out[i]) = x_i -> x_{i+1} already form the merged face in order.
  VertexId nv[3];
  HalfEdge nt[3];
  for (int i = 0; i < 3; ++i) {
    nv[i] = he_[next(out[i])].v;
    nt[i] = he_[next(out[i])].twin;
  }
  const FaceId keep = face_of(out[0]);
  const FaceId drop1 = face_of(out[1]), drop2 = face_of(out[2]);
  for (FaceId d : {drop1, drop2}) {
    he_[3 * d].v = he_[3 * d + 1].v = he_[3 * d + 2].v = kNoVertex;
    he_[3 * d].twin = he_[3 * d + 1].twin = he_[3 * d + 2].twin = kNoEdge;
    free_faces_.push_back(d);
  }
  for (int j = 0; j < 3; ++j) {
    he_[3 * keep + j].v = nv[j];
    link(3 * keep + j, nt[j]);
    set_edge_of(nv[j], 3 * keep + j);
  }
  set_edge_of(p, kNoEdge);
  return keep;
}

void Tds::replace_vertex(VertexId v, VertexId p) {
  const HalfEdge start = edge_of(v);
  std::vector<HalfEdge> out;
  for_each_outgoing(v, [&](HalfEdge h) { out.push_back(h); });
  for (HalfEdge h : out) he_[h].v = p;
  set_edge_of(p, start);
  set_edge_of(v, kNoEdge);
}

int Tds::degree(VertexId v) const {
  int d = 0;
  for_each_outgoing(v, [&](HalfEdge) { ++d; });
  return d;
}

bool Tds::is_valid(std::ostream* out) const {
  auto fail = [&](auto&&... parts) {
    if (out) {
      ((*out << parts), ...);
      *out << '\n';
    }
    return false;
  };
  std::size_t live_half_edges = 0;
  for (HalfEdge h = 0; h < he_.size(); ++h) {
    if (he_[h].v == kNoVertex) continue;
    ++live_half_edges;
    const HalfEdge t = he_[h].twin;
    if (t == kNoEdge || t >= he_.size() || he_[t].v == kNoVertex)
      return fail("half-edge ", h, " has no live twin");
    if (he_[t].twin != h) return fail("twin of twin of half-edge ", h, " is ", he_[t].twin);
    if (he_[t].v != target(h) || target(t) != he_[h].v)
      return fail("half-edge ", h, " and its twin ", t, " are not reversed");
    if (he_[h].v == target(h) || he_[h].v == apex(h) || target(h) == apex(h))
      return fail("face ", face_of(h), " repeats a vertex");
    if (he_[h].v != kInfinite && he_[h].v >= vertex_edge_.size())
      return fail("half-edge ", h, " starts at unknown vertex ", he_[h].v);
  }
  for (VertexId v = 0; v < vertex_edge_.size(); ++v) {
    const HalfEdge h = vertex_edge_[v];
    if (h != kNoEdge && (h >= he_.size() || he_[h].v != v))
      return fail("stored half-edge of vertex ", v, " does not start at it");
  }
  if (inf_edge_ != kNoEdge && (inf_edge_ >= he_.size() || he_[inf_edge_].v != kInfinite))
    return fail("stored half-edge of the infinite vertex does not start at it");
  // Every half-edge starting at a vertex must be reachable around it (one umbrella), and
  // the count of half-edges must match: then V - E + F = 2 states a sphere.
  std::size_t reached = 0;
  auto count_umbrella = [&](VertexId v) {
    // Walked by hand, not with for_each_outgoing: a broken umbrella may never close.
    const HalfEdge start = edge_of(v);
    HalfEdge h = start;
    for (std::size_t steps = 0; steps <= he_.size(); ++steps) {
      if (h >= he_.size() || he_[h].v != v) return false;
      ++reached;
      h = he_[prev(h)].twin;
      if (h == start) return true;
    }
    return false;
  };
  for (VertexId v = 0; v < vertex_edge_.size(); ++v)
    if (vertex_edge_[v] != kNoEdge && !count_umbrella(v))
      return fail("umbrella of vertex ", v, " is broken");
  if (inf_edge_ != kNoEdge && !count_umbrella(kInfinite))
    return fail("umbrella of the infinite vertex is broken");
  if (reached != live_half_edges)
    return fail("vertex umbrellas cover ", reached, " of ", live_half_edges, " half-edges");
  const long V = static_cast<long>(num_vertices());
  const long E = static_cast<long>(live_half_edges / 2);
  const long F = static_cast<long>(num_faces());
  if (V > 0 && V - E + F != 2) return fail("Euler relation V - E + F = ", V - E + F, ", not 2");
  return true;
}

}  // namespace kinetri::triangulation
