// Certified root decisions in double arithmetic for polynomials known up to an error bound
// per coefficient (the engine's certificates: computed from doubles by a fixed formula, so
// a forward error bound exists). Every answer is either certain for the exact polynomial
// or `uncertain`, and the caller then decides exactly (sturm.hpp). The proofs are in
// docs/certified.md; in short:
//  * a value at a double x is certain when |value| exceeds the Horner rounding bound plus
//    the coefficient errors times |x|^k;
//  * positivity on [a, b] or [a, inf) comes from the Bernstein coefficients of the Moebius
//    transform (1 - s)^n p(a + X s / (1 - s)), s in [0, 1] (half of [0, 1] for [a, a + X]),
//    all certainly positive, with de Casteljau halving where they are not (depth-limited);
//  * a root enclosure (lo, hi): p(lo) and p(hi) of certain opposite signs, plus positivity
//    before lo (for degree <= 2 three signs suffice: a quadratic has no room for two more
//    roots before lo).
// Double only: the constants are binary64's.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include "kinetri/number/sign.hpp"

namespace kinetri::polynomial::certified {

inline constexpr double kUnit = 0x1p-53;      // u
inline constexpr double kUp = 1 + 0x1p-40;    // a computed sum of nonnegative terms times kUp bounds the exact sum
inline constexpr double kTiny = 0x1p-960;     // absolute slack for underflow; signs below it are not certified

/// std::ilogb(x) for x != 0 read from the bits (no libm call; infinities and NaN go to
/// std::ilogb): a normal x has its unbiased exponent, a subnormal x = m 2^-1074 has
/// floor(log2 m) - 1074.
inline int ilogb_of(double x) {
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x) & 0x7fffffffffffffffULL;
  const int biased = static_cast<int>(bits >> 52);
  if (biased == 0x7ff) return std::ilogb(x);
  if (biased != 0) return biased - 1023;
  return (63 - std::countl_zero(bits)) - 1074;
}

/// std::ldexp(1.0, e) for |e| <= 1022, built from its bits.
inline double power_of_two(int e) { return std::bit_cast<double>(static_cast<std::uint64_t>(1023 + e) << 52); }

/// A polynomial of degree <= n in t: the exact coefficient k lies in [c[k] - e[k], c[k] + e[k]].
/// Coefficients above n are exactly zero.
struct Ball {
  double c[5] = {0, 0, 0, 0, 0};
  double e[5] = {0, 0, 0, 0, 0};
  int n = 0;
};

/// The exact value at x lies in [v - err, v + err].
struct Value {
  double v, err;
};

Value evaluate(const Ball& p, double x);
/// The exact sign at x when the filter can tell it, else Sign::zero (uncertain).
Sign sign_at(const Ball& p, double x);
/// Lowers n past exactly known zero coefficients and scales by a power of two so that the
/// largest |c| is in [0.5, 1) (same roots; no intermediate overflows for |t| <= 1).
Ball normalized(const Ball& p);
Ball negated(const Ball& p);
Ball derivative(const Ball& p);
/// p(a + t) as a polynomial in t.
Ball shift(const Ball& p, double a);

/// The exact polynomial is > 0 on [a, b] (0 <= a < b finite); false when not shown.
bool positive_on(const Ball& p, double a, double b);
/// The exact polynomial is > 0 on [a, +infinity); false when not shown.
bool positive_from(const Ball& p, double a);

enum class Outcome : std::uint8_t { none, root, uncertain };
/// A certified answer: no failure, or the failure time in the open interval (lo, hi)
/// (lo == hi == 0: fails at 0 exactly), or uncertain.
struct Failure {
  Outcome outcome = Outcome::uncertain;
  double lo = 0, hi = 0;
};

/// An enclosure (lo, hi) of the crossing near the estimate r: the exact polynomial has
/// sign `before` at lo and the opposite sign at hi (false when not shown).
bool enclose_crossing(const Ball& p, double r, Sign before, double& lo, double& hi);

/// A time t >= 0 with the exact polynomial > 0 on [0, t] (the bound of
/// kinetic::no_root_before, applied to a lower polynomial of the exact one: c0 - e0, and
/// each coefficient at its most negative); 0 when p(0) > 0 is not certain, +infinity when
/// no coefficient can be negative.
double positive_until(const Ball& p);

/// For p < 0 at 0 (certain, or known: `negative_at_zero`) that turns positive within
/// rounding of 0, as a just-flipped certificate does: a time t > 0 such that p turns
/// positive exactly once before t and stays positive up to t, so its failure after
/// turning valid is later than t; `turned` receives a time after the turn. 0 when not
/// shown.
double positive_after_turn_until(const Ball& p, bool negative_at_zero, double& turned);

/// polynomial::first_failure from 0, certified. Uncertain unless p(0) > 0 is certain.
Failure first_failure(const Ball& p);
/// polynomial::failure_after_turning_valid, certified. Uncertain unless p(0) < 0 is certain
/// or known to the caller (`negative_at_zero`: an edge just created by a flip whose old
/// certificate was proven positive at the flip time). The turn to positive may be within
/// rounding of 0 (it is, after a flip): it is then enclosed in (0, b1) by p(b1) > 0 and p
/// increasing on [0, b1].
Failure failure_after_turning_valid(const Ball& p, bool negative_at_zero = false);

}  // namespace kinetri::polynomial::certified
