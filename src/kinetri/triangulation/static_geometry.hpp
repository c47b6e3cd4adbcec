// StaticGeometry: the Geometry of regular_triangulation.hpp for discs at rest, given as
// doubles. Every sign is exact (filtered predicates with an exact fallback).
#pragma once

#include <span>

#include "kinetri/geometry/filtered_predicates.hpp"
#include "kinetri/triangulation/tds.hpp"

namespace kinetri::triangulation {

class StaticGeometry {
 public:
  explicit StaticGeometry(std::span<const geometry::Disc<double>> discs) : d_(discs) {}

  std::size_t size() const { return d_.size(); }
  const geometry::Disc<double>& disc(VertexId v) const { return d_[v]; }
  double x(VertexId v) const { return d_[v].x; }
  double y(VertexId v) const { return d_[v].y; }
  bool less_xy(VertexId a, VertexId b) const {
    return d_[a].x < d_[b].x || (d_[a].x == d_[b].x && d_[a].y < d_[b].y);
  }
  Sign orient(VertexId a, VertexId b, VertexId c) const {
    return geometry::orient2d_filtered(d_[a], d_[b], d_[c]);
  }
  Sign power(VertexId p, VertexId q, VertexId r, VertexId s) const {
    return geometry::power_test_filtered(d_[p], d_[q], d_[r], d_[s]);
  }
  Sign power_collinear(VertexId p, VertexId q, VertexId t) const {
    return geometry::power_test_collinear_filtered(d_[p], d_[q], d_[t]);
  }

 private:
  std::span<const geometry::Disc<double>> d_;
};

}  // namespace kinetri::triangulation
