// The double first pass of the certified moving-wall search (verify/wall_roots_first_pass,
// verify/double_interval.hpp): its interval operations and sin / cos enclose the exact values
// (GMP rationals, MPFR at 256 bits), and the search with it decides what the MPFI-only
// search decides, on many random and adversarial wall motions: shaken floors as in the seed
// scenes, grazes from 1e-6 down to below double's resolution, contacts at the horizon,
// contacts at now, overlaps receding, exact zeros at now. A bracket it hands on always holds
// the MPFI search's first contact.
#include <gtest/gtest.h>
#include <mpfr.h>

#include <cfenv>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "verify/double_interval.hpp"
#include "verify/wall_roots_certified.hpp"
#include "verify/wall_roots_first_pass.hpp"

namespace kinetri::verify {
namespace {

using dint::DI;
using number::Rational;
using Kind = CertifiedWallContact::Kind;

Rational rat(double x) { return Rational(x); }
bool contains(const DI& x, const Rational& q) { return rat(x.lo) <= q && q <= rat(x.hi); }

TEST(DoubleInterval, OperationsEncloseTheExactRationalResults) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> mant(-1, 1);
  std::uniform_int_distribution<int> expo(-60, 60);
  const auto draw = [&] { return std::ldexp(mant(rng), expo(rng)); };
  int tight = 0;
  for (int i = 0; i < 20000; ++i) {
    double a = draw(), b = draw(), c = draw();
    if (i % 7 == 0) b = -a;  // exact cancellation
    if (i % 11 == 0) a = 0;
    const DI x{std::min(a, c), std::max(a, c)}, y = dint::point(b);
    const Rational qa = rat(a), qb = rat(b), qc = rat(c);
    ASSERT_TRUE(contains(dint::point(a) + y, qa + qb)) << a << " + " << b;
    ASSERT_TRUE(contains(dint::point(a) - y, qa - qb)) << a << " - " << b;
    ASSERT_TRUE(contains(dint::point(a) * y, qa * qb)) << a << " * " << b;
    if (b != 0) {
      ASSERT_TRUE(contains(dint::point(a) / y, qa / qb)) << a << " / " << b;
    }
    ASSERT_TRUE(contains(dint::sqr(x), qa * qa) && contains(dint::sqr(x), qc * qc));
    // an interval product holds every product of members (the ends', here)
    const DI p = x * y;
    ASSERT_TRUE(contains(p, qa * qb) && contains(p, qc * qb));
    const DI s = dint::sqrt(dint::point(std::fabs(a)));
    ASSERT_TRUE(rat(s.lo) * rat(s.lo) <= boost::multiprecision::abs(qa) &&
                boost::multiprecision::abs(qa) <= rat(s.hi) * rat(s.hi));
    // Rational -> enclosure (mpq_get_d truncates)
    const Rational q = qa / (qb == 0 ? Rational(3) : qb) + qc / 7;
    ASSERT_TRUE(contains(dint::enclose(q.backend().data()), q));
    tight += dint::up(dint::up(a * b)) >= (dint::point(a) * y).hi;  // one ulp outward, no more
  }
  EXPECT_EQ(tight, 20000);
  // Non-finite results become the whole line (a sign is then never decided).
  const DI big{1e308, 1e308};
  const DI inf_minus = (big * big) - (big * big);
  EXPECT_EQ(dint::sign(inf_minus), 0);
  EXPECT_EQ(dint::sign(DI{0, 0} * (big * big)), 0);
}

TEST(DoubleInterval, PiAndTheTaylorSinCosEncloseMpfrs) {
  mpfr_t pi, x, s, c, lo, hi;
  mpfr_inits2(256, pi, x, s, c, lo, hi, static_cast<mpfr_ptr>(nullptr));
  mpfr_const_pi(pi, MPFR_RNDN);
  const DI p = dint::pi();
  EXPECT_LT(mpfr_cmp_d(pi, p.hi), 0);
  EXPECT_GT(mpfr_cmp_d(pi, p.lo), 0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  int decided = 0;
  for (int i = 0; i < 40000; ++i) {
    double t;
    if (i % 4 == 0) t = u(rng) * 10;
    else if (i % 4 == 1) t = std::ldexp(u(rng), static_cast<int>(rng() % 40) - 20);
    else if (i % 4 == 2) t = std::nearbyint(u(rng) * 2000) * (dint::kPiLo / 2) + std::ldexp(u(rng), -40);
    else t = u(rng) * 1e6;
    // an argument interval a few ulps wide, as w * t is
    const DI arg = DI{dint::down(t), dint::up(dint::up(t))};
    const dint::SinCos sc = dint::sin_cos(arg);
    for (double e : {arg.lo, t, arg.hi}) {
      mpfr_set_d(x, e, MPFR_RNDN);
      mpfr_sin_cos(s, c, x, MPFR_RNDN);
      ASSERT_LE(mpfr_cmp_d(s, sc.sn.hi), 0) << "sin " << e;
      ASSERT_GE(mpfr_cmp_d(s, sc.sn.lo), 0) << "sin " << e;
      ASSERT_LE(mpfr_cmp_d(c, sc.cs.hi), 0) << "cos " << e;
      ASSERT_GE(mpfr_cmp_d(c, sc.cs.lo), 0) << "cos " << e;
    }
    // useful, not just rigorous: a few ulps of the argument wide (absolute)
    const double w = std::max(sc.sn.hi - sc.sn.lo, sc.cs.hi - sc.cs.lo) / (1e-16 * (1 + std::fabs(t)));
    worst = std::max(worst, w);
    decided += w < 64;
  }
  std::printf("sin/cos enclosure width: at most %.1f x 1e-16 (1 + |x|)\n", worst);
  EXPECT_EQ(decided, 40000);
  mpfr_clears(pi, x, s, c, lo, hi, static_cast<mpfr_ptr>(nullptr));
  // Wide or huge arguments: [-1, 1], an enclosure still.
  EXPECT_EQ(dint::sin_cos(DI{0, 1}).sn.lo, -1);
  EXPECT_EQ(dint::sin_cos(DI{1e300, 1e300}).cs.hi, 1);
}

/// A gap as the verifier builds it: doubles for the disc and wall (sin and cos of the phase
/// from libm: inputs, like the engine's).
physics::WallGap<Rational> gap(double c0, double c1, double c2, double a, double w, double phase) {
  return {rat(c0), rat(c1), rat(c2), rat(a), rat(w), rat(std::sin(phase)), rat(std::cos(phase))};
}

struct Tally {
  int contact = 0, none = 0, never = 0, undecided = 0, unresolved = 0, differ = 0;
};

std::string describe(const CertifiedWallContact& r) {
  char buf[128];
  const char* k = r.kind == Kind::contact     ? "contact"
                  : r.kind == Kind::undecided ? "undecided"
                  : r.never                   ? "never"
                                              : "none";
  std::snprintf(buf, sizeof buf, "%s [%.17g, %.17g]", k, r.lo.convert_to<double>(),
                r.hi.convert_to<double>());
  return buf;
}

/// "" when answers a and b of two rigorous searches can both be true: a contact in [lo, hi]
/// against "none in [0, hi)" (then the root is at or after that hi), "never" (no contact at
/// all), "undecided" (none in [0, lo)), or another contact (the enclosures meet).
std::string consistent(const CertifiedWallContact& a, const CertifiedWallContact& b) {
  if (a.kind != Kind::contact && b.kind == Kind::contact) return consistent(b, a);
  if (a.kind != Kind::contact) return "";  // none, never and undecided claim no root
  bool ok = true;
  if (b.kind == Kind::contact) ok = a.lo <= b.hi && b.lo <= a.hi;
  else if (b.kind == Kind::undecided) ok = a.hi >= b.lo;
  else ok = !b.never && a.hi >= b.hi;
  return ok ? "" : describe(a) + " against " + describe(b);
}

/// Both searches on g, with and without the first pass: their answers are consistent (above),
/// the same kind unless the horizon or a graze lets two correct answers differ (counted),
/// a contact's enclosure as narrow as before, an unresolved first pass leaves the MPFI
/// search's answer unchanged, and a bracket of the first pass holds the MPFI contact.
void compare(const physics::WallGap<Rational>& g, const std::optional<Rational>& horizon, Tally& tally,
             const char* what, long budget = 50000) {
  const CertifiedWallContact fast = certified_wall_contact(g, horizon, 160, budget);
  const CertifiedWallContact ref = certified_wall_contact_mpfi(g, horizon, 160, budget);
  const WallFirstPass f = wall_first_pass(g, horizon, budget);
  const std::string why = consistent(fast, ref);
  ASSERT_EQ(why, "") << what << " (first pass, then MPFI alone)";
  if (f.kind == WallFirstPass::Kind::unresolved) {
    ++tally.unresolved;
    ASSERT_TRUE(fast.kind == ref.kind && fast.lo == ref.lo && fast.hi == ref.hi && fast.never == ref.never)
        << what << ": " << describe(fast) << " against " << describe(ref);
  }
  if (f.kind == WallFirstPass::Kind::bracket && ref.kind == Kind::contact) {
    ASSERT_TRUE(rat(f.lo) <= ref.hi && ref.lo <= rat(f.hi))
        << what << ": bracket [" << f.lo << ", " << f.hi << "] misses " << describe(ref);
  }
  if (fast.kind != ref.kind) {
    ++tally.differ;
    return;
  }
  if (ref.kind == Kind::contact) {
    ++tally.contact;
    // the same resolution as before: 2^-144 relative
    ASSERT_TRUE(fast.hi - fast.lo <= (ref.hi - ref.lo) * 4 + Rational(1e-40) * fast.hi)
        << what << ": " << describe(fast) << " width " << Rational(fast.hi - fast.lo).convert_to<double>()
        << " against " << describe(ref) << " width " << Rational(ref.hi - ref.lo).convert_to<double>()
        << "; first pass " << static_cast<int>(f.kind) << " [" << f.lo << ", " << f.hi << "] slope [" << f.slope_lo
        << ", " << f.slope_hi << "]";
  } else if (ref.kind == Kind::undecided) {
    ++tally.undecided;
  } else {
    ++(ref.never ? tally.never : tally.none);
  }
}
void print(const char* name, const Tally& t) {
  std::printf("%s: alike %d contacts, %d none, %d never, %d undecided; %d differ (both true); first pass "
              "unresolved %d\n",
              name, t.contact, t.none, t.never, t.undecided, t.differ, t.unresolved);
}

TEST(WallFirstPass, DecidesAsTheMpfiSearchOnShakenFloors) {
  // Discs above a floor shaken as in the seed scenes (A 15 mm, f 7 Hz, gravity), at every
  // phase, height and vertical speed; the horizons the verifier uses (a queued time and a
  // little past it, a claim's time, none).
  std::mt19937_64 rng(1995);
  std::uniform_real_distribution<double> u(0, 1);
  const double w = 2 * 3.14159265358979323846 * 7;
  Tally t;
  for (int i = 0; i < 1500; ++i) {
    const double phase = u(rng) * 20;
    const double c0 = std::pow(10.0, -6 * u(rng)) * (i % 5 == 0 ? 0.5 : 0.05);
    const double c1 = (u(rng) - 0.6) * 3;
    const double c2 = i % 3 == 0 ? 0.0 : -4.905;
    const double a = i % 7 == 0 ? 1e-6 : 0.015;
    std::optional<Rational> h;
    if (i % 4 != 3) h = rat(std::pow(10.0, -3 * u(rng)) * 0.5);
    compare(gap(c0, c1, c2, a, w, phase), h, t, "shaken floor");
    if (HasFatalFailure()) return;
  }
  print("shaken floors", t);
  EXPECT_EQ(t.differ, 0);  // no graze, no horizon at a root: the same decisions
  EXPECT_GT(t.contact, 300);
  EXPECT_GT(t.none + t.never, 300);
}

TEST(WallFirstPass, DecidesAsTheMpfiSearchOnGrazesAndRootsAtTheEnds) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  Tally t;
  // Convex grazes: q(t) = c2 (t - t0)^2 + m with the wall at rest-ish (tiny A), the depth m
  // from -1e-6 to +1e-6 down to 1e-20, beyond double's resolution of the gap.
  for (int i = 0; i < 400; ++i) {
    const double t0 = 0.05 + 0.1 * u(rng), c2 = 1 + u(rng);
    const double m = (i % 2 ? 1 : -1) * std::pow(10.0, -6 - 14 * u(rng));
    const double a = 1e-9, w = 30 + 10 * u(rng), phase = u(rng) * 6;
    const double c0 = c2 * t0 * t0 + m + a * std::sin(phase), c1 = -2 * c2 * t0;
    compare(gap(c0, c1, c2, a, w, phase), rat(1), t, "convex graze");
    if (HasFatalFailure()) return;
  }
  // Wavy grazes: a disc at rest (q = c0) against a wall reaching A: c0 = A (1 -+ eps).
  for (int i = 0; i < 400; ++i) {
    const double a = 0.01 * (0.5 + u(rng)), w = 10 + 50 * u(rng), phase = u(rng) * 6;
    const double eps = (i % 2 ? 1 : -1) * std::pow(10.0, -3 - 14 * u(rng));
    compare(gap(a * (1 + eps), 0, 0, a, w, phase), rat(2 * 3.14159265358979 / w * 1.5), t, "wavy graze");
    if (HasFatalFailure()) return;
  }
  // The horizon at (or within a few ulps of) the first contact: find it with MPFI, put the
  // horizon at its ends and next to them.
  for (int i = 0; i < 200; ++i) {
    const physics::WallGap<Rational> g =
        gap(0.01 + 0.05 * u(rng), -1 - u(rng), -4.905, 0.015, 44 + u(rng), u(rng) * 6);
    const CertifiedWallContact ref = certified_wall_contact_mpfi(g, rat(1), 160, 50000);
    ASSERT_EQ(ref.kind, Kind::contact);
    const double r = ref.lo.convert_to<double>();
    for (const Rational& h : {ref.lo, ref.hi, rat(r), rat(dint::up(r)), rat(dint::down(r)),
                              rat(dint::up(dint::up(r)))}) {
      compare(g, h, t, "horizon at the root");
      if (HasFatalFailure()) return;
    }
  }
  // At now: touching (gap 0 exactly) approaching, receding, at rest with higher derivatives;
  // overlaps by round-off, receding and approaching.
  for (int i = 0; i < 300; ++i) {
    const double a = 0.015, w = 44, phase = i % 3 == 0 ? 0.0 : u(rng) * 6;
    const double s = std::sin(phase), c = std::cos(phase);
    const double slope = (i % 2 ? 1 : -1) * (i % 5 == 0 ? 0 : u(rng));
    // c0 = A s exactly in rationals: gap(0) = 0 (c0 as the rational A s, not a double)
    physics::WallGap<Rational> g = gap(0, slope + a * w * c, -4.905 * (i % 4 == 0 ? 0 : 1), a, w, phase);
    g.c0 = rat(a) * rat(s);
    if (i % 3 == 1) g.c0 += rat(1e-17) * (i % 2 ? 1 : -1);  // overlap or gap by round-off
    compare(g, rat(0.5), t, "at now");
    if (HasFatalFailure()) return;
    compare(g, std::nullopt, t, "at now, no horizon");
    if (HasFatalFailure()) return;
  }
  // Exact tangencies, which no precision resolves: phase 0 (sin 0, cos 1, exact) and a disc
  // at rest at the wall's reach, c0 = A: the gap A (1 - sin w t) touches 0 at w t = pi / 2;
  // with phase pi / 2 (sin 1, cos 0) it touches at 0 and again a period later.
  for (int i = 0; i < 40; ++i) {
    const double a = std::ldexp(1.0 + (i % 8) / 8.0, -7 - i % 5), w = 8 + 4 * (i % 10);
    physics::WallGap<Rational> g{rat(a), rat(0), rat(0), rat(a), rat(w), rat(i % 2), rat(1 - i % 2)};
    compare(g, rat(2 * 2 * 3.14159265358979 / w), t, "exact tangency");
    if (HasFatalFailure()) return;
  }
  print("grazes, horizons, now", t);
  EXPECT_GT(t.contact, 200);
  EXPECT_GT(t.undecided, 0);  // the deepest grazes: double gives up, MPFI decides as before
  EXPECT_GT(t.unresolved, t.undecided);  // and some grazes only MPFI resolves
}

TEST(WallBandClear, DoubleFirstLookDecidesAsTheRationals) {
  // wall_band_clear decides in double intervals where they suffice: the same answers as
  // the rational argument (written out here), also at the boundary (q's minimum exactly at
  // the wall's reach, the vertex exactly at the horizon or at 0).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  int clear = 0, n = 0;
  for (int i = 0; i < 20000; ++i) {
    const double a = 0.015 * (1 + u(rng)), s = u(rng), c = u(rng);
    double c2 = i % 3 == 0 ? 0 : 4.905 * u(rng), c1 = u(rng) * 2, c0 = 0.03 * (1 + u(rng));
    std::optional<Rational> h;
    if (i % 4) h = rat(0.2 * (1 + u(rng)));
    physics::WallGap<Rational> g{rat(c0), rat(c1), rat(c2), rat(a), rat(44), rat(s), rat(c)};
    if (i % 5 == 0 && c2 != 0 && h) *h = -g.c1 / (2 * g.c2);  // the vertex at the horizon
    if (i % 7 == 0) {  // the band's edge: q's minimum (c0 at t = 0 when rising) at the reach
      g.c1 = boost::multiprecision::abs(g.c1);
      g.c2 = boost::multiprecision::abs(g.c2);
      g.sin_phase = rat(0);
      g.cos_phase = rat(1);
      g.c0 = g.amplitude;
    }
    const auto q = [&](const Rational& t) { return (g.c2 * t + g.c1) * t + g.c0; };
    bool expect;
    Rational qmin = g.c0;
    if (!h && (g.c2 < 0 || (g.c2 == 0 && g.c1 < 0))) {
      expect = false;
    } else {
      if (h && q(*h) < qmin) qmin = q(*h);
      if (g.c2 > 0) {
        const Rational v = -g.c1 / (2 * g.c2);
        if (v > 0 && (!h || v < *h) && q(v) < qmin) qmin = q(v);
      }
      expect = qmin > 0 && qmin * qmin > g.amplitude * g.amplitude *
                                             (g.sin_phase * g.sin_phase + g.cos_phase * g.cos_phase);
    }
    ASSERT_EQ(wall_band_clear(g, h), expect) << i;
    clear += expect;
    ++n;
  }
  std::printf("band clear: %d of %d\n", clear, n);
  EXPECT_GT(clear, n / 10);
  EXPECT_LT(clear, n - n / 10);
}

TEST(WallFirstPass, BracketHoldsTheContactAndCostsFewMpfiSteps) {
  const physics::WallGap<Rational> g = gap(0.03, -0.5, -4.905, 0.015, 44, 1.0);
  const WallFirstPass f = wall_first_pass(g, rat(1), 50000);
  ASSERT_EQ(f.kind, WallFirstPass::Kind::bracket);
  const CertifiedWallContact ref = certified_wall_contact_mpfi(g, rat(1), 160, 50000);
  const CertifiedWallContact fast = certified_wall_contact(g, rat(1), 160, 50000);
  ASSERT_EQ(ref.kind, Kind::contact);
  ASSERT_EQ(fast.kind, Kind::contact);
  EXPECT_TRUE(rat(f.lo) <= ref.lo && ref.hi <= rat(f.hi));
  EXPECT_LT(f.hi - f.lo, 1e-13 * f.hi);  // narrowed in double to a few hundred ulps
  EXPECT_TRUE(fast.lo <= ref.hi && ref.lo <= fast.hi);
  std::printf("pieces: first pass %ld (MPFI steps after it %ld), MPFI alone %ld\n", f.pieces,
              fast.pieces - f.pieces, ref.pieces);
  // The pass relies on rounding to nearest; under another mode it gives way to MPFI.
  std::fesetround(FE_UPWARD);
  const WallFirstPass up = wall_first_pass(g, rat(1), 50000);
  std::fesetround(FE_TONEAREST);
  EXPECT_EQ(up.kind, WallFirstPass::Kind::unresolved);
}

}  // namespace
}  // namespace kinetri::verify
