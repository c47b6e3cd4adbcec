// The shadow verifier's whole-state checks on the flat torus (periodic in x and y;
// docs/periodic.md, docs/verifier.md), on exact (rational) positions, independent of the
// engine's own exact checks:
//  * the oracle: CGAL has no 2-D periodic regular triangulation, so the planar
//    Regular_triangulation_2 (Epeck, built from the rationals exactly) of the 3 x 3
//    copies of the discs, each wrapped exactly into [0, Lx) x [0, Ly) and shifted exactly
//    by the periods, stands in for it: first only the copies in a band a few spacings
//    wide around the box, all of them if that does not suffice. Its edges with an
//    endpoint in the central copy, written as (disc, disc, lattice offset), are compared
//    both ways with the torus Tds's edges mapped to the same canonical images. Why this
//    is sound: every face of CGAL's at a central copy is certified, exactly, to be a face
//    of the periodic regular triangulation: its power circle (z, rho) grown to
//    R^2 = rho + max r^2 lies inside the region whose images were all inserted, so no
//    image outside can have negative power against it, and those inside do not (CGAL's
//    face is regular). CGAL's star of a central copy is then the true star on the torus
//    (up to co-power-circular quadrilaterals, which have two valid diagonals and are
//    exempted both ways, decided exactly). A face that cannot be certified even from all
//    3 x 3 copies (a very sparse scene) is reported as a mismatch, never passed.
//  * near pairs, over every periodic image: exact overlaps (negative gap) and the
//    contact-edge property (pairs within tol (r1 + r2) of touching must be an edge with
//    that very offset), found by a periodic bin grid on double approximations with a
//    generous margin, decided in rationals.
// A cylinder (periodic in one direction; docs/periodic.md) is checked as the torus it runs
// on, with the walled direction's padded period: the same oracle and pairs, plus what the
// padding promises and the walls: no pair within the contact tolerance across the padded
// seam (an invariant, counted), and no disc past either wall (exact, the walls where the
// engine places them at the check's time).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "kinetri/triangulation/periodic.hpp"
#include "verify/state_checks.hpp"

namespace kinetri::verify {

/// An edge of the torus: disc j's image at lattice offset o (in periods) relative to disc
/// i, normalized so that i < j, or i == j and o lexicographically positive.
struct PeriodicEdge {
  std::uint32_t i = 0, j = 0;
  triangulation::Cell o;
  friend bool operator==(const PeriodicEdge&, const PeriodicEdge&) = default;
  friend bool operator<(const PeriodicEdge& a, const PeriodicEdge& b) {
    if (a.i != b.i) return a.i < b.i;
    if (a.j != b.j) return a.j < b.j;
    if (a.o.x != b.o.x) return a.o.x < b.o.x;
    return a.o.y < b.o.y;
  }
};
PeriodicEdge normalized_edge(std::uint32_t i, std::uint32_t j, triangulation::Cell o);

/// Discs wrapped exactly: unwrapped[v] = canonical[v] + cell[v] * (Lx, Ly), canonical
/// centres in [0, Lx) x [0, Ly).
struct WrappedDiscs {
  std::vector<RationalDisc> canonical;
  std::vector<triangulation::Cell> cell;
};
WrappedDiscs wrap_exact(const std::vector<RationalDisc>& unwrapped, const number::Rational& lx,
                        const number::Rational& ly);

/// The torus Tds's edges in canonical offsets (between the wrapped images), sorted.
std::vector<PeriodicEdge> torus_edges(const triangulation::Tds& tds, const triangulation::Corners& corners,
                                      const WrappedDiscs& w);

struct PeriodicOracleComparison {
  /// Edges of ours CGAL's 3 x 3 triangulation lacks (quadrilateral not co-power-circular).
  std::vector<PeriodicEdge> mismatched;
  /// Edges of CGAL's at a central copy we lack (quadrilateral not co-power-circular).
  std::vector<PeriodicEdge> missing;
  std::uint64_t degenerate_differences = 0;  // differing diagonals of co-power-circular quadrilaterals
  std::vector<std::uint32_t> hidden;         // discs whose central copy CGAL hides
  std::uint64_t cgal_edges = 0;              // CGAL's edges at central copies (3N when nothing is hidden)
  std::uint64_t copies = 0;                  // weighted points given to CGAL
  bool full_copies = false;                  // all 9N (the band around the box did not suffice)
  /// Faces at central copies not certified as periodic faces even from all 3 x 3 copies
  /// (a scene too sparse for this oracle): each is an oracle mismatch.
  std::uint64_t uncertified = 0;
  std::uint64_t seam_edges = 0;              // of ours, those across the seam (nonzero canonical offset)
};
PeriodicOracleComparison compare_with_cgal_periodic(const triangulation::Tds& tds,
                                                    const triangulation::Corners& corners,
                                                    const std::vector<RationalDisc>& unwrapped, double lx,
                                                    double ly);

struct PeriodicPairCheck {
  std::vector<PeriodicEdge> overlaps;          // exact gap < 0 at that image
  std::vector<PeriodicEdge> contact_violations;  // within the tolerance at that image, not that edge
  std::uint64_t near_pairs = 0;                // pairs within the tolerance (all images)
  std::uint64_t near_pairs_across = 0;         // of those, across the seam (nonzero canonical offset)
  /// A cylinder: the near pairs (within the tolerance, overlapping or not) whose image
  /// crosses the padded seam, i.e. whose offset between the unwrapped positions has a
  /// nonzero component along the walled direction. The walls keep them 2 r_max apart: any
  /// is a broken invariant (the engine seeks no contact there).
  std::vector<PeriodicEdge> padded_seam;
};
/// `padded`: a cylinder's walled direction ({0, 1} periodic in x, {1, 0} periodic in y;
/// {0, 0} the torus), whose period (lx or ly) is the padded one.
PeriodicPairCheck check_periodic_pairs(const triangulation::Tds& tds, const triangulation::Corners& corners,
                                       const std::vector<RationalDisc>& unwrapped, double lx, double ly,
                                       double contact_tolerance, triangulation::Cell padded = {});

/// A cylinder's two walls where the engine places them at the check's time: along the
/// walled direction (padded = {0, 1}: y, bottom and top; {1, 0}: x, left and right), the
/// lower wall at `lo` and the upper at `hi` (rest line plus the engine's offset, exact).
struct CylinderWalls {
  triangulation::Cell padded;
  number::Rational lo, hi;
};
/// Discs reaching past a cylinder's walls (exact: coordinate - r < lo, or + r > hi, on
/// the unwrapped positions, which the walls keep in the box): (disc, 0 lower / 1 upper).
std::vector<std::pair<std::uint32_t, int>> cylinder_wall_overlaps(const std::vector<RationalDisc>& unwrapped,
                                                                  const CylinderWalls& walls);

/// All of the above at one time, as the shadow verifier counts them: the exact validity
/// of the torus triangulation (triangulation::periodic_is_valid) and the oracle are
/// oracle mismatches; the first few of each kind are named (report findings).
struct PeriodicStateCheck {
  std::uint64_t oracle_mismatches = 0, contact_edge_violations = 0, overlaps = 0;
  /// A cylinder: near pairs across the padded seam (PeriodicPairCheck::padded_seam), and
  /// discs past a wall (also counted in overlaps).
  std::uint64_t padded_seam_contacts = 0, wall_overlaps = 0;
  struct Item {
    std::string kind;  // "oracle", "contact_edge", "overlap", "padded_seam"
    std::vector<std::uint32_t> discs;
    std::string what;
  };
  std::vector<Item> named;
  PeriodicOracleComparison oracle;
  PeriodicPairCheck pairs;
};
/// lx, ly: the torus's periods (a cylinder's walled one padded, Engine::period_x/_y);
/// `cylinder`: its walls (nullptr on the torus).
PeriodicStateCheck check_periodic_state(const triangulation::Tds& tds, const triangulation::Corners& corners,
                                        const std::vector<RationalDisc>& unwrapped, double lx, double ly,
                                        double contact_tolerance, const CylinderWalls* cylinder = nullptr);

}  // namespace kinetri::verify
