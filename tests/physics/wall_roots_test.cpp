// first_wall_contact on designed cases, in every floating T, against the certified MPFI
// reference (verify/wall_roots_certified): typical scenes (a disc falling onto a shaking
// floor, resting on it, flying sideways between shaking walls), grazes within 1e-12,
// roots at now, double roots of the quadratic, huge omega, tiny amplitude, the static
// reduction (bit for bit), horizons and resumption, bad input. Every answer also passes
// verify::check_wall_search (never later than the certified first contact of the gap
// lifted by the documented tolerance, never earlier than where the gap lowered by it
// closes, docs/walls.md).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "kinetri/physics/wall_roots.hpp"
#include "verify/wall_roots_certified.hpp"

namespace kinetri::physics {
namespace {

using number::Float128;
using number::Mpfr;
using number::Rational;

constexpr double kPi = 3.14159265358979323846;
constexpr double kG2 = 4.905;  // g / 2

template <class T>
class WallRootsTyped : public ::testing::Test {
 protected:
  void SetUp() override { number::set_mpfr_bits(256); }
};
using FloatTypes = ::testing::Types<double, long double, Float128, Mpfr>;
TYPED_TEST_SUITE(WallRootsTyped, FloatTypes);

template <class T>
T inf() {
  return std::numeric_limits<T>::infinity();
}

/// A gap from double parameters; the phase's sine and cosine computed in T, as the engine does.
template <class T>
WallGap<T> make_gap(double c0, double c1, double c2, double amplitude, double omega, double phase) {
  using Tr = number::NumberTraits<T>;
  const T p(phase);
  return {T(c0), T(c1), T(c2), T(amplitude), T(omega), Tr::sin(p), Tr::cos(p)};
}

template <class T>
double as_double(const T& x) {
  return number::to_double(x);
}

/// The search with the certified check; returns the answer.
template <class T>
WallSearch<T> search_checked(const WallGap<T>& g, const T& horizon, double check_horizon = 10.0) {
  const WallSearch<T> r = first_wall_contact(g, horizon);
  const std::string why = verify::check_wall_search(g, r, Rational(check_horizon));
  EXPECT_EQ(why, "") << number::NumberTraits<T>::name();
  if (r.contact) {
    EXPECT_TRUE(*r.contact == r.searched_to);
  }
  return r;
}

/// The midpoint of the certified first contact, which must exist and be decided.
template <class T>
double certified_contact(const WallGap<T>& g, double horizon = 10.0) {
  const verify::CertifiedWallContact c =
      verify::certified_wall_contact(verify::to_rational_gap(g), Rational(horizon), 320);
  EXPECT_EQ(c.kind, verify::CertifiedWallContact::Kind::contact);
  return Rational((c.lo + c.hi) / 2).convert_to<double>();
}

// --- the three typical scenes (tests/bench/bench_walls.cpp times them) ---

TYPED_TEST(WallRootsTyped, FallingDiscAboveShakingFloor) {
  using T = TypeParam;
  // 10 cm above a floor shaken at 50 Hz with 1 mm amplitude.
  const WallGap<T> g = make_gap<T>(0.1, 0.0, -kG2, 1e-3, 2 * kPi * 50, 0.3);
  const WallSearch<T> r = search_checked(g, inf<T>());
  ASSERT_TRUE(r.contact);
  const double want = certified_contact(g);
  EXPECT_NEAR(as_double(*r.contact), want, 1e-13);
  EXPECT_LE(as_double(*r.contact), want);
}

TYPED_TEST(WallRootsTyped, RestingDiscOnShakingFloor) {
  using T = TypeParam;
  // Just after an impact: touching (gap 0 up to rounding), receding at 5 cm/s relative
  // to the floor, which accelerates at 10 g: the floor catches the disc within a period.
  const double a = 1e-3, w = 2 * kPi * 50, phase = 1.1;
  const WallGap<T> g = make_gap<T>(a * std::sin(phase), a * w * std::cos(phase) + 0.05, -kG2, a, w, phase);
  const WallSearch<T> r = search_checked(g, inf<T>());
  ASSERT_TRUE(r.contact);
  EXPECT_GT(as_double(*r.contact), 0.0);
  EXPECT_LT(as_double(*r.contact), 0.05);
  EXPECT_NEAR(as_double(*r.contact), certified_contact(g), 1e-13);
}

TYPED_TEST(WallRootsTyped, DiscFlyingSidewaysBetweenShakingWalls) {
  using T = TypeParam;
  // Side walls shaken at 30 Hz, 2 mm; the disc 5 cm from the right wall, moving toward
  // it at 0.3 m/s (no gravity along the wall's normal), and 5 cm from the left one,
  // moving away: the left wall never reaches it.
  const double a = 2e-3, w = 2 * kPi * 30;
  const WallGap<T> right = make_gap<T>(0.05, -0.3, 0.0, a, w, 0.7);
  const WallSearch<T> r = search_checked(right, inf<T>());
  ASSERT_TRUE(r.contact);
  EXPECT_NEAR(as_double(*r.contact), certified_contact(right), 1e-13);
  const WallGap<T> left = make_gap<T>(0.05, 0.3, 0.0, a, w, 0.7 + kPi);
  const WallSearch<T> l = search_checked(left, inf<T>());
  EXPECT_FALSE(l.contact);
  EXPECT_EQ(as_double(l.searched_to), std::numeric_limits<double>::infinity());
}

TYPED_TEST(WallRootsTyped, CeilingMissedAndParallelFlight) {
  using T = TypeParam;
  // Thrown up toward a shaking ceiling, the apex 5 cm below it: never.
  const WallSearch<T> up = search_checked(make_gap<T>(0.1, -1.0, kG2, 1e-3, 300.0, 0.2), inf<T>());
  EXPECT_FALSE(up.contact);
  EXPECT_EQ(as_double(up.searched_to), std::numeric_limits<double>::infinity());
  // Parallel to a wall, inside its reach: the wall hits the disc within a period.
  const WallGap<T> inside = make_gap<T>(5e-4, 0.0, 0.0, 1e-3, 300.0, 0.2);
  const WallSearch<T> in = search_checked(inside, inf<T>());
  ASSERT_TRUE(in.contact);
  EXPECT_LT(as_double(*in.contact), 2 * kPi / 300.0);
  // Parallel, out of reach: never (a single closed-form check).
  WallSearchStats stats;
  const WallSearch<T> out =
      first_wall_contact(make_gap<T>(2e-3, 0.0, 0.0, 1e-3, 300.0, 0.2), inf<T>(), stats);
  EXPECT_FALSE(out.contact);
  EXPECT_EQ(stats.evaluations, 1);
}

TYPED_TEST(WallRootsTyped, PeriodicityProofNeedsAWholePeriod) {
  using T = TypeParam;
  // Parallel to the wall inside its reach, the wall moving away for the first half
  // period: the gap stays open for half a period and closes in the second half. "Never"
  // may be concluded only after a whole period with the gap open.
  const double a = 1e-3, w = 300.0;
  const WallGap<T> g = make_gap<T>(0.5 * a, 0.0, 0.0, a, w, kPi + 0.1);
  const WallSearch<T> r = search_checked(g, inf<T>());
  ASSERT_TRUE(r.contact);
  EXPECT_GT(as_double(*r.contact), (kPi - 0.1) / w);
  EXPECT_LT(as_double(*r.contact), 2 * kPi / w);
  // Slightly receding instead (c1 > 0, sign q non-decreasing): the same first contact.
  const WallSearch<T> rr = search_checked(make_gap<T>(0.5 * a, 1e-4, 0.0, a, w, kPi + 0.1), inf<T>());
  ASSERT_TRUE(rr.contact);
  EXPECT_LT(as_double(*rr.contact), 2 * kPi / w);
  // Out of reach after a whole period (0.2 mm short of the wall's peak): never.
  const WallSearch<T> out = search_checked(make_gap<T>(1.2 * a, 0.0, 0.0, a, w, kPi + 0.1), inf<T>());
  EXPECT_FALSE(out.contact);
}

TYPED_TEST(WallRootsTyped, ErrorBoundsContainTheExactValues) {
  using T = TypeParam;
  using Tr = number::NumberTraits<T>;
  // The rounding argument itself: at random times, up to omega t = 1e12 (where the
  // rounding of omega t dominates), the computed gap and derivatives are within their
  // bounds of the certified exact values. Half the cases have a constant quadratic, so
  // that the sinusoid's error terms are the ones tested.
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 200; ++i) {
    const double w = std::pow(10.0, 4 * u(rng)), phase = 2 * kPi * u(rng);
    const bool flat = i % 2 == 0;
    const WallGap<T> g = make_gap<T>(u(rng) - 0.5, flat ? 0.0 : 2 * u(rng) - 1, flat ? 0.0 : 10 * u(rng) - 5,
                                     flat ? u(rng) : 1e-3 * u(rng), w, phase);
    const detail::WallModel<T> m(g);
    const T t(std::pow(10.0, 12 * u(rng) - 4) / w);
    const detail::WallPoint<T> p = detail::evaluate(m, t);
    const auto exact = verify::to_rational_gap(g);
    const Rational rt = Tr::to_rational(t);
    const auto inside = [&](const T& v, const T& e, int order) {
      const auto [lo, hi] = verify::certified_gap(exact, rt, 400, order);
      return Tr::to_rational(T(v - e)) <= lo && hi <= Tr::to_rational(T(v + e));
    };
    EXPECT_TRUE(inside(p.g, p.eg, 0)) << i;
    EXPECT_TRUE(inside(p.d1, p.e1, 1)) << i;
    for (int k = 2; k <= 4; ++k) {
      T v, e;
      detail::higher_derivative(m, p, k, v, e);
      EXPECT_TRUE(inside(v, e, k)) << i << " order " << k;
    }
  }
}

// --- grazes ---

/// A gap with a local minimum of value eps at t0: c1 and c0 chosen, in T, so that
/// gap'(t0) = 0 and gap(t0) = eps (the rounding of the construction moves the minimum by
/// a few ulps of c0, far below eps).
template <class T>
WallGap<T> graze(double c2, double a, double w, double phase, double t0, double eps) {
  using Tr = number::NumberTraits<T>;
  WallGap<T> g = make_gap<T>(0, 0, c2, a, w, phase);
  const T x = g.omega * T(t0), tt(t0);
  const T sn = Tr::sin(x) * g.cos_phase + Tr::cos(x) * g.sin_phase;
  const T cs = Tr::cos(x) * g.cos_phase - Tr::sin(x) * g.sin_phase;
  g.c1 = g.amplitude * g.omega * cs - T(2) * g.c2 * tt;
  g.c0 = T(eps) + g.amplitude * sn - g.c1 * tt - g.c2 * tt * tt;
  return g;
}

TYPED_TEST(WallRootsTyped, ConvexGrazeWithin1em12) {
  using T = TypeParam;
  // The ceiling: gap'' = 2 c2 + A w^2 sin > 0 everywhere (A w^2 = 3.9 < g), so the only
  // minimum is at t0: 1e-12 above zero is no contact at all, 1e-12 below is one at ~t0.
  const double t0 = 0.05;
  for (const double eps : {1e-12, -1e-12}) {
    const WallGap<T> g = graze<T>(kG2, 1e-3, 2 * kPi * 10, 0.4, t0, eps);
    const WallSearch<T> r = search_checked(g, inf<T>());
    if (eps > 0) {
      EXPECT_FALSE(r.contact) << eps;
      EXPECT_EQ(as_double(r.searched_to), std::numeric_limits<double>::infinity());
    } else {
      ASSERT_TRUE(r.contact) << eps;
      // Roots at t0 -+ sqrt(2 eps / gap''(t0)) ~ t0 -+ 5e-7.
      EXPECT_NEAR(as_double(*r.contact), t0, 1e-6);
      EXPECT_LT(as_double(*r.contact), t0);
    }
  }
}

TYPED_TEST(WallRootsTyped, WavyGrazeWithin1em12) {
  using T = TypeParam;
  // A floor shaken at 10 g under a disc at the top of its flight: the first local minimum
  // of the gap, at t0 (the wall's peak), misses by 1e-12 and the next one hits; or it
  // hits by 1e-12.
  const double w = 2 * kPi * 50, t0 = 0.004, phase = kPi / 2 - w * t0;
  for (const double eps : {1e-12, -1e-12}) {
    const WallGap<T> g = graze<T>(-kG2, 1e-3, w, phase, t0, eps);
    const WallSearch<T> r = search_checked(g, inf<T>());
    ASSERT_TRUE(r.contact);
    if (eps > 0) {
      EXPECT_GT(as_double(*r.contact), t0 + 1e-3) << "stopped at the graze";
    } else {
      EXPECT_NEAR(as_double(*r.contact), t0, 1e-6);
    }
  }
}

TEST(WallRoots, GrazeWithin1em25InFloat128AndMpfr) {
  // Below double's resolution, resolved by the wider types (built in each type).
  number::set_mpfr_bits(256);
  for (const double eps : {1e-25, -1e-25}) {
    const auto f = search_checked(graze<Float128>(kG2, 1e-3, 2 * kPi * 10, 0.4, 0.05, eps), inf<Float128>());
    const auto m = search_checked(graze<Mpfr>(kG2, 1e-3, 2 * kPi * 10, 0.4, 0.05, eps), inf<Mpfr>());
    EXPECT_EQ(f.contact.has_value(), eps < 0);
    EXPECT_EQ(m.contact.has_value(), eps < 0);
  }
}

// --- roots at now ---

TYPED_TEST(WallRootsTyped, TouchingAtNowWithinRounding) {
  using T = TypeParam;
  const double a = 1e-3, w = 2 * kPi * 40, phase = 0.9;
  for (const double v : {-0.2, 0.2}) {
    // gap(0) = c0 - A sin(phase) = 0 up to T's rounding; gap'(0) = v.
    WallGap<T> g = make_gap<T>(0, v, -kG2, a, w, phase);
    g.c0 = g.amplitude * g.sin_phase;
    g.c1 = g.amplitude * g.omega * g.cos_phase + T(v);
    const WallSearch<T> r = search_checked(g, inf<T>());
    ASSERT_TRUE(r.contact);
    if (v < 0) {
      EXPECT_EQ(as_double(*r.contact), 0.0);
    } else {
      EXPECT_GT(as_double(*r.contact), 1e-3);
    }
  }
}

TYPED_TEST(WallRootsTyped, ExactZeroAtNowDecidedByHigherDerivatives) {
  using T = TypeParam;
  // A = 2^-10, omega = 64, s = 1/2, c = +-fl(sqrt(3)/2): c0 = A s and c1 = A omega c are
  // exact, so gap(0) = gap'(0) = 0 exactly; gap''(0) = 2 c2 + A omega^2 s = 2 c2 + 2.
  const double a = std::ldexp(1.0, -10), w = 64, s = 0.5, cr = std::sqrt(0.75);
  struct Case {
    double c2, c;
    bool now;
  };
  // gap'' < 0: closing now. gap'' > 0: rising. gap'' = 0: gap''' = A w^3 c decides.
  for (const Case k :
       {Case{-1.5, cr, true}, Case{-0.5, cr, false}, Case{-1.0, -cr, true}, Case{-1.0, cr, false}}) {
    const WallGap<T> g{T(a * s), T(a * w * k.c), T(k.c2), T(a), T(w), T(s), T(k.c)};
    const WallSearch<T> r = search_checked(g, inf<T>());
    const verify::CertifiedWallContact c =
        verify::certified_wall_contact(verify::to_rational_gap(g), Rational(10), 256);
    ASSERT_TRUE(r.contact) << k.c2;
    ASSERT_EQ(c.kind, verify::CertifiedWallContact::Kind::contact);
    EXPECT_EQ(as_double(*r.contact) == 0.0, k.now) << k.c2 << " " << k.c;
    EXPECT_EQ(c.hi == 0, k.now) << k.c2 << " " << k.c;
    if (!k.now) {
      EXPECT_NEAR(as_double(*r.contact), Rational((c.lo + c.hi) / 2).convert_to<double>(), 1e-12);
    }
  }
}

TYPED_TEST(WallRootsTyped, OverlapRecedingWaitsForTheGapToReopen) {
  using T = TypeParam;
  // 0.1 mm inside the floor (an overlap the engine would not create, but must survive),
  // leaving at 0.5 m/s: the next contact is after the disc's flight, not now.
  const WallGap<T> g = make_gap<T>(-1e-4, 0.5, -kG2, 1e-3, 2 * kPi * 50, 0.3);
  const WallSearch<T> r = search_checked(g, inf<T>());
  ASSERT_TRUE(r.contact);
  EXPECT_GT(as_double(*r.contact), 0.05);
  EXPECT_NEAR(as_double(*r.contact), certified_contact(g), 1e-13);
}

// --- the quadratic's double roots, extreme omega and amplitude ---

TYPED_TEST(WallRootsTyped, DoubleRootOfTheQuadratic) {
  using T = TypeParam;
  // (t - 1/2)^2 / 10: a touch at 1/2. Static: no contact. A tiny wall motion turns it
  // into a crossing or a miss, which the search must tell apart.
  const WallGap<T> touch = make_gap<T>(0.025, -0.1, 0.1, 0.0, 100.0, 0.0);
  const WallSearch<T> s = search_checked(touch, inf<T>());
  EXPECT_FALSE(s.contact);
  for (const double phase : {0.0, 1.0, 2.0, 3.0, 4.0, 5.0}) {
    const WallGap<T> g = make_gap<T>(0.025, -0.1, 0.1, 1e-12, 100.0, phase);
    const WallSearch<T> r = search_checked(g, inf<T>());
    // The quadratic is below 1e-12 only within 3.2e-6 of 1/2, where the wall's
    // displacement toward the disc is 1e-12 sin(50 + phase): a crossing iff that is > 0
    // (its values here are 0.38 .. 0.98 or -0.26 .. -1).
    EXPECT_EQ(r.contact.has_value(), std::sin(50 + phase) > 0) << phase;
    if (r.contact) {
      EXPECT_NEAR(as_double(*r.contact), 0.5, 1e-5) << phase;
    }
  }
}

TYPED_TEST(WallRootsTyped, HugeOmega) {
  using T = TypeParam;
  for (const double w : {1e5, 1e7}) {
    WallSearchStats stats;
    const WallGap<T> g = make_gap<T>(0.1, 0.0, -kG2, 1e-6, w, 0.3);
    const WallSearch<T> r = first_wall_contact(g, inf<T>(), stats);
    EXPECT_EQ(verify::check_wall_search(g, r, Rational(1)), "") << w;
    ASSERT_TRUE(r.contact);
    // The quadratic reaches the wall's reach at 0.14276; the wall hits within a period.
    EXPECT_NEAR(as_double(*r.contact), 0.142784, 1e-4);
    EXPECT_LT(stats.steps, 100) << w;
  }
}

TYPED_TEST(WallRootsTyped, TinyAmplitude) {
  using T = TypeParam;
  // A = 1e-15 c0: the contact moves by at most A / |gap'| ~ 1e-16 from the static one.
  const WallGap<T> g = make_gap<T>(0.1, -0.2, -kG2, 1e-16, 300.0, 0.3);
  const WallSearch<T> r = search_checked(g, inf<T>());
  const std::optional<T> s = kinetic::wall_contact_time(T(0.1), T(-0.2), T(-kG2));
  ASSERT_TRUE(r.contact && s);
  EXPECT_NEAR(as_double(*r.contact), as_double(*s), 1e-14);
}

// --- the static reduction ---

TYPED_TEST(WallRootsTyped, StaticWallIsTheEnginesQuadraticBitForBit) {
  using T = TypeParam;
  std::mt19937_64 rng(20240531);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 300; ++i) {
    const T c0(i % 7 == 0 ? 0.0 : u(rng)), c1(u(rng)), c2(i % 5 == 0 ? 0.0 : u(rng));
    const T a(std::abs(u(rng))), w(10 * std::abs(u(rng))), s(u(rng)), c(u(rng));
    const std::optional<T> want = kinetic::wall_contact_time(c0, c1, c2);
    for (const WallGap<T>& g :
         {WallGap<T>{c0, c1, c2, T(0), w, s, c}, WallGap<T>{c0, c1, c2, a, w, T(0), T(0)}}) {
      const WallSearch<T> r = first_wall_contact(g, inf<T>());
      ASSERT_EQ(r.contact.has_value(), want.has_value());
      if (want) {
        EXPECT_TRUE(*r.contact == *want && r.searched_to == *want);
      } else {
        EXPECT_TRUE(r.searched_to == inf<T>());
      }
    }
    // omega = 0: a wall displaced by A s, c0 - A s rounded once.
    const std::optional<T> shifted = kinetic::wall_contact_time(T(c0 - a * s), c1, c2);
    const WallSearch<T> r = first_wall_contact(WallGap<T>{c0, c1, c2, a, T(0), s, c}, inf<T>());
    ASSERT_EQ(r.contact.has_value(), shifted.has_value());
    if (shifted) {
      EXPECT_TRUE(*r.contact == *shifted);
    }
  }
  // An exact touch (double root) of the static quadratic is no contact, as in the engine.
  const WallSearch<T> touch = search_checked(WallGap<T>{T(1), T(-2), T(1), T(0), T(1), T(0), T(1)}, inf<T>());
  EXPECT_FALSE(touch.contact);
}

// --- horizons, resumption, the early-out, bad input ---

/// The gap seen from now + tau (what the engine passes when it searches again at tau).
template <class T>
WallGap<T> shifted(const WallGap<T>& g, const T& tau) {
  using Tr = number::NumberTraits<T>;
  const T x = g.omega * tau;
  const T sn = Tr::sin(x), cs = Tr::cos(x);
  return {T((g.c2 * tau + g.c1) * tau + g.c0), T(T(2) * g.c2 * tau + g.c1), g.c2, g.amplitude, g.omega,
          T(sn * g.cos_phase + cs * g.sin_phase), T(cs * g.cos_phase - sn * g.sin_phase)};
}

TYPED_TEST(WallRootsTyped, FiniteHorizonAndResumption) {
  using T = TypeParam;
  // Inside the wall's reach, approaching slowly: every call proves one step of ~2 ms.
  const WallGap<T> g = make_gap<T>(5e-4, -1e-3, -kG2, 1e-3, 2 * kPi * 50, kPi + 0.3);
  const WallSearch<T> full = first_wall_contact(g, inf<T>());
  ASSERT_TRUE(full.contact);
  // Horizon before the contact: no contact, proven up to at least the horizon.
  T at(0);
  int calls = 0;
  std::optional<T> found;
  WallGap<T> now = g;
  while (!found && calls < 200) {
    ++calls;
    const WallSearch<T> r = search_checked(now, T(5e-4), 1.0);
    if (r.contact) {
      found = T(at + *r.contact);
      break;
    }
    EXPECT_GE(as_double(r.searched_to), 5e-4);
    at = at + r.searched_to;
    now = shifted(g, at);
  }
  ASSERT_TRUE(found);
  EXPECT_GT(calls, 2);
  // Rounding of the shifted inputs moves the answer by ~1e-16 relative.
  EXPECT_NEAR(as_double(*found), as_double(*full.contact), 1e-12);
}

TYPED_TEST(WallRootsTyped, NoContactBeforeIsTheQuadraticsBand) {
  using T = TypeParam;
  const WallGap<T> g = make_gap<T>(0.1, 0.0, -kG2, 1e-3, 2 * kPi * 50, 0.3);
  const T tau = no_wall_contact_before(g);
  // c0 - g t^2 / 2 = A at sqrt((0.1 - 1e-3) / 4.905).
  EXPECT_NEAR(as_double(tau), std::sqrt(0.099 / kG2), 1e-6);
  const verify::CertifiedWallContact c =
      verify::certified_wall_contact(verify::to_rational_gap(g), Rational(1), 256);
  ASSERT_EQ(c.kind, verify::CertifiedWallContact::Kind::contact);
  EXPECT_LT(number::NumberTraits<T>::to_rational(tau), c.lo);
  EXPECT_EQ(as_double(no_wall_contact_before(make_gap<T>(0.1, 0.3, 0.0, 1e-3, 100, 0))),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(as_double(no_wall_contact_before(make_gap<T>(5e-4, 0.3, 0.0, 1e-3, 100, 0))), 0.0);
}

TYPED_TEST(WallRootsTyped, RefusesBadInput) {
  using T = TypeParam;
  const WallGap<T> ok = make_gap<T>(0.1, 0.0, -kG2, 1e-3, 100.0, 0.3);
  WallGap<T> g = ok;
  g.amplitude = T(-1e-3);
  EXPECT_THROW(first_wall_contact(g, inf<T>()), std::invalid_argument);
  g = ok;
  g.omega = T(-1);
  EXPECT_THROW(first_wall_contact(g, inf<T>()), std::invalid_argument);
  g = ok;
  g.c1 = std::numeric_limits<T>::quiet_NaN();
  EXPECT_THROW(first_wall_contact(g, inf<T>()), std::invalid_argument);
  EXPECT_THROW(first_wall_contact(ok, T(-1)), std::invalid_argument);
}

TEST(WallRootsCertified, CostPerCall) {
  // Printed, not asserted: the certified search on the three typical scenes at 256 bits.
  const std::vector<WallGap<double>> scenes = {
      make_gap<double>(0.1, 0.0, -kG2, 1e-3, 2 * kPi * 50, 0.3),
      make_gap<double>(1e-3 * std::sin(1.1), 1e-3 * 2 * kPi * 50 * std::cos(1.1) + 0.05, -kG2, 1e-3,
                       2 * kPi * 50, 1.1),
      make_gap<double>(0.05, -0.3, 0.0, 2e-3, 2 * kPi * 30, 0.7)};
  for (const auto& g : scenes) {
    const auto start = std::chrono::steady_clock::now();
    const int reps = 20;
    long pieces = 0;
    for (int i = 0; i < reps; ++i)
      pieces += verify::certified_wall_contact(verify::to_rational_gap(g), Rational(10), 256).pieces;
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / reps;
    std::printf("[cost] certified_wall_contact (256 bits): %.3f ms per call, %.1f pieces\n", ms,
                static_cast<double>(pieces) / reps);
  }
}

TEST(WallRootsCertified, AgreesWithTheExactOracleOnStaticWalls) {
  // amplitude 0 goes to the algebraic oracle: (t - 1)(t - 3) from 2 > 0 at 0... first
  // failure at 1, exactly enclosed.
  const physics::WallGap<Rational> g{Rational(3), Rational(-4), Rational(1), Rational(0),
                                     Rational(5), Rational(0),  Rational(1)};
  const verify::CertifiedWallContact c = verify::certified_wall_contact(g, std::nullopt, 128);
  ASSERT_EQ(c.kind, verify::CertifiedWallContact::Kind::contact);
  EXPECT_LE(c.lo, 1);
  EXPECT_GE(c.hi, 1);
  EXPECT_LT(c.hi - c.lo, Rational(1, 1000000));
}

}  // namespace
}  // namespace kinetri::physics

namespace kinetri::physics {
namespace {

// Found by seed-shear at t = 9.42 s: a disc overlapping the rising floor by round-off
// (gap -3.6e-17 m) and receding at 0.7 m/s. Safe steps crept towards the edge of
// certainty and the search ran out of steps 1.8e-17 s later, which the engine's clock
// (t = 9.42) cannot represent: the run stalled. The search must get past the reopening.
TEST(WallRoots, OverlapByRoundOffRecedingGetsPastTheReopening) {
  const WallGap<double> g{-0x1.c33199c9ddc0ep-9, 0x1.57f9097ce8dc4p+0, -0x1.39eb851eb851fp+2, 0x1.eb851eb851eb8p-7,
                          0x1.5fdbbe9bba775p+5,  -0x1.d5fe55879c4e3p-3, 0x1.f255da3cbcafp-1};
  WallSearchStats stats;
  const WallSearch<double> r = first_wall_contact(g, 0.0357, stats);
  EXPECT_LT(stats.steps, 100);
  EXPECT_TRUE(r.contact || r.searched_to >= 0.0357) << "searched only to " << r.searched_to;
  EXPECT_EQ(verify::check_wall_search(g, r, Rational(0.5)), "");
}

}  // namespace
}  // namespace kinetri::physics
