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

/// A wall moving along its normal as A sin(omega t + phi) (the engine's T values, exact).
struct MovingWallMotion {
  bool moving = false;
  number::Rational amplitude, omega, phase;
};

/// Discs past the moving walls at the exact time t: the gap of disc i to wall k (left,
/// right, bottom, top) is c0 - A sin(omega t + phi) for the left and bottom walls and
/// c0 + A sin(...) for the right and top ones (c0: the gap to the wall's rest line, exact),
/// the displacement enclosed by MPFI at `bits` (certified_wall_offset). A disc is past the
/// wall when the whole enclosure of its gap lies below -tolerance(k), not past it when the
/// whole enclosure lies above, undecided otherwise (never counted either way).
struct MovingWallOverlaps {
  std::uint64_t checked = 0;                                    // disc-wall gaps decided
  std::vector<std::pair<std::uint32_t, std::uint32_t>> overlaps;  // (i, kWall + k)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> undecided;
  double max_depth = 0;  // the largest certified depth inside a moving wall (m), tolerated or not
};

/// The tolerance of the overlap check (docs/verifier.md, "Moving walls"): 64 u (4 D + A (16
/// + 2 |omega t + phi|)), D the box's size along the wall's normal, u T's unit roundoff. It
/// covers the double contact search's promise (a contact where the exact gap is within
/// tau = 64 u (|c0| + |c1| h + |c2| h^2 + A (|s| + |c|)(omega h + 8)) of 0, docs/walls.md;
/// the quadratic's terms over a flight inside the box are below 4 D) and the engine's
/// rounding of the phase omega t + phi (A u |omega t + phi| in the wall's position).
number::Rational moving_wall_overlap_tolerance(const MovingWallMotion& w, const number::Rational& size,
                                               const number::Rational& t, const number::Rational& u);

MovingWallOverlaps moving_wall_overlaps(const std::vector<RationalDisc>& discs, const number::Rational& t,
                                        const number::Rational& width, const number::Rational& height,
                                        const MovingWallMotion walls[4], const number::Rational& u,
                                        unsigned bits);

}  // namespace kinetri::verify
