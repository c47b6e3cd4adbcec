#include "verify/cgal_oracle.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <gmpxx.h>

#include "kinetri/triangulation/spatial_sort.hpp"

#include <algorithm>
#include <type_traits>
#include <unordered_map>

namespace kinetri::verify {

namespace {

using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;

template <class K>
using Rt = CGAL::Regular_triangulation_2<K>;

/// Inserts the weighted points one by one (input order) and reads the edges back.
OracleTriangulation triangulate(const std::vector<Epeck::Weighted_point_2>& points, bool hilbert) {
  using K = Epeck;
  Rt<K> rt;
  std::unordered_map<Rt<K>::Vertex_handle, std::uint32_t> index;
  std::vector<Rt<K>::Vertex_handle> handles(points.size());
  // In input order, or in Hilbert order (each point located from the previous one): the
  // triangulation of distinct weighted points does not depend on the order but for
  // co-power-circular quadrilaterals, and 1e5 discs take a second, not a minute.
  struct Approx {
    const std::vector<Epeck::Weighted_point_2>& p;
    std::size_t size() const { return p.size(); }
    double x(std::uint32_t v) const { return CGAL::to_double(p[v].point().x()); }
    double y(std::uint32_t v) const { return CGAL::to_double(p[v].point().y()); }
  };
  std::vector<std::uint32_t> order(points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i) order[i] = i;
  if (hilbert) order = triangulation::spatial_sort_hilbert(Approx{points});
  Rt<K>::Face_handle hint;
  for (const std::uint32_t i : order) {
    handles[i] = rt.insert(points[i], hint);
    if (handles[i] != Rt<K>::Vertex_handle()) hint = handles[i]->face();
  }
  OracleTriangulation out;
  out.dimension = rt.dimension();
  // A hidden point's insert returns the vertex that hides it (or a null handle); map the
  // live vertices back to their input index by comparing weighted points exactly.
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) index[v] = 0xFFFFFFFFu;
  std::vector<bool> visible(points.size(), false);
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    auto v = handles[i];
    if (v == Rt<K>::Vertex_handle() || !index.count(v)) continue;
    if (v->point() == points[i] && index[v] == 0xFFFFFFFFu) {
      index[v] = i;
      visible[i] = true;
    }
  }
  for (std::uint32_t i = 0; i < points.size(); ++i)
    if (!visible[i]) out.hidden.push_back(i);
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
    auto f = e->first;
    const int k = e->second;
    std::uint32_t a = index[f->vertex(Rt<K>::cw(k))], b = index[f->vertex(Rt<K>::ccw(k))];
    if (a > b) std::swap(a, b);
    out.edges.emplace_back(a, b);
  }
  std::sort(out.edges.begin(), out.edges.end());
  return out;
}

}  // namespace

OracleTriangulation cgal_regular_triangulation(std::span<const geometry::Disc<double>> discs) {
  std::vector<Epeck::Weighted_point_2> points;
  points.reserve(discs.size());
  for (const auto& d : discs) {
    const Epeck::FT r(d.r);
    points.emplace_back(Epeck::Point_2(d.x, d.y), r * r);
  }
  return triangulate(points, false);
}

OracleTriangulation cgal_regular_triangulation(std::span<const geometry::Disc<number::Rational>> discs) {
  // Epeck's exact number type is GMP's mpq_class with gcc here, Boost's gmp_rational with
  // clang (CGAL's choice by configuration): either is built from the mpq exactly.
  const auto ft = [](const auto& q) {  // generic, so that if constexpr discards a branch
    using ET = Epeck::FT::ET;
    if constexpr (std::is_constructible_v<ET, decltype(q)>) return Epeck::FT(ET(q));
    else return Epeck::FT(ET(q.backend().data()));
  };
  std::vector<Epeck::Weighted_point_2> points;
  points.reserve(discs.size());
  for (const auto& d : discs) {
    const Epeck::FT r = ft(d.r);
    points.emplace_back(Epeck::Point_2(ft(d.x), ft(d.y)), r * r);
  }
  return triangulate(points, true);
}

template <class K>
static std::size_t build(std::span<const geometry::Disc<double>> discs) {
  using Wp = typename K::Weighted_point_2;
  std::vector<Wp> pts;
  pts.reserve(discs.size());
  for (const auto& d : discs) pts.emplace_back(typename K::Point_2(d.x, d.y), d.r * d.r);
  Rt<K> rt(pts.begin(), pts.end());
  return rt.number_of_vertices();
}

std::size_t cgal_build_epick(std::span<const geometry::Disc<double>> discs) { return build<Epick>(discs); }
std::size_t cgal_build_epeck(std::span<const geometry::Disc<double>> discs) { return build<Epeck>(discs); }

}  // namespace kinetri::verify
