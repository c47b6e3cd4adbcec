// The certified reference for physics::first_wall_contact: the first contact of a disc
// with a sinusoidally moving wall, for exact rational inputs, decided with MPFI interval
// arithmetic (outward rounding, certified sin and cos) at a chosen precision. Same
// semantics as the floating search with every decision exact: the gap at now and its
// derivatives at now are rationals; elsewhere the search cuts [0, horizon) into pieces on
// which the gap has a certain sign or is strictly monotone (interval enclosures), and
// encloses the first crossing by interval Newton steps. A static wall (amplitude 0, omega
// 0, or sin = cos = 0) goes to the exact polynomial oracle (verify/exact_roots.hpp).
// docs/walls.md, "Certified reference". The same search runs first in rigorous double
// intervals (verify/wall_roots_first_pass.hpp): its decisions are final, its bracket of a
// contact is narrowed by Newton steps at `bits`, and MPFI searches from the start only what
// double cannot resolve (docs/verifier.md, "Cost on the shaken seed scenes").
#pragma once

#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include "kinetri/number/number_traits.hpp"
#include "kinetri/physics/wall_roots.hpp"

namespace kinetri::verify {

struct CertifiedWallContact {
  enum class Kind { contact, none, undecided };
  Kind kind = Kind::none;
  /// contact: the first contact time lies in [lo, hi] (lo == hi == 0 for a contact now).
  /// none: no contact in [0, hi) (hi = the horizon, or where the piece budget ran out);
  ///   never: no contact at all (then hi is the horizon, or 0 without one).
  /// undecided: no contact in [0, lo); on [lo, hi] the gap comes within the precision's
  ///   resolution of 0 without a certain sign or monotony (a graze T cannot resolve).
  number::Rational lo, hi;
  bool never = false;
  long pieces = 0;  // intervals examined (cost)
};

/// The first contact with the semantics of physics::first_wall_contact, decided exactly:
/// gap(0) > 0: the first t > 0 where the gap turns negative (touches are none); gap(0) <= 0
/// and the first nonzero derivative of the gap at 0 (order 1..4) negative: 0; otherwise the
/// first time the gap turns negative after it turned positive. `bits`: MPFI precision
/// (the inputs are enclosed in intervals of that precision, so they need not be
/// representable). horizon nullopt: unbounded (the search then needs a proof of "never").
CertifiedWallContact certified_wall_contact(const physics::WallGap<number::Rational>& g,
                                            const std::optional<number::Rational>& horizon, unsigned bits,
                                            long max_pieces = 200000);

/// An enclosure [lo, hi] of the exact gap (order 0) or its derivative of that order
/// (1 .. 4) at t.
std::pair<number::Rational, number::Rational> certified_gap(const physics::WallGap<number::Rational>& g,
                                                            const number::Rational& t, unsigned bits,
                                                            int order = 0);

/// An enclosure [lo, hi] of a wall's displacement A sin(omega t + phi) at the exact time t
/// (MPFI at `bits`; the inputs are rationals, so need not be representable). omega = 0 or
/// A = 0 is no motion (0), the engine's rule (Engine::wall_offset).
std::pair<number::Rational, number::Rational> certified_wall_offset(const number::Rational& amplitude,
                                                                    const number::Rational& omega,
                                                                    const number::Rational& phase,
                                                                    const number::Rational& t, unsigned bits);

/// No contact on [0, horizon] (nullopt: ever), proved exactly by the band argument: the
/// quadratic part stays above the wall's reach, q(t) > A sqrt(s^2 + c^2) >= A |S(t)|, at
/// its minimum over the range (q > 0 and q^2 > A^2 (s^2 + c^2), rationals). Cheap (no sin);
/// false when it cannot be proved that way (the certified search decides then).
bool wall_band_clear(const physics::WallGap<number::Rational>& g, const std::optional<number::Rational>& horizon);

/// The gap tolerance the floating search is held to (docs/walls.md, "Tolerance"): 64 u
/// (|c0| + |c1| h + |c2| h^2 + A (|s| + |c|) (omega h + 8)) for times up to h, at least
/// twice every error bound the search uses (<= 14 u times the same sum), u = T's unit
/// roundoff.
number::Rational wall_gap_tolerance(const physics::WallGap<number::Rational>& g, const number::Rational& u,
                                    const number::Rational& h);

/// Checks a floating search's answer (contact, or none with searched_to; nullopt =
/// +infinity) for the exact inputs g against certified searches; u is the floating
/// type's unit roundoff, tau = wall_gap_tolerance(g, u, h) for the times h checked, dt a
/// time tolerance (a few ulps of the answer). "" when it holds, else what failed. The
/// properties (docs/walls.md, "What the tests assert"):
/// - never later: from gap(0) >= 0, the gap lifted by tau (c0 + tau) has no certified
///   contact or undecided graze ending before the answer - dt (before searched_to - dt
///   without a contact); from gap(0) < 0 with a slope clearer than 64 u (|c1| + 8 A omega
///   (|s| + |c|)), the same for the gap itself (the exact answer);
/// - never earlier: at a reported contact the certified gap is not above tau; and when
///   gap(0) > tau, the gap lowered by tau (c0 - tau) has a certified contact or undecided
///   graze starting no later than the answer + dt.
/// The certified searches stop at min(answer or searched_to, check_horizon) + dt.
std::string check_wall_search(const physics::WallGap<number::Rational>& g,
                              const std::optional<number::Rational>& contact,
                              const std::optional<number::Rational>& searched_to, const number::Rational& u,
                              const number::Rational& dt, const number::Rational& check_horizon,
                              unsigned bits);

/// The exact inputs of a floating WallGap (every finite binary float is a rational).
template <class T>
physics::WallGap<number::Rational> to_rational_gap(const physics::WallGap<T>& g) {
  using Tr = number::NumberTraits<T>;
  return {Tr::to_rational(g.c0),        Tr::to_rational(g.c1),    Tr::to_rational(g.c2),
          Tr::to_rational(g.amplitude), Tr::to_rational(g.omega), Tr::to_rational(g.sin_phase),
          Tr::to_rational(g.cos_phase)};
}

/// T's precision in bits (u = 2^-bits), for the tolerances.
template <class T>
int floating_bits() {
  if constexpr (std::is_same_v<T, number::Mpfr>) return static_cast<int>(number::mpfr_bits());
  else return number::NumberTraits<T>::digits;
}

/// check_wall_search for a floating search's inputs and answer: u = 2^-bits of T,
/// dt = 8 u answer (+ 2^-1000 u), certified precision max(256, 2 bits + 64).
template <class T>
std::string check_wall_search(const physics::WallGap<T>& g, const physics::WallSearch<T>& r,
                              const number::Rational& check_horizon) {
  using Tr = number::NumberTraits<T>;
  const int bits = floating_bits<T>();
  const number::Rational u =
      number::Rational(1) / number::Rational(boost::multiprecision::pow(boost::multiprecision::mpz_int(2),
                                                                        static_cast<unsigned>(bits)));
  std::optional<number::Rational> contact, searched_to;
  if (r.contact) contact = Tr::to_rational(*r.contact);
  if (Tr::is_finite(r.searched_to)) searched_to = Tr::to_rational(r.searched_to);
  const number::Rational end = contact ? *contact : searched_to ? *searched_to : check_horizon;
  const number::Rational tiny =
      u / number::Rational(boost::multiprecision::pow(boost::multiprecision::mpz_int(2), 1000u));
  const number::Rational dt = 8 * u * end + tiny;
  const unsigned cert_bits = static_cast<unsigned>(bits * 2 + 64 > 256 ? bits * 2 + 64 : 256);
  return check_wall_search(to_rational_gap(g), contact, searched_to, u, dt, check_horizon, cert_bits);
}

}  // namespace kinetri::verify
