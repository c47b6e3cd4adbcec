// The double-precision first pass of the certified moving-wall search
// (verify/wall_roots_certified.hpp; certified_wall_contact runs it first): the same search
// as the MPFI one (pieces left to right, each accepted when the gap or its slope has a
// certain sign over it, halved otherwise; the same proofs of "never"), in rigorous double
// intervals (verify/double_interval.hpp), so every decision it makes is a fact. What it
// cannot decide at double's resolution (a graze, a piece narrower than 2^-39 relative, the
// piece budget) it leaves to the MPFI search, which then runs from the start as before. A
// contact it finds it narrows by interval Newton steps in double; Newton steps at the
// caller's precision narrow that bracket further, evaluating only the gap at a point there.
// Why: the MPFI search at 160 bits cost 0.2-0.3 ms per moving-wall contact, most of it
// MPFR's per-operation overhead and its sin and cos; a double interval operation costs a
// few nanoseconds (docs/verifier.md, "Cost on the shaken seed scenes").
#pragma once

#include <optional>
#include <utility>

#include "kinetri/number/number_traits.hpp"
#include "kinetri/physics/wall_roots.hpp"
#include "verify/wall_roots_certified.hpp"

namespace kinetri::verify {

struct WallFirstPass {
  enum class Kind {
    none,         // no contact in [0, searched_to) (searched_to >= the horizon), or never
    contact_now,  // the contact is at 0 (decided exactly by the derivatives at 0)
    bracket,      // the first contact lies in [lo, hi]: gap >= 0 at lo, <= 0 at hi, strictly
                  // decreasing on [lo, hi]
    unresolved    // a graze double cannot resolve, or the piece budget: nothing decided
  };
  Kind kind = Kind::unresolved;
  double lo = 0, hi = 0;
  /// bracket: an enclosure [slope_lo, slope_hi] < 0 of the gap's slope over [lo, hi] (for
  /// Newton steps at a higher precision: it holds on every sub-bracket).
  double slope_lo = 0, slope_hi = 0;
  number::Rational searched_to;  // none: the horizon or beyond it; never: the horizon, or 0 without one
  bool never = false;
  long pieces = 0;  // pieces and Newton steps examined (cost)
};

/// The first pass for a moving wall (amplitude > 0, omega > 0, sin and cos of the phase not
/// both 0; the caller's static cases go to the exact oracle): the semantics of
/// certified_wall_contact. Up to max_pieces pieces. It relies on rounding to nearest, and is
/// unresolved under another rounding mode.
WallFirstPass wall_first_pass(const physics::WallGap<number::Rational>& g,
                              const std::optional<number::Rational>& horizon, long max_pieces);

/// An enclosure [lo, hi] of the gap's slope at the exact time t in rigorous double intervals
/// (a cheap first look; certified_gap at order 1 is the narrow one).
std::pair<double, double> wall_slope_bounds(const physics::WallGap<number::Rational>& g,
                                            const number::Rational& t);

/// certified_wall_contact without the first pass: the MPFI search alone, as before the first
/// pass existed (the reference the tests compare the two-pass search with). Same semantics;
/// a contact's enclosure is 2^-(bits - 16) relative in both.
CertifiedWallContact certified_wall_contact_mpfi(const physics::WallGap<number::Rational>& g,
                                                 const std::optional<number::Rational>& horizon,
                                                 unsigned bits, long max_pieces = 200000);

}  // namespace kinetri::verify
