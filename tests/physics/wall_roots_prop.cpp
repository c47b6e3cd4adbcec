// first_wall_contact on random cases in every floating T, checked against the certified
// MPFI reference by verify::check_wall_search: never later than the first contact of the
// gap lifted by the documented tolerance (no crossing is skipped), never earlier than the
// first contact of the gap lowered by it (no contact where the gap is clearly open), and
// no contact reported when there is none before the horizon. Families: physical scenes,
// falls from a height, grazes (a local minimum 1e-12 .. 1e-6 A from zero, either side),
// touching at now, overlaps, huge omega, tiny amplitude, static walls; finite and
// infinite horizons. RC_PARAMS="max_success=2000" runs longer.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "kinetri/physics/wall_roots.hpp"
#include "verify/wall_roots_certified.hpp"

namespace kinetri::physics {
namespace {

using number::Float128;
using number::Mpfr;
using number::Rational;

constexpr double kPi = 3.14159265358979323846;
constexpr double kG2 = 4.905;

/// Uniform in [lo, hi) (RapidCheck scales inRange by the test's size; size 100 is the
/// whole range).
int pick(int lo, int hi) { return *rc::gen::resize(100, rc::gen::inRange(lo, hi)); }
/// Uniform in [lo, hi) with 30 random bits.
double uniform(double lo, double hi) {
  const int k = pick(0, 1 << 30);
  return lo + (hi - lo) * std::ldexp(static_cast<double>(k), -30);
}
/// 10^U[lo, hi).
double decades(double lo, double hi) { return std::pow(10.0, uniform(lo, hi)); }
double either_sign(double x) { return *rc::gen::arbitrary<bool>() ? x : -x; }

struct Case {
  const char* family;
  double c0, c1, c2, a, w, phase;
  bool graze = false;  // c0, c1 to be rebuilt in T: a local minimum eps at t0
  double t0 = 0, eps = 0;
  double horizon;  // +infinity or finite
};

Case random_case() {
  static const char* const names[] = {"physical", "falling", "graze", "touching", "overlap", "huge omega",
                                      "tiny amplitude", "static"};
  const int family = pick(0, 8);
  Case k{};
  k.family = names[family];
  k.a = decades(-6, -1);
  k.w = 2 * kPi * decades(0, 3);
  k.phase = uniform(0, 2 * kPi);
  const int gravity = pick(0, 4);
  k.c2 = gravity == 0 ? -kG2 : gravity == 1 ? 0.0 : gravity == 2 ? kG2 : uniform(-10, 10);
  k.c1 = uniform(-1, 1);
  const double reach = k.a * std::sin(k.phase);  // the wall's displacement at now
  switch (family) {
    case 0:
      k.c0 = reach + k.a * decades(-3, 2);
      break;
    case 1:
      k.c0 = decades(-3, 0);
      k.c1 = uniform(-0.5, 0.5);
      k.c2 = -kG2;
      break;
    case 2:
      k.graze = true;
      k.t0 = uniform(0.01, 0.25) * 2 * kPi / k.w;
      k.eps = either_sign(k.a * decades(-12, -6));
      break;
    case 3:
      k.c0 = reach;
      k.c1 = k.a * k.w * std::cos(k.phase) + either_sign(decades(-4, 0));
      break;
    case 4:
      k.c0 = reach - k.a * decades(-4, -1);
      k.c1 = k.a * k.w * std::cos(k.phase) + either_sign(decades(-4, 0));
      break;
    case 5:
      k.w = decades(5, 7);
      k.a = decades(-9, -6);
      k.c0 = decades(-4, -1);
      break;
    case 6:
      k.c0 = decades(-3, 0);
      k.a = k.c0 * decades(-16, -12);
      break;
    default:
      k.c0 = uniform(-0.01, 0.1);
      if (*rc::gen::arbitrary<bool>()) k.a = 0;
      else k.w = 0;
      break;
  }
  k.horizon = *rc::gen::arbitrary<bool>() ? std::numeric_limits<double>::infinity() : decades(-3, 0);
  return k;
}

template <class T>
WallGap<T> build(const Case& k) {
  using Tr = number::NumberTraits<T>;
  const T p(k.phase);
  WallGap<T> g{T(k.c0), T(k.c1), T(k.c2), T(k.a), T(k.w), Tr::sin(p), Tr::cos(p)};
  if (k.graze) {
    // gap'(t0) = 0, gap(t0) = eps, computed in T.
    const T x = g.omega * T(k.t0), tt(k.t0);
    const T sn = Tr::sin(x) * g.cos_phase + Tr::cos(x) * g.sin_phase;
    const T cs = Tr::cos(x) * g.cos_phase - Tr::sin(x) * g.sin_phase;
    g.c1 = g.amplitude * g.omega * cs - T(2) * g.c2 * tt;
    g.c0 = T(k.eps) + g.amplitude * sn - g.c1 * tt - g.c2 * tt * tt;
  }
  return g;
}

template <class T>
void check_random() {
  const Case k = random_case();
  const WallGap<T> g = build<T>(k);
  const T horizon = std::isinf(k.horizon) ? std::numeric_limits<T>::infinity() : T(k.horizon);
  WallSearchStats stats;
  const WallSearch<T> r = first_wall_contact(g, horizon, stats);
  RC_TAG(k.family, r.contact ? "contact" : "none");
  if (r.contact) RC_ASSERT(*r.contact == r.searched_to);
  else RC_ASSERT(r.searched_to >= horizon || stats.steps >= kMaxWallSteps);
  const std::string why = verify::check_wall_search(g, r, Rational(2));
  if (!why.empty()) {
    char params[256];
    std::snprintf(params, sizeof params,
                  " [%s: c0 %.17g c1 %.17g c2 %.17g A %.17g w %.17g phase %.17g t0 %.17g eps %.3g]", k.family,
                  number::to_double(g.c0), number::to_double(g.c1), number::to_double(g.c2), k.a, k.w,
                  k.phase, k.t0, k.eps);
    RC_FAIL(why + params);
  }
}

RC_GTEST_PROP(WallRootsProp, DoubleAgainstCertified, ()) { check_random<double>(); }
RC_GTEST_PROP(WallRootsProp, LongDoubleAgainstCertified, ()) { check_random<long double>(); }
RC_GTEST_PROP(WallRootsProp, Float128AgainstCertified, ()) { check_random<Float128>(); }
RC_GTEST_PROP(WallRootsProp, Mpfr256AgainstCertified, ()) {
  number::set_mpfr_bits(256);
  check_random<Mpfr>();
}

}  // namespace
}  // namespace kinetri::physics
