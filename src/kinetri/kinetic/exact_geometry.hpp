// ExactGeometry: the triangulation Geometry over discs with rational coordinates, every
// sign exact. The engine converts its current positions (whatever its number type) to
// rationals exactly and checks its triangulation against this: an observer, never used
// to drive the simulation.
#pragma once

#include <utility>
#include <vector>

#include "kinetri/geometry/predicates.hpp"
#include "kinetri/triangulation/tds.hpp"

namespace kinetri::kinetic {

class ExactGeometry {
 public:
  using R = number::Rational;
  explicit ExactGeometry(std::vector<geometry::Disc<R>> discs) : d_(std::move(discs)) {}

  std::size_t size() const { return d_.size(); }
  const geometry::Disc<R>& disc(triangulation::VertexId v) const { return d_[v]; }
  double x(triangulation::VertexId v) const { return d_[v].x.convert_to<double>(); }
  double y(triangulation::VertexId v) const { return d_[v].y.convert_to<double>(); }
  bool less_xy(triangulation::VertexId a, triangulation::VertexId b) const {
    return d_[a].x < d_[b].x || (d_[a].x == d_[b].x && d_[a].y < d_[b].y);
  }
  Sign orient(triangulation::VertexId a, triangulation::VertexId b, triangulation::VertexId c) const {
    return geometry::orient2d(d_[a], d_[b], d_[c]);
  }
  Sign power(triangulation::VertexId p, triangulation::VertexId q, triangulation::VertexId r,
             triangulation::VertexId s) const {
    return geometry::power_test(d_[p], d_[q], d_[r], d_[s]);
  }
  Sign power_collinear(triangulation::VertexId p, triangulation::VertexId q,
                       triangulation::VertexId t) const {
    return geometry::power_test_collinear(d_[p], d_[q], d_[t]);
  }

 private:
  std::vector<geometry::Disc<R>> d_;
};

}  // namespace kinetri::kinetic
