#include "kinetri/triangulation/tds.hpp"

#include <cassert>
#include <ostream>

namespace kinetri::triangulation {

void Tds::clear(std::size_t num_vertices) {
  v_.clear();
  twin_.clear();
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
    v_.resize(v_.size() + 3);
    twin_.resize(twin_.size() + 3);
  }
  v_[3 * f] = a;
  v_[3 * f + 1] = b;
  v_[3 * f + 2] = c;
  twin_[3 * f] = twin_[3 * f + 1] = twin_[3 * f + 2] = kNoEdge;
  return f;
}

HalfEdge Tds::flip(HalfEdge h) {
  const HalfEdge g = twin_[h];
  const HalfEdge a1 = next(h), a2 = prev(h);
  const HalfEdge b1 = next(g), b2 = prev(g);
  const VertexId u = v_[h], w = v_[a1], pa = v_[a2], pb = v_[b2];
  assert(v_[g] == w && v_[b1] == u);
  // Face of h becomes (pb, w, pa), face of g becomes (pa, u, pb); a2/b2 are the diagonal.
  const HalfEdge tb2 = twin_[b2], ta2 = twin_[a2];
  v_[h] = pb;
  v_[g] = pa;
  link(h, tb2);
  link(g, ta2);
  link(a2, b2);
  set_edge_of(u, b1);
  set_edge_of(w, a1);
  return a2;
}

HalfEdge Tds::split_face(FaceId f, VertexId p) {
  const HalfEdge e0 = 3 * f, e1 = e0 + 1, e2 = e0 + 2;
  const VertexId a = v_[e0], b = v_[e1], c = v_[e2];
  const HalfEdge t1 = twin_[e1], t2 = twin_[e2];
  const FaceId f1 = add_face(b, c, p);
  const FaceId f2 = add_face(c, a, p);
  v_[e2] = p;  // f becomes (a, b, p)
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
    nv[i] = v_[next(out[i])];
    nt[i] = twin_[next(out[i])];
  }
  const FaceId keep = face_of(out[0]);
  const FaceId drop1 = face_of(out[1]), drop2 = face_of(out[2]);
  for (FaceId d : {drop1, drop2}) {
    v_[3 * d] = v_[3 * d + 1] = v_[3 * d + 2] = kNoVertex;
    twin_[3 * d] = twin_[3 * d + 1] = twin_[3 * d + 2] = kNoEdge;
    free_faces_.push_back(d);
  }
  for (int j = 0; j < 3; ++j) {
    v_[3 * keep + j] = nv[j];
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
  for (HalfEdge h : out) v_[h] = p;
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
  for (HalfEdge h = 0; h < v_.size(); ++h) {
    if (v_[h] == kNoVertex) continue;
    ++live_half_edges;
    const HalfEdge t = twin_[h];
    if (t == kNoEdge || t >= v_.size() || v_[t] == kNoVertex)
      return fail("half-edge ", h, " has no live twin");
    if (twin_[t] != h) return fail("twin of twin of half-edge ", h, " is ", twin_[t]);
    if (v_[t] != target(h) || target(t) != v_[h])
      return fail("half-edge ", h, " and its twin ", t, " are not reversed");
    if (v_[h] == target(h) || v_[h] == apex(h) || target(h) == apex(h))
      return fail("face ", face_of(h), " repeats a vertex");
    if (v_[h] != kInfinite && v_[h] >= vertex_edge_.size())
      return fail("half-edge ", h, " starts at unknown vertex ", v_[h]);
  }
  for (VertexId v = 0; v < vertex_edge_.size(); ++v) {
    const HalfEdge h = vertex_edge_[v];
    if (h != kNoEdge && (h >= v_.size() || v_[h] != v))
      return fail("stored half-edge of vertex ", v, " does not start at it");
  }
  if (inf_edge_ != kNoEdge && (inf_edge_ >= v_.size() || v_[inf_edge_] != kInfinite))
    return fail("stored half-edge of the infinite vertex does not start at it");
  // Every half-edge starting at a vertex must be reachable around it (one umbrella), and
  // the count of half-edges must match: then V - E + F = 2 states a sphere.
  std::size_t reached = 0;
  auto count_umbrella = [&](VertexId v) {
    // Walked by hand, not with for_each_outgoing: a broken umbrella may never close.
    const HalfEdge start = edge_of(v);
    HalfEdge h = start;
    for (std::size_t steps = 0; steps <= v_.size(); ++steps) {
      if (h >= v_.size() || v_[h] != v) return false;
      ++reached;
      h = twin_[prev(h)];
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
