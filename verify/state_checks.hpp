// Checks of a whole state at one time, on exact (rational) positions: the triangulation
// against CGAL's Regular_triangulation_2 (exact kernel) and overlaps by the exact sign of
// every near pair's gap. Used by the shadow verifier every K events.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "kinetri/geometry/predicates.hpp"
#include "kinetri/number/types.hpp"
#include "kinetri/triangulation/tds.hpp"

namespace kinetri::verify {

using RationalDisc = geometry::Disc<number::Rational>;

struct OracleComparison {
  /// Edges of ours that CGAL's triangulation lacks although their quadrilateral is not
  /// co-power-circular (a degenerate quadrilateral has two valid diagonals: not counted),
  /// and edges on our hull that CGAL lacks.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> mismatched;
  std::uint64_t degenerate_differences = 0;  // differing diagonals of co-power-circular quadrilaterals
  std::vector<std::uint32_t> hidden;         // discs CGAL hides (only possible when discs overlap)
};

OracleComparison compare_with_cgal(const triangulation::Tds& tds, const std::vector<RationalDisc>& discs);

/// Pairs (i < j) whose exact gap |ci - cj| - ri - rj is negative, and discs reaching past
/// a wall (listed as (i, kWall + k), k = left, right, bottom, top) for the walls marked
/// static; found with a sweep on double approximations, decided exactly.
inline constexpr std::uint32_t kWall = 0xFFFFFFF0u;
std::vector<std::pair<std::uint32_t, std::uint32_t>> exact_overlaps(const std::vector<RationalDisc>& discs,
                                                                    double width, double height,
                                                                    const bool static_wall[4]);

}  // namespace kinetri::verify
