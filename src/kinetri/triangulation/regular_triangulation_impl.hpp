// Definitions of the templates declared in regular_triangulation.hpp (included at its
// end). Only the Geometry interface documented there is used, so the kinetic engine can
// instantiate them with its own "just after now" signs. Ties in build_incremental are
// broken with CGAL 5.5's symbolic perturbation (lexicographically larger = lighter), so
// its hidden set and edge set follow Regular_triangulation_2 even on degenerate input.
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <ostream>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "kinetri/triangulation/spatial_sort.hpp"

namespace kinetri::triangulation {

namespace detail {

inline bool is_inf(VertexId v) { return v == kInfinite; }

/// The half-edge of face f that starts at v (v must be a vertex of f).
inline HalfEdge edge_from(const Tds& tds, FaceId f, VertexId v) {
  for (int i = 0; i < 3; ++i)
    if (tds.vertex(f, i) == v) return 3 * f + i;
  return kNoEdge;
}

inline bool face_has(const Tds& tds, FaceId f, VertexId v) {
  return tds.vertex(f, 0) == v || tds.vertex(f, 1) == v || tds.vertex(f, 2) == v;
}

/// Links every half-edge of `faces` to the half-edge running the other way (used when
/// a construction lays down a batch of fresh faces) and sets each vertex's half-edge.
inline void link_faces(Tds& tds, const std::vector<FaceId>& faces) {
  std::unordered_map<std::uint64_t, HalfEdge> open;
  auto key = [](VertexId a, VertexId b) { return (std::uint64_t{a} << 32) | b; };
  for (FaceId f : faces)
    for (int i = 0; i < 3; ++i) {
      const HalfEdge h = 3 * f + i;
      const VertexId a = tds.origin(h), b = tds.target(h);
      auto it = open.find(key(b, a));
      if (it != open.end()) {
        tds.link(h, it->second);
        open.erase(it);
      } else {
        open.emplace(key(a, b), h);
      }
      tds.set_edge_of(a, h);
    }
}

/// Positions equal (neither is lexicographically smaller).
template <class Geometry>
bool same_position(const Geometry& g, VertexId a, VertexId b) {
  return !g.less_xy(a, b) && !g.less_xy(b, a);
}

/// CGAL's power_test(p0, p1, p2, p, perturb = true) (Regular_triangulation_2.h): the
/// exact sign, and on a tie the sign after perturbing weights so that the
/// lexicographically larger points are infinitesimally lighter, the largest most.
template <class Geometry>
Sign perturbed_power(const Geometry& g, VertexId p0, VertexId p1, VertexId p2, VertexId p) {
  const Sign s = g.power(p0, p1, p2, p);
  if (s != Sign::zero) return s;
  VertexId pts[4] = {p0, p1, p2, p};
  std::sort(pts, pts + 4, [&](VertexId a, VertexId b) { return g.less_xy(a, b); });
  for (int i = 3; i > 1; --i) {
    if (pts[i] == p) return Sign::negative;  // p0, p1, p2 are not collinear
    Sign o = Sign::zero;
    if (pts[i] == p2 && (o = g.orient(p0, p1, p)) != Sign::zero) return o;
    if (pts[i] == p1 && (o = g.orient(p0, p, p2)) != Sign::zero) return o;
    if (pts[i] == p0 && (o = g.orient(p, p1, p2)) != Sign::zero) return o;
  }
  return Sign::negative;
}

/// CGAL's power_test(face, p, true): conflict of finite p with face f; for an infinite
/// face, which side of its hull edge p is on (positive = outside), and on the line the
/// collinear power test against that edge.
template <class Geometry>
Sign face_power(const Tds& tds, const Geometry& g, FaceId f, VertexId p) {
  const VertexId v0 = tds.vertex(f, 0), v1 = tds.vertex(f, 1), v2 = tds.vertex(f, 2);
  if (!tds.is_infinite(f)) return perturbed_power(g, v0, v1, v2, p);
  // Rotate to (a, b, inf): the hull edge is b -> a, p is outside iff orient(a, b, p) > 0.
  const VertexId a = is_inf(v0) ? v1 : is_inf(v1) ? v2 : v0;
  const VertexId b = is_inf(v0) ? v2 : is_inf(v1) ? v0 : v1;
  const Sign o = g.orient(a, b, p);
  return o != Sign::zero ? o : g.power_collinear(a, b, p);
}

/// The two hull neighbours of a spoke x - inf, named so that the faces are (a, x, inf)
/// and (x, b, inf): the hull runs a, x, b clockwise, and the flip would create (a, x, b).
struct Spoke {
  VertexId a, x, b;
};
inline Spoke spoke_of(const Tds& tds, HalfEdge h) {
  const VertexId u = tds.origin(h), w = tds.target(h);
  const VertexId ah = tds.apex(h), bh = tds.apex(tds.twin(h));
  // w == inf: faces (u, inf, ah) = (ah, u, inf) and (inf, u, bh) = (u, bh, inf).
  if (is_inf(w)) return {ah, u, bh};
  // u == inf: faces (inf, w, ah) = (w, ah, inf) and (w, inf, bh) = (bh, w, inf).
  return {bh, w, ah};
}

/// Stochastic visibility walk (Devillers, Pion & Teillaud 2002): with exact orientation
/// it terminates with probability 1 in any triangulation, degenerate ones included.
enum class LocateType { face, edge, vertex, outside };
struct Location {
  LocateType type;
  HalfEdge h;  // face: a half-edge of the face; edge: the edge (finite side); vertex: a
               // half-edge leaving it; outside: the hull edge, in the infinite face
};

struct Rng {
  std::uint64_t s = 0x9E3779B97F4A7C15ull;
  std::uint32_t operator()() {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return static_cast<std::uint32_t>(s);
  }
};

template <class Geometry>
Location locate(const Tds& tds, const Geometry& g, FaceId start, VertexId p, Rng& rng) {
  FaceId f = start;
  HalfEdge came = kNoEdge;  // half-edge of f we entered through (p is strictly inside it)
  for (;;) {
    const unsigned r = rng() % 3;
    HalfEdge zero[3];
    int zeros = 0;
    bool moved = false;
    for (unsigned k = 0; k < 3; ++k) {
      const HalfEdge e = 3 * f + (r + k) % 3;
      if (e == came) continue;
      const Sign s = g.orient(tds.origin(e), tds.target(e), p);
      if (s == Sign::negative) {
        const HalfEdge t = tds.twin(e);
        if (tds.is_infinite(face_of(t))) return {LocateType::outside, t};
        f = face_of(t);
        came = t;
        moved = true;
        break;
      }
      if (s == Sign::zero) zero[zeros++] = e;
    }
    if (moved) continue;
    if (zeros == 0) return {LocateType::face, 3 * f};
    if (zeros == 1) return {LocateType::edge, zero[0]};
    // Two edges through p: p is their common vertex.
    const HalfEdge e0 = zero[0], e1 = zero[1];
    const VertexId c = tds.origin(e0) == tds.target(e1) ? tds.origin(e0) : tds.origin(e1);
    return {LocateType::vertex, edge_from(tds, f, c)};
  }
}

/// A finite face incident to v (v in the structure).
inline FaceId finite_face_at(const Tds& tds, VertexId v) {
  FaceId found = kNoEdge;
  tds.for_each_outgoing(v, [&](HalfEdge h) {
    if (found == kNoEdge && !tds.is_infinite(face_of(h))) found = face_of(h);
  });
  return found;
}

/// Initial triangle a, b, c (counterclockwise) with its three infinite faces.
inline void make_triangle(Tds& tds, VertexId a, VertexId b, VertexId c) {
  std::vector<FaceId> faces{tds.add_face(a, b, c), tds.add_face(b, a, kInfinite),
                            tds.add_face(c, b, kInfinite), tds.add_face(a, c, kInfinite)};
  link_faces(tds, faces);
}

/// Connects p, strictly outside the hull, to every hull edge it strictly sees. `hull_h`
/// is a half-edge of an infinite face whose hull edge p strictly sees. Returns nothing:
/// p's umbrella is complete afterwards.
template <class Geometry>
void insert_outside(Tds& tds, const Geometry& g, HalfEdge hull_h, VertexId p) {
  const FaceId F = face_of(hull_h);
  // F = (w, u, inf) for the hull edge u -> w. Split it: (w, u, p) is finite and ccw.
  tds.split_face(F, p);
  // Counterclockwise side: infinite face (p, u, inf); the spoke u -> inf and beyond it
  // (u, b, inf). While p sees u -> b, flip the spoke: (p, u, b) becomes a finite face.
  for (;;) {
    HalfEdge s = kNoEdge;  // half-edge u -> inf in the face (u, inf, p)
    tds.for_each_outgoing(p, [&](HalfEdge h) {
      if (tds.target(h) != kInfinite && detail::is_inf(tds.apex(h)) && s == kNoEdge) {
        // face (p, u, inf): hull edge u -> p
        s = next(h);
      }
    });
    const VertexId u = tds.origin(s);
    const VertexId b = tds.apex(tds.twin(s));
    if (g.orient(p, u, b) != Sign::positive) break;
    tds.flip(s);
  }
  for (;;) {
    HalfEdge s = kNoEdge;  // half-edge inf -> w in the face (inf, w, p)
    tds.for_each_outgoing(p, [&](HalfEdge h) {
      if (detail::is_inf(tds.target(h)) && s == kNoEdge) s = next(h);
    });
    const VertexId w = tds.target(s);
    const VertexId a = tds.apex(tds.twin(s));
    if (g.orient(a, w, p) != Sign::positive) break;
    tds.flip(s);
  }
}

/// Edelsbrunner-Shah repair around a new vertex v, written after CGAL's
/// Regular_triangulation_2::regularize / stack_flip so that degenerate cases resolve the
/// same way. Hidden vertices are appended to `hidden`.
template <class Geometry>
class Regularizer {
 public:
  Regularizer(Tds& tds, const Geometry& g, BuildResult& res) : tds_(tds), g_(g), res_(res) {}

  void run(VertexId v) {
    stack_.clear();
    tds_.for_each_outgoing(v, [&](HalfEdge h) { stack_.push_back(face_of(h)); });
    while (!stack_.empty()) {
      const FaceId f = stack_.front();
      stack_.pop_front();
      if (!tds_.face_alive(f) || !face_has(tds_, f, v)) continue;
      step(v, f);
    }
  }

 private:
  void drop(FaceId g) {
    if (stack_.empty()) return;
    if (stack_.front() == g) stack_.pop_front();
    else if (stack_.back() == g) stack_.pop_back();
  }

  void hide(VertexId q) {
    tds_.remove_degree_3(q);
    res_.hidden.push_back(q);
    ++res_.removals;
  }

  void step(VertexId v, FaceId f) {
    const HalfEdge h = edge_from(tds_, f, v);
    const HalfEdge e = next(h);  // x1 -> x2, opposite v
    const VertexId x1 = tds_.target(h), x2 = tds_.apex(h);
    const FaceId n = face_of(tds_.twin(e));
    if (face_power(tds_, g_, n, v) != Sign::positive) return;

    if (is_inf(x1) || is_inf(x2)) {  // a spoke: its finite vertex is flat or reflex
      const VertexId j = is_inf(x1) ? x2 : x1;
      if (tds_.degree(j) == 4) flip_4_2(h, j);
      return;
    }
    const VertexId z = tds_.apex(tds_.twin(e));
    const Sign occw = g_.orient(v, x1, z);
    const Sign ocw = g_.orient(v, x2, z);
    if (occw == Sign::positive && ocw == Sign::negative) {
      const FaceId fa = face_of(e), fb = face_of(tds_.twin(e));
      tds_.flip(e);  // face of e becomes (z, x2, v), its twin's face (v, x1, z)
      ++res_.flips;
      stack_.push_front(fa);
      stack_.push_front(fb);
      return;
    }
    if (occw == Sign::negative && tds_.degree(x1) == 3) return flip_3_1(h, x1);
    if (ocw == Sign::positive && tds_.degree(x2) == 3) return flip_3_1(h, x2);
    if (occw == Sign::zero && tds_.degree(x1) == 4) return flip_4_2(h, x1);
    if (ocw == Sign::zero && tds_.degree(x2) == 4) return flip_4_2(h, x2);
  }

  // The face of f adjacent to f across the edge v - q.
  FaceId across(HalfEdge h, VertexId q) const {
    return tds_.target(h) == q ? face_of(tds_.twin(h)) : face_of(tds_.twin(prev(h)));
  }

  void flip_3_1(HalfEdge h, VertexId q) {
    drop(across(h, q));
    const FaceId merged = tds_.remove_degree_3(q);
    res_.hidden.push_back(q);
    ++res_.removals;
    stack_.push_front(merged);
  }

  void flip_4_2(HalfEdge h, VertexId q) {
    drop(across(h, q));
    const HalfEdge e = next(h);
    const bool q_is_x1 = tds_.target(h) == q;
    const FaceId fe = face_of(e);
    tds_.flip(e);  // face of e becomes (z, x2, v): the one that keeps when q == x1
    ++res_.flips;
    const FaceId kept = q_is_x1 ? fe : face_of(tds_.twin(prev(e)));
    const FaceId merged = tds_.remove_degree_3(q);
    res_.hidden.push_back(q);
    ++res_.removals;
    if (q_is_x1) {
      stack_.push_front(kept);
      stack_.push_front(merged);
    } else {
      stack_.push_front(merged);
      stack_.push_front(kept);
    }
  }

  Tds& tds_;
  const Geometry& g_;
  BuildResult& res_;
  std::deque<FaceId> stack_;
};

}  // namespace detail

template <class Geometry>
Sign edge_conflict(const Tds& tds, const Geometry& g, HalfEdge h) {
  const VertexId u = tds.origin(h), w = tds.target(h);
  const VertexId a = tds.apex(h), b = tds.apex(tds.twin(h));
  if (detail::is_inf(a) || detail::is_inf(b)) return Sign::negative;  // finite hull edge
  if (!detail::is_inf(u) && !detail::is_inf(w)) return g.power(u, w, a, b);
  const detail::Spoke s = detail::spoke_of(tds, h);
  const Sign o = g.orient(s.a, s.x, s.b);
  if (o != Sign::zero) return o;  // x reflex: should be inside
  // a, x, b on a line, x between: x is redundant iff it is not in conflict with ab.
  return -g.power_collinear(s.a, s.b, s.x);
}

template <class Geometry>
bool is_flippable(const Tds& tds, const Geometry& g, HalfEdge h) {
  const VertexId u = tds.origin(h), w = tds.target(h);
  const VertexId a = tds.apex(h), b = tds.apex(tds.twin(h));
  if (detail::is_inf(a) || detail::is_inf(b)) return false;  // would put a vertex outside
  if (detail::is_inf(u) || detail::is_inf(w)) {
    const detail::Spoke s = detail::spoke_of(tds, h);
    return g.orient(s.a, s.x, s.b) == Sign::positive;
  }
  return g.orient(b, w, a) == Sign::positive && g.orient(a, u, b) == Sign::positive;
}

template <class Geometry>
BuildResult build_sweep(Tds& tds, const Geometry& g) {
  BuildResult res;
  const std::size_t n = g.size();
  tds.clear(n);
  std::vector<VertexId> s(n);
  for (VertexId i = 0; i < n; ++i) s[i] = i;
  std::sort(s.begin(), s.end(), [&](VertexId a, VertexId b) { return g.less_xy(a, b); });
  for (std::size_t i = 1; i < n; ++i)
    if (detail::same_position(g, s[i - 1], s[i])) {
      res.ok = false;
      res.error = "sweep: vertices " + std::to_string(std::min(s[i - 1], s[i])) + " and " +
                  std::to_string(std::max(s[i - 1], s[i])) + " have the same centre";
      res.dimension = 2;
      return res;
    }
  if (n < 3) {
    res.dimension = static_cast<int>(n) - 1;
    return res;
  }
  std::size_t k = 2;
  while (k < n && g.orient(s[0], s[1], s[k]) == Sign::zero) ++k;
  if (k == n) {
    res.dimension = 1;
    return res;
  }
  // Fan from the first point off the line to the collinear prefix s[0..k-1].
  const VertexId c = s[k];
  const bool left = g.orient(s[0], s[1], c) == Sign::positive;
  std::vector<FaceId> faces;
  for (std::size_t i = 0; i + 1 < k; ++i) {
    if (left) faces.push_back(tds.add_face(s[i], s[i + 1], c));
    else faces.push_back(tds.add_face(s[i + 1], s[i], c));
  }
  // Hull counterclockwise; the infinite face of hull edge x -> y is (y, x, inf).
  std::vector<VertexId> hull;
  if (left) {
    for (std::size_t i = 0; i < k; ++i) hull.push_back(s[i]);
  } else {
    for (std::size_t i = k; i-- > 0;) hull.push_back(s[i]);
  }
  hull.push_back(c);
  for (std::size_t i = 0; i < hull.size(); ++i)
    faces.push_back(tds.add_face(hull[(i + 1) % hull.size()], hull[i], kInfinite));
  detail::link_faces(tds, faces);

  // Each later point is the lexicographic maximum so far, hence strictly outside the
  // hull, and it strictly sees one of the two hull edges at the previous maximum.
  VertexId last = c;
  for (std::size_t i = k + 1; i < n; ++i) {
    const VertexId p = s[i];
    HalfEdge spoke = kNoEdge;
    tds.for_each_outgoing(last, [&](HalfEdge h) {
      if (tds.target(h) == kInfinite) spoke = h;
    });
    // face (last, inf, a) = (a, last, inf): hull edge last -> a, seen iff orient(a, last, p) > 0
    HalfEdge seen = kNoEdge;
    const VertexId a = tds.apex(spoke);
    const VertexId b = tds.apex(tds.twin(spoke));  // face (last, b, inf)
    if (g.orient(a, last, p) == Sign::positive) seen = spoke;
    else if (g.orient(last, b, p) == Sign::positive) seen = tds.twin(spoke);
    if (seen == kNoEdge) {
      res.ok = false;
      res.error = "sweep: vertex " + std::to_string(p) + " sees no hull edge at vertex " +
                  std::to_string(last) + " (inconsistent predicates)";
      return res;
    }
    detail::insert_outside(tds, g, seen, p);
    last = p;
  }

  // Lawson flips. Each flip lowers the lifted surface, so an edge once flipped away never
  // returns: more than n(n-1)/2 flips proves inconsistent predicates.
  const std::uint64_t guard = std::uint64_t{n} * (n - 1) / 2 + 1;
  std::vector<HalfEdge> stack;
  tds.for_each_edge([&](HalfEdge h) { stack.push_back(h); });
  while (!stack.empty()) {
    const HalfEdge h = stack.back();
    stack.pop_back();
    if (edge_conflict(tds, g, h) != Sign::positive) continue;
    if (!is_flippable(tds, g, h)) {
      auto name = [](VertexId v) { return v == kInfinite ? std::string("inf") : std::to_string(v); };
      std::ostringstream msg;
      msg << "sweep: edge " << name(tds.origin(h)) << "-" << name(tds.target(h))
          << " is illegal but not flippable (quadrilateral " << name(tds.origin(h)) << ", "
          << name(tds.apex(tds.twin(h))) << ", " << name(tds.target(h)) << ", "
          << name(tds.apex(h)) << " is not convex): a vertex is redundant";
      res.ok = false;
      res.error = msg.str();
      return res;
    }
    if (++res.flips > guard) {
      res.ok = false;
      res.error = "sweep: more than n(n-1)/2 flips (inconsistent predicates)";
      return res;
    }
    const HalfEdge t = tds.twin(h);
    tds.flip(h);
    for (HalfEdge e : {h, next(h), t, next(t)}) stack.push_back(e);
  }
  return res;
}

template <class Geometry>
BuildResult build_incremental(Tds& tds, const Geometry& g, const std::vector<VertexId>& order) {
  BuildResult res;
  const std::size_t n = g.size();
  tds.clear(n);
  std::vector<VertexId> ord = order.empty() ? spatial_sort_hilbert(g) : order;
  // The first triangle: the first point, the first at another position, the first off
  // their line. Points skipped meanwhile are inserted later like any other.
  std::size_t ib = 1, ic;
  while (ib < ord.size() && detail::same_position(g, ord[0], ord[ib])) ++ib;
  if (ib >= ord.size()) {
    res.dimension = ord.empty() ? -1 : 0;
    return res;
  }
  ic = ib + 1;
  while (ic < ord.size() && g.orient(ord[0], ord[ib], ord[ic]) == Sign::zero) ++ic;
  if (ic >= ord.size()) {
    res.dimension = 1;
    return res;
  }
  VertexId a = ord[0], b = ord[ib], c = ord[ic];
  if (g.orient(a, b, c) == Sign::negative) std::swap(b, c);
  detail::make_triangle(tds, a, b, c);

  detail::Rng rng;
  detail::Regularizer<Geometry> reg(tds, g, res);
  FaceId hint = face_of(tds.edge_of(a));
  if (tds.is_infinite(hint)) hint = detail::finite_face_at(tds, a);
  for (std::size_t i = 1; i < ord.size(); ++i) {
    if (i == ib || i == ic) continue;
    const VertexId p = ord[i];
    const detail::Location loc = detail::locate(tds, g, hint, p, rng);
    bool inserted = true;
    switch (loc.type) {
      case detail::LocateType::vertex: {
        const VertexId v = tds.origin(loc.h);
        // Weights compared through the collinear power test against any other vertex x:
        // positive iff p is heavier than v (CGAL compares the weights directly).
        VertexId x = tds.target(loc.h);
        if (x == kInfinite) x = tds.apex(loc.h);
        const Sign heavier = g.power_collinear(v, x, p);
        // Equal weighted points: CGAL keeps the one inserted first; we keep the smaller
        // id, which is what one-by-one insertion in id order (the oracle) does.
        if (heavier == Sign::negative || (heavier == Sign::zero && v < p)) {
          inserted = false;
          res.hidden.push_back(p);
        } else {
          // p takes v's place; a heavier p may make edges of its link illegal.
          tds.replace_vertex(v, p);
          res.hidden.push_back(v);
          if (heavier == Sign::positive) reg.run(p);
          hint = detail::finite_face_at(tds, p);
          continue;
        }
        break;
      }
      case detail::LocateType::face: {
        const FaceId f = face_of(loc.h);
        if (detail::perturbed_power(g, tds.vertex(f, 0), tds.vertex(f, 1), tds.vertex(f, 2), p) ==
            Sign::negative) {
          inserted = false;
          res.hidden.push_back(p);
          break;
        }
        tds.split_face(f, p);
        break;
      }
      case detail::LocateType::edge: {
        HalfEdge e = loc.h;  // in a finite face
        if (g.power_collinear(tds.origin(e), tds.target(e), p) == Sign::negative) {
          inserted = false;
          res.hidden.push_back(p);
          break;
        }
        // Split the finite face, then flip the edge: (u, w, p) is flat and goes away.
        const VertexId u = tds.origin(e), w = tds.target(e);
        tds.split_face(face_of(e), p);
        HalfEdge flat = kNoEdge;  // u -> w in the flat face (u, w, p)
        tds.for_each_outgoing(u, [&](HalfEdge h) {
          if (tds.target(h) == w && tds.apex(h) == p) flat = h;
        });
        tds.flip(flat);
        break;
      }
      case detail::LocateType::outside:
        detail::insert_outside(tds, g, loc.h, p);
        break;
    }
    if (!inserted) continue;
    reg.run(p);
    if (tds.contains(p)) hint = detail::finite_face_at(tds, p);
    else hint = detail::finite_face_at(tds, a);
  }
  std::sort(res.hidden.begin(), res.hidden.end());
  return res;
}

template <class Geometry>
bool is_valid(const Tds& tds, const Geometry& g, std::ostream* out) {
  auto fail = [&](auto&&... parts) {
    if (out) {
      ((*out << parts), ...);
      *out << '\n';
    }
    return false;
  };
  auto name = [](VertexId v) { return v == kInfinite ? std::string("inf") : std::to_string(v); };
  if (!tds.is_valid(out)) return false;
  if (tds.vertex_slots() != g.size())
    return fail("Tds has ", tds.vertex_slots(), " vertex slots for ", g.size(), " vertices");
  if (tds.num_faces() == 0) return true;  // dimension < 2: nothing is built
  if (!tds.contains(kInfinite)) return fail("the infinite vertex is missing");

  bool ok = true;
  tds.for_each_face([&](FaceId f) {
    if (!ok || tds.is_infinite(f)) return;
    const VertexId a = tds.vertex(f, 0), b = tds.vertex(f, 1), c = tds.vertex(f, 2);
    if (g.orient(a, b, c) != Sign::positive)
      ok = fail("face (", a, ", ", b, ", ", c, ") is not counterclockwise");
  });
  if (!ok) return false;
  tds.for_each_edge([&](HalfEdge h) {
    if (!ok) return;
    if (edge_conflict(tds, g, h) == Sign::positive)
      ok = fail("edge ", name(tds.origin(h)), "-", name(tds.target(h)), " (apices ",
                name(tds.apex(h)), ", ", name(tds.apex(tds.twin(h))),
                ") is illegal: ", detail::is_inf(tds.origin(h)) || detail::is_inf(tds.target(h))
                                      ? "the hull is not convex there"
                                      : "not locally regular");
  });
  if (!ok) return false;

  // The hull must wind once: with every turn convex, the lexicographic order along it
  // changes direction exactly twice (a pentagram would change it more often).
  std::vector<VertexId> hull;
  tds.for_each_outgoing(kInfinite, [&](HalfEdge h) { hull.push_back(tds.target(h)); });
  int changes = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const VertexId p = hull[i], q = hull[(i + 1) % hull.size()], r = hull[(i + 2) % hull.size()];
    if (g.less_xy(p, q) != g.less_xy(q, r)) ++changes;
  }
  if (changes != 2) return fail("the hull winds more than once (", changes, " direction changes)");

  // Every vertex not in the structure must be redundant: located by a walk, it is not in
  // conflict with the face, edge or vertex it lies on, and not outside the hull.
  detail::Rng rng;
  FaceId start = kNoEdge;
  tds.for_each_face([&](FaceId f) {
    if (start == kNoEdge && !tds.is_infinite(f)) start = f;
  });
  for (VertexId p = 0; p < g.size(); ++p) {
    if (tds.contains(p)) continue;
    const detail::Location loc = detail::locate(tds, g, start, p, rng);
    Sign s = Sign::zero;
    switch (loc.type) {
      case detail::LocateType::outside:
        return fail("vertex ", p, " is missing but lies outside the hull");
      case detail::LocateType::face: {
        const FaceId f = face_of(loc.h);
        s = g.power(tds.vertex(f, 0), tds.vertex(f, 1), tds.vertex(f, 2), p);
        break;
      }
      case detail::LocateType::edge:
        s = g.power_collinear(tds.origin(loc.h), tds.target(loc.h), p);
        break;
      case detail::LocateType::vertex: {
        VertexId x = tds.target(loc.h);
        if (x == kInfinite) x = tds.apex(loc.h);
        s = g.power_collinear(tds.origin(loc.h), x, p);
        break;
      }
    }
    if (s == Sign::positive) return fail("vertex ", p, " is missing but not redundant");
  }
  return true;
}

}  // namespace kinetri::triangulation
