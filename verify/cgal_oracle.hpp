// The reference oracle: CGAL's Regular_triangulation_2 over an exact kernel, built from
// the same discs (weights r^2 computed exactly). Used by tests, fuzzers and the verifier.
// CGAL headers stay in the .cpp: this file is cheap to include.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "kinetri/geometry/predicates.hpp"
#include "kinetri/number/types.hpp"

namespace kinetri::verify {

struct OracleTriangulation {
  /// Finite edges as (i, j), i < j, sorted; indices into the input span.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  /// Indices of hidden (redundant) discs, sorted.
  std::vector<std::uint32_t> hidden;
  /// CGAL's dimension of the triangulation (-1 .. 2).
  int dimension = -1;
};

/// Regular triangulation by CGAL with an exact kernel (Epeck). Discs are inserted in
/// input order, one by one, which fixes CGAL's choice among equal-weight duplicates.
OracleTriangulation cgal_regular_triangulation(std::span<const geometry::Disc<double>> discs);
/// The same for discs with rational coordinates and radii (the exact positions of the
/// engine's trajectories at some time): Epeck built from the rationals exactly, inserted
/// in Hilbert order (the verifier compares up to co-power-circular quadrilaterals).
OracleTriangulation cgal_regular_triangulation(std::span<const geometry::Disc<number::Rational>> discs);

/// Construction time benchmarks: CGAL with the inexact-constructions kernel (Epick) and
/// the exact one (Epeck), range insertion (spatially sorted). Returns the vertex count.
std::size_t cgal_build_epick(std::span<const geometry::Disc<double>> discs);
std::size_t cgal_build_epeck(std::span<const geometry::Disc<double>> discs);

}  // namespace kinetri::verify
