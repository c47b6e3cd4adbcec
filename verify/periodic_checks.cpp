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

  // The 3 x 3 copies, exactly, inserted in Hilbert order (each located from the last).
  std::vector<Epeck::Weighted_point_2> points;
  points.reserve(kCopies * n);
  for (std::uint32_t k = 0; k < kCopies; ++k)
    for (std::uint32_t v = 0; v < n; ++v) {
      const RationalDisc d = copy(k * n + v);
      const Epeck::FT r = ft(d.r);
      points.emplace_back(Epeck::Point_2(ft(d.x), ft(d.y)), r * r);
    }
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
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::unordered_map<Rt::Vertex_handle, std::uint32_t> index;
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) index[v] = kNone;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const auto v = handles[i];
    if (v == Rt::Vertex_handle() || !index.count(v) || index[v] != kNone || !(v->point() == points[i])) {
      if (i / n == kCentral) out.hidden.push_back(i % n);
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

  // CGAL's edges at central copies, each with its quadrilateral (for the exemption).
  std::map<PeriodicEdge, std::array<std::uint32_t, 4>> theirs;
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
    const Rt::Face_handle f = e->first;
    const int k = e->second;
    const std::uint32_t a = id(f->vertex(Rt::cw(k))), b = id(f->vertex(Rt::ccw(k)));
    if (a == kNone || b == kNone || (a / n != kCentral && b / n != kCentral)) continue;
    const PeriodicEdge key = normalized_edge(a % n, b % n, copy_cell(b / n) - copy_cell(a / n));
    theirs.emplace(key, std::array<std::uint32_t, 4>{a, b, id(f->vertex(k)), id(rt.mirror_vertex(f, k))});
  }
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
                                       double tol) {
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
              }
          }
    }
  return out;
}

PeriodicStateCheck check_periodic_state(const triangulation::Tds& tds, const triangulation::Corners& corners,
                                        const std::vector<RationalDisc>& unwrapped, double lx, double ly,
                                        double tol) {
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
  out.oracle_mismatches +=
      out.oracle.mismatched.size() + out.oracle.missing.size() + out.oracle.hidden.size();
  name("oracle", out.oracle.mismatched,
       " not in CGAL's regular triangulation of the 3 x 3 periodic copies (exact kernel) and not degenerate");
  name("oracle", out.oracle.missing,
       " of CGAL's regular triangulation of the 3 x 3 periodic copies is not in the torus triangulation");
  for (std::size_t k = 0; k < out.oracle.hidden.size() && k < 3; ++k)
    out.named.push_back(
        {"oracle", {out.oracle.hidden[k]}, "CGAL hides this disc (it overlaps another or an image)"});
  out.pairs = check_periodic_pairs(tds, corners, unwrapped, lx, ly, tol);
  out.contact_edge_violations = out.pairs.contact_violations.size();
  out.overlaps = out.pairs.overlaps.size();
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
