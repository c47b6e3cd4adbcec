#include "verify/periodic_checks.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>
#include <unordered_map>

#include "kinetri/triangulation/spatial_sort.hpp"

namespace kinetri::verify {

using number::Rational;
using triangulation::Cell;
using triangulation::HalfEdge;

namespace {

using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using Rt = CGAL::Regular_triangulation_2<Epeck>;

constexpr std::uint32_t kCopies = 9, kCentral = 4;
/// Copy k of the 3 x 3 (k = 0 .. 8), central copy 4: its lattice cell.
Cell copy_cell(std::uint32_t k) {
  return {static_cast<std::int32_t>(k % 3) - 1, static_cast<std::int32_t>(k / 3) - 1};
}

RationalDisc shifted(const RationalDisc& d, const Cell& c, const Rational& lx, const Rational& ly) {
  return {d.x + Rational(c.x) * lx, d.y + Rational(c.y) * ly, d.r};
}

template <class Q>  // a template, so that if constexpr discards the branch that does not compile
Epeck::FT ft(const Q& q) {
  // Epeck's exact number type is GMP's mpq_class with gcc, Boost's gmp_rational with
  // clang (CGAL's choice by configuration): either is built from the mpq exactly.
  using ET = Epeck::FT::ET;
  if constexpr (std::is_constructible_v<ET, const Q&>) return Epeck::FT(ET(q));
  else return Epeck::FT(ET(q.backend().data()));
}

}  // namespace

PeriodicEdge normalized_edge(std::uint32_t i, std::uint32_t j, Cell o) {
  if (j < i || (i == j && (o.x < 0 || (o.x == 0 && o.y < 0)))) return {j, i, Cell{} - o};
  return {i, j, o};
}

WrappedDiscs wrap_exact(const std::vector<RationalDisc>& d, const Rational& lx, const Rational& ly) {
  WrappedDiscs w;
  w.canonical.resize(d.size());
  w.cell.resize(d.size());
  const double lxd = lx.convert_to<double>(), lyd = ly.convert_to<double>();
  const auto wrap = [](const Rational& x, const Rational& l, double ld, Rational& out) {
    // A guess by doubles, then made exact: 0 <= x - k l < l.
    auto k = static_cast<std::int32_t>(std::floor(x.convert_to<double>() / ld));
    out = x - Rational(k) * l;
    while (out < 0) --k, out += l;
    while (out >= l) ++k, out -= l;
    return k;
  };
  for (std::size_t v = 0; v < d.size(); ++v) {
    w.canonical[v].r = d[v].r;
    w.cell[v].x = wrap(d[v].x, lx, lxd, w.canonical[v].x);
    w.cell[v].y = wrap(d[v].y, ly, lyd, w.canonical[v].y);
  }
  return w;
}

std::vector<PeriodicEdge> torus_edges(const triangulation::Tds& tds, const triangulation::Corners& corners,
                                      const WrappedDiscs& w) {
  std::vector<PeriodicEdge> out;
  tds.for_each_edge([&](HalfEdge h) {
    const auto u = tds.origin(h), v = tds.target(h);
    // p_v + o L - p_u with p = canonical + cell L: the offset between canonical images.
    const Cell o = triangulation::edge_offset(corners, h) + w.cell[v] - w.cell[u];
    out.push_back(normalized_edge(u, v, o));
  });
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

/// CGAL's stars of the central copies: the regular triangulation of the copies in the
/// 3 x 3 that lie in the region [-mx, Lx + mx] x [-my, Ly + my] (all of them when `full`),
/// its edges at central copies (each with its quadrilateral), the central copies it hides,
/// and how many faces at central copies it could not certify as faces of the periodic
/// regular triangulation (an infinite face, or a power circle reaching out of the region).
struct CgalStars {
  std::map<PeriodicEdge, std::array<std::uint32_t, 4>> edges;
  std::vector<std::uint32_t> hidden;
  std::uint64_t uncertified = 0, points = 0;
};
constexpr std::uint32_t kNone = 0xFFFFFFFFu;

CgalStars cgal_stars(const WrappedDiscs& w, const Rational& rlx, const Rational& rly, double mx, double my,
                     bool full) {
  CgalStars out;
  const std::uint32_t n = static_cast<std::uint32_t>(w.canonical.size());
  const double lx = rlx.convert_to<double>(), ly = rly.convert_to<double>();
  // The region the copies must fill: every periodic image in it is one of the 3 x 3
  // copies (margins at most a period), and every one of those is inserted (doubles with a
  // slack far above their rounding decide, generously).
  const Rational lo_x = full ? -rlx : Rational(-mx), hi_x = full ? Rational(2) * rlx : rlx + Rational(mx);
  const Rational lo_y = full ? -rly : Rational(-my), hi_y = full ? Rational(2) * rly : rly + Rational(my);
  const double sx = 1e-9 * lx, sy = 1e-9 * ly;
  std::vector<std::uint32_t> global;  // the copy index k n + v of each inserted point
  std::vector<RationalDisc> exact;
  std::vector<Epeck::Weighted_point_2> points;
  Rational w_max(0);
  for (std::uint32_t k = 0; k < kCopies; ++k)
    for (std::uint32_t v = 0; v < n; ++v) {
      if (k != kCentral && !full) {
        const Cell c = copy_cell(k);
        const double x = w.canonical[v].x.convert_to<double>() + c.x * lx;
        const double y = w.canonical[v].y.convert_to<double>() + c.y * ly;
        if (x < -mx - sx || x > lx + mx + sx || y < -my - sy || y > ly + my + sy) continue;
      }
      const RationalDisc d = shifted(w.canonical[v], copy_cell(k), rlx, rly);
      const Epeck::FT r = ft(d.r);
      global.push_back(k * n + v);
      exact.push_back(d);
      points.emplace_back(Epeck::Point_2(ft(d.x), ft(d.y)), r * r);
      w_max = std::max(w_max, d.r * d.r);
    }
  out.points = points.size();
  struct Approx {
    const std::vector<Epeck::Weighted_point_2>& p;
    std::size_t size() const { return p.size(); }
    double x(std::uint32_t v) const { return CGAL::to_double(p[v].point().x()); }
    double y(std::uint32_t v) const { return CGAL::to_double(p[v].point().y()); }
  };
  Rt rt;
  std::vector<Rt::Vertex_handle> handles(points.size());
  Rt::Face_handle hint;
  for (const std::uint32_t i : triangulation::spatial_sort_hilbert(Approx{points})) {
    handles[i] = rt.insert(points[i], hint);
    if (handles[i] != Rt::Vertex_handle()) hint = handles[i]->face();
  }
  // A hidden point's insert returns the vertex that hides it (or a null handle): map the
  // live vertices back to their input index by comparing weighted points exactly.
  std::unordered_map<Rt::Vertex_handle, std::uint32_t> index;
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) index[v] = kNone;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const auto v = handles[i];
    if (v == Rt::Vertex_handle() || !index.count(v) || index[v] != kNone || !(v->point() == points[i])) {
      if (global[i] / n == kCentral) out.hidden.push_back(global[i] % n);
      continue;
    }
    index[v] = i;
  }
  std::sort(out.hidden.begin(), out.hidden.end());
  const auto id = [&](Rt::Vertex_handle v) -> std::uint32_t {
    if (rt.is_infinite(v)) return kNone;
    const auto it = index.find(v);
    return it == index.end() ? kNone : it->second;
  };
  const auto central = [&](std::uint32_t i) { return i != kNone && global[i] / n == kCentral; };

  // Each face at a central copy is a face of the periodic regular triangulation if no
  // image has negative power against its power circle (z, rho): an image p of weight
  // w <= w_max conflicts only if |p - z|^2 < rho + w_max = R^2. Those outside the region
  // cannot when the disc (z, R) lies inside it; those inside were inserted, and CGAL's
  // face is regular for them. Decided in rationals.
  std::set<Rt::Face_handle> seen;
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
    if (!central(id(v))) continue;
    Rt::Face_circulator fc = rt.incident_faces(v), done = fc;
    do {
      const Rt::Face_handle f = fc;
      if (!seen.insert(f).second) continue;
      if (rt.is_infinite(f)) {
        ++out.uncertified;
        continue;
      }
      const RationalDisc& a = exact[id(f->vertex(0))];
      const RationalDisc& b = exact[id(f->vertex(1))];
      const RationalDisc& c = exact[id(f->vertex(2))];
      const Rational ax = 2 * (b.x - a.x), ay = 2 * (b.y - a.y), bx = 2 * (c.x - a.x), by = 2 * (c.y - a.y);
      const Rational pa = a.x * a.x + a.y * a.y - a.r * a.r;
      const Rational r1 = b.x * b.x + b.y * b.y - b.r * b.r - pa, r2 = c.x * c.x + c.y * c.y - c.r * c.r - pa;
      // z = (X, Y) / D, and everything times D^2, without a division (whose gcds dominate).
      const Rational D = ax * by - ay * bx;
      if (D == 0) {
        ++out.uncertified;
        continue;
      }
      const Rational X = r1 * by - ay * r2, Y = ax * r2 - r1 * bx;
      const Rational ex = X - a.x * D, ey = Y - a.y * D;
      const Rational Q = ex * ex + ey * ey + (w_max - a.r * a.r) * D * D;  // R^2 D^2
      const int sd = D > 0 ? 1 : -1;
      const auto inside = [&](const Rational& Z, const Rational& lo, const Rational& hi) {
        const Rational below = (Z - lo * D) * sd, above = (hi * D - Z) * sd;  // (z - lo) |D|, (hi - z) |D|
        return below >= 0 && above >= 0 && below * below >= Q && above * above >= Q;
      };
      if (Q > 0 && !(inside(X, lo_x, hi_x) && inside(Y, lo_y, hi_y))) ++out.uncertified;
    } while (++fc != done);
  }

  // CGAL's edges at central copies, each with its quadrilateral (for the exemption).
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
    const Rt::Face_handle f = e->first;
    const int k = e->second;
    const std::uint32_t a = id(f->vertex(Rt::cw(k))), b = id(f->vertex(Rt::ccw(k)));
    if (a == kNone || b == kNone || (!central(a) && !central(b))) continue;
    const auto g = [&](std::uint32_t i) { return i == kNone ? kNone : global[i]; };
    const PeriodicEdge key =
        normalized_edge(g(a) % n, g(b) % n, copy_cell(g(b) / n) - copy_cell(g(a) / n));
    out.edges.emplace(key, std::array<std::uint32_t, 4>{g(a), g(b), g(id(f->vertex(k))),
                                                        g(id(rt.mirror_vertex(f, k)))});
  }
  return out;
}

}  // namespace

PeriodicOracleComparison compare_with_cgal_periodic(const triangulation::Tds& tds,
                                                    const triangulation::Corners& corners,
                                                    const std::vector<RationalDisc>& unwrapped, double lx,
                                                    double ly) {
  PeriodicOracleComparison out;
  const Rational rlx(lx), rly(ly);
  const WrappedDiscs w = wrap_exact(unwrapped, rlx, rly);
  const std::uint32_t n = static_cast<std::uint32_t>(unwrapped.size());
  const auto copy = [&](std::uint32_t index) {
    return shifted(w.canonical[index % n], copy_cell(index / n), rlx, rly);
  };
  // First the copies in a band a few spacings wide around the box (a ninth of the work
  // for 1024 discs); if some face at a central copy cannot be certified from them, all
  // 3 x 3 copies.
  double r_max = 0;
  for (const RationalDisc& d : unwrapped) r_max = std::max(r_max, d.r.convert_to<double>());
  const double spacing = std::sqrt(lx * ly / std::max<std::uint32_t>(n, 1));
  CgalStars cgal = cgal_stars(w, rlx, rly, std::min(lx, 4 * spacing + 4 * r_max),
                              std::min(ly, 4 * spacing + 4 * r_max), false);
  if (cgal.uncertified > 0) {
    cgal = cgal_stars(w, rlx, rly, lx, ly, true);
    out.full_copies = true;
  }
  out.copies = cgal.points;
  out.uncertified = cgal.uncertified;
  out.hidden = cgal.hidden;
  const auto& theirs = cgal.edges;
  out.cgal_edges = theirs.size();

  const std::vector<PeriodicEdge> ours = torus_edges(tds, corners, w);
  for (const PeriodicEdge& e : ours)
    if (!(e.o == Cell{})) ++out.seam_edges;
  // Ours that CGAL lacks, unless the quadrilateral (its images in the Tds) is degenerate.
  std::set<PeriodicEdge> mine(ours.begin(), ours.end());
  tds.for_each_edge([&](HalfEdge h) {
    const auto u = tds.origin(h), v = tds.target(h);
    const PeriodicEdge key =
        normalized_edge(u, v, triangulation::edge_offset(corners, h) + w.cell[v] - w.cell[u]);
    if (theirs.count(key)) return;
    Cell q[4];
    triangulation::quad_cells(tds, corners, h, q);
    const triangulation::VertexId ids[4] = {u, v, tds.apex(h), tds.apex(tds.twin(h))};
    RationalDisc p[4];
    for (int i = 0; i < 4; ++i) p[i] = shifted(unwrapped[ids[i]], q[i], rlx, rly);
    if (geometry::power_test(p[0], p[1], p[2], p[3]) == Sign::zero) {
      ++out.degenerate_differences;
      return;
    }
    out.mismatched.push_back(key);
  });
  // CGAL's that we lack, unless its quadrilateral is degenerate.
  for (const auto& [key, quad] : theirs) {
    if (mine.count(key)) continue;
    const bool finite = quad[2] != kNone && quad[3] != kNone;
    if (finite &&
        geometry::power_test(copy(quad[0]), copy(quad[1]), copy(quad[2]), copy(quad[3])) == Sign::zero)
      continue;  // counted on our side
    out.missing.push_back(key);
  }
  return out;
}

PeriodicPairCheck check_periodic_pairs(const triangulation::Tds& tds, const triangulation::Corners& corners,
                                       const std::vector<RationalDisc>& unwrapped, double lx, double ly,
                                       double tol, Cell padded) {
  PeriodicPairCheck out;
  const Rational rlx(lx), rly(ly), factor = Rational(1) + Rational(tol);
  const WrappedDiscs w = wrap_exact(unwrapped, rlx, rly);
  const std::vector<PeriodicEdge> edge_list = torus_edges(tds, corners, w);
  const std::set<PeriodicEdge> edges(edge_list.begin(), edge_list.end());
  const std::size_t n = unwrapped.size();
  std::vector<double> x(n), y(n), r(n);
  double r_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = w.canonical[i].x.convert_to<double>();
    y[i] = w.canonical[i].y.convert_to<double>();
    r[i] = w.canonical[i].r.convert_to<double>();
    r_max = std::max(r_max, r[i]);
  }
  // A periodic grid of bins at least as wide as any reach (with room for rounding), so
  // that every near pair at any image lies in neighbouring bins (modulo the grid).
  const double slack = 1e-12 * std::max(lx, ly);
  const double bin = 2 * r_max * (1 + 2 * tol) * 1.001 + slack;
  const auto bins_along = [&](double l) {
    const double cap = 2 * std::ceil(std::sqrt(static_cast<double>(n))) + 1;
    return static_cast<int>(std::max(1.0, std::min(cap, std::floor(l / bin))));
  };
  const int nx = bins_along(lx), ny = bins_along(ly);
  const auto bin_of = [](double v, double l, int nb) {
    return std::clamp(static_cast<int>(std::floor(v / (l / nb))), 0, nb - 1);
  };
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nx) * ny);
  for (std::uint32_t i = 0; i < n; ++i)
    grid[static_cast<std::size_t>(bin_of(y[i], ly, ny)) * nx + bin_of(x[i], lx, nx)].push_back(i);
  for (int by = 0; by < ny; ++by)
    for (int bx = 0; bx < nx; ++bx) {
      std::vector<std::size_t> around;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          around.push_back(static_cast<std::size_t>((by + dy + ny) % ny) * nx + (bx + dx + nx) % nx);
      std::sort(around.begin(), around.end());
      around.erase(std::unique(around.begin(), around.end()), around.end());
      for (const std::uint32_t i : grid[static_cast<std::size_t>(by) * nx + bx])
        for (const std::size_t b : around)
          for (const std::uint32_t j : grid[b]) {
            if (j < i) continue;  // each pair once (the bin lists are unique)
            const double reach = (r[i] + r[j]) * (1 + 2 * tol) * 1.0001 + slack;
            for (int oy = -1; oy <= 1; ++oy)
              for (int ox = -1; ox <= 1; ++ox) {
                if (i == j && !(ox > 0 || (ox == 0 && oy > 0))) continue;
                const double ddx = x[j] + ox * lx - x[i], ddy = y[j] + oy * ly - y[i];
                if (ddx * ddx + ddy * ddy > reach * reach) continue;
                const Rational ex = w.canonical[j].x + Rational(ox) * rlx - w.canonical[i].x;
                const Rational ey = w.canonical[j].y + Rational(oy) * rly - w.canonical[i].y;
                const Rational sigma = w.canonical[i].r + w.canonical[j].r, d2 = ex * ex + ey * ey;
                const PeriodicEdge e{i, j, Cell{ox, oy}};
                if (d2 < sigma * sigma) out.overlaps.push_back(e);
                const Rational reach_q = sigma * factor;
                if (d2 > reach_q * reach_q) continue;
                ++out.near_pairs;
                if (!(e.o == Cell{})) ++out.near_pairs_across;
                if (!edges.count(e)) out.contact_violations.push_back(e);
                // The offset between the unwrapped positions (p = canonical + cell L): along a
                // cylinder's walled direction the positions are the discs' own (not wrapped), so a
                // nonzero component there is an image across the padded seam.
                const Cell u = e.o + w.cell[i] - w.cell[j];
                if (u.x * padded.x + u.y * padded.y != 0) out.padded_seam.push_back(e);
              }
          }
    }
  return out;
}

std::vector<std::pair<std::uint32_t, int>> cylinder_wall_overlaps(const std::vector<RationalDisc>& unwrapped,
                                                                  const CylinderWalls& walls) {
  std::vector<std::pair<std::uint32_t, int>> out;
  const bool along_y = walls.padded.y != 0;
  for (std::uint32_t i = 0; i < unwrapped.size(); ++i) {
    const RationalDisc& d = unwrapped[i];
    const Rational& c = along_y ? d.y : d.x;
    if (c - d.r < walls.lo) out.emplace_back(i, 0);
    if (c + d.r > walls.hi) out.emplace_back(i, 1);
  }
  return out;
}

PeriodicStateCheck check_periodic_state(const triangulation::Tds& tds, const triangulation::Corners& corners,
                                        const std::vector<RationalDisc>& unwrapped, double lx, double ly,
                                        double tol, const CylinderWalls* cylinder) {
  PeriodicStateCheck out;
  std::ostringstream why;
  if (!triangulation::periodic_is_valid(tds, corners, unwrapped, Rational(lx), Rational(ly), &why)) {
    ++out.oracle_mismatches;
    std::string reason = why.str();
    while (!reason.empty() && reason.back() == '\n') reason.pop_back();
    const std::string what =
        "the torus triangulation is not valid and regular halfway to the next event (exact): ";
    out.named.push_back({"oracle", {}, what + reason});
  }
  const auto offset = [](const PeriodicEdge& e) {
    std::ostringstream s;
    s << " (offset (" << e.o.x << ", " << e.o.y << ")" << (e.o == Cell{} ? "" : ": across the seam") << ")";
    return s.str();
  };
  const auto name = [&](const char* kind, const std::vector<PeriodicEdge>& list, const std::string& what) {
    for (std::size_t k = 0; k < list.size() && k < 3; ++k)
      out.named.push_back({kind, {list[k].i, list[k].j}, "edge" + offset(list[k]) + what});
  };
  out.oracle = compare_with_cgal_periodic(tds, corners, unwrapped, lx, ly);
  out.oracle_mismatches += out.oracle.mismatched.size() + out.oracle.missing.size() +
                           out.oracle.hidden.size() + out.oracle.uncertified;
  if (out.oracle.uncertified > 0)
    out.named.push_back({"oracle", {},
                         std::to_string(out.oracle.uncertified) +
                             " faces of CGAL's triangulation of the 3 x 3 periodic copies at the central "
                             "copy cannot be certified as periodic faces (power circles reach past the "
                             "copies: the scene is too sparse for this oracle)"});
  name("oracle", out.oracle.mismatched,
       " not in CGAL's regular triangulation of the 3 x 3 periodic copies (exact kernel) and not degenerate");
  name("oracle", out.oracle.missing,
       " of CGAL's regular triangulation of the 3 x 3 periodic copies is not in the torus triangulation");
  for (std::size_t k = 0; k < out.oracle.hidden.size() && k < 3; ++k)
    out.named.push_back(
        {"oracle", {out.oracle.hidden[k]}, "CGAL hides this disc (it overlaps another or an image)"});
  out.pairs =
      check_periodic_pairs(tds, corners, unwrapped, lx, ly, tol, cylinder ? cylinder->padded : Cell{});
  out.contact_edge_violations = out.pairs.contact_violations.size();
  out.overlaps = out.pairs.overlaps.size();
  out.padded_seam_contacts = out.pairs.padded_seam.size();
  for (std::size_t k = 0; k < out.pairs.padded_seam.size() && k < 3; ++k) {
    const PeriodicEdge& e = out.pairs.padded_seam[k];
    out.named.push_back({"padded_seam", {e.i, e.j},
                         "discs within the contact tolerance across the cylinder's padded seam (the walls "
                         "should keep them 2 r_max apart; the engine seeks no contact there)" +
                             offset(e)});
  }
  if (cylinder) {
    const auto past = cylinder_wall_overlaps(unwrapped, *cylinder);
    out.wall_overlaps = past.size();
    out.overlaps += past.size();
    const bool along_y = cylinder->padded.y != 0;
    const char* lower = along_y ? "bottom" : "left";
    const char* upper = along_y ? "top" : "right";
    for (std::size_t k = 0; k < past.size() && k < 3; ++k)
      out.named.push_back({"overlap", {past[k].first},
                           std::string("exact overlap with the ") + (past[k].second == 0 ? lower : upper) +
                               " wall (the cylinder's walls where the engine places them)"});
  }
  for (std::size_t k = 0; k < out.pairs.contact_violations.size() && k < 3; ++k) {
    const PeriodicEdge& e = out.pairs.contact_violations[k];
    out.named.push_back(
        {"contact_edge", {e.i, e.j}, "discs within the contact tolerance are not an edge" + offset(e)});
  }
  for (std::size_t k = 0; k < out.pairs.overlaps.size() && k < 3; ++k) {
    const PeriodicEdge& e = out.pairs.overlaps[k];
    out.named.push_back({"overlap", {e.i, e.j}, "exact overlap" + offset(e)});
  }
  return out;
}

}  // namespace kinetri::verify
