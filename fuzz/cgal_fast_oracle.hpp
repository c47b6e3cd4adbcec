// The fuzzers' CGAL oracle: the same answer as verify::cgal_regular_triangulation (Epeck,
// input order), built with Epick when that is provably the same computation.
//
// Why it is the same: Regular_triangulation_2's insertion, hiding and tie breaking use
// predicates only (orientation, power tests, xy comparisons; no constructions), and
// Epick's predicates are exact (static and interval filters, then an exact fallback) for
// any finite double input. So on the same input values Epick and Epeck take every branch
// alike and produce the same combinatorics, ties included. The inputs are the same when
// each weight r^2 is a double exactly (Epeck computes r * r in exact arithmetic): checked
// per disc with an fma residual (exact for normal products), else the Epeck oracle runs.
// The coordinates are doubles in both. Epeck's lazy exact numbers cost ~10x more per
// build on the fuzzer's small inputs (docs/fuzzing.md).
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <utility>
#include <vector>

#include "verify/cgal_oracle.hpp"

namespace kinetri::fuzz {

/// Whether r * r rounds to no other value than the exact square (and is not in the
/// subnormal range, where the fma residual itself could round).
inline bool exact_square(double r) {
  const double rr = r * r;
  return std::isfinite(rr) && (r == 0 || rr >= 0x1p-900) && std::fma(r, r, -rr) == 0;
}

/// verify::cgal_regular_triangulation(discs): discs inserted in input order.
inline verify::OracleTriangulation cgal_oracle(std::span<const geometry::Disc<double>> discs) {
  if (!std::all_of(discs.begin(), discs.end(), [](const auto& d) { return exact_square(d.r); }))
    return verify::cgal_regular_triangulation(discs);
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Rt = CGAL::Regular_triangulation_2<K>;
  std::vector<K::Weighted_point_2> points;
  points.reserve(discs.size());
  for (const auto& d : discs) points.emplace_back(K::Point_2(d.x, d.y), d.r * d.r);
  Rt rt;
  std::vector<Rt::Vertex_handle> handles(points.size());
  Rt::Face_handle hint;
  for (std::size_t i = 0; i < points.size(); ++i) {
    handles[i] = rt.insert(points[i], hint);
    if (handles[i] != Rt::Vertex_handle()) hint = handles[i]->face();
  }
  verify::OracleTriangulation out;
  out.dimension = rt.dimension();
  // A hidden point's insert returns the vertex hiding it (or null): a live vertex belongs
  // to the first input whose handle it is and whose weighted point it equals. The index is
  // one sorted vector of (live vertex, input), not a hash map: a node per vertex was a tenth
  // of the oracle's allocations, which ASan makes the expensive part (docs/fuzzing.md).
  using Entry = std::pair<Rt::Vertex*, std::uint32_t>;
  std::vector<Entry> index;
  index.reserve(rt.number_of_vertices());
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
    index.emplace_back(&*v, 0xFFFFFFFFu);
  std::sort(index.begin(), index.end());
  const auto slot = [&](Rt::Vertex* v) {
    const auto it = std::lower_bound(index.begin(), index.end(), Entry{v, 0});
    return it != index.end() && it->first == v ? &it->second : nullptr;
  };
  std::vector<bool> visible(points.size(), false);
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const auto v = handles[i];
    std::uint32_t* s = v == Rt::Vertex_handle() ? nullptr : slot(&*v);
    if (s == nullptr) continue;
    if (v->point() == points[i] && *s == 0xFFFFFFFFu) *s = i, visible[i] = true;
  }
  for (std::uint32_t i = 0; i < points.size(); ++i)
    if (!visible[i]) out.hidden.push_back(i);
  out.edges.reserve(3 * rt.number_of_vertices());
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
    std::uint32_t a = *slot(&*e->first->vertex(Rt::cw(e->second))), b = *slot(&*e->first->vertex(Rt::ccw(e->second)));
    if (a > b) std::swap(a, b);
    out.edges.emplace_back(a, b);
  }
  std::sort(out.edges.begin(), out.edges.end());
  return out;
}

}  // namespace kinetri::fuzz
