// Properties of the predicates over arbitrary finite doubles (subnormals, exponents up to
// 1e308, exact ties, shared coordinates): the filter equals the exact sign and keeps its
// error bound; signs obey the determinant's symmetries; exact translations and scalings
// by powers of two leave the sign alone. RC_PARAMS="max_success=100000" runs them longer.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <bit>
#include <cstring>
#include <vector>

#include "geometry/predicate_support.hpp"

namespace kinetri::geometry {
namespace {

using namespace test_support;

/// Any finite double: random sign, exponent field and mantissa (subnormals included).
rc::Gen<double> any_finite() {
  return rc::gen::map(rc::gen::tuple(rc::gen::arbitrary<bool>(), rc::gen::inRange<std::uint64_t>(0, 2047),
                                     rc::gen::arbitrary<std::uint64_t>()),
                      [](const std::tuple<bool, std::uint64_t, std::uint64_t>& t) {
                        const std::uint64_t bits = (std::uint64_t(std::get<0>(t)) << 63) |
                                                   (std::get<1>(t) << 52) |
                                                   (std::get<2>(t) & ((std::uint64_t(1) << 52) - 1));
                        return std::bit_cast<double>(bits);
                      });
}

/// A mixture that makes degeneracies likely: small integers (ties), values of one
/// moderate scale, huge values near 1e300, subnormals, and anything at all.
rc::Gen<double> coordinate() {
  return rc::gen::weightedOneOf<double>({
      {3, rc::gen::map(rc::gen::inRange(-4, 5), [](int i) { return double(i); })},
      {3, rc::gen::map(rc::gen::inRange(-1000000, 1000001), [](int i) { return i * 1e-6; })},
      {1, rc::gen::map(rc::gen::inRange(-1000, 1001), [](int i) { return i * 1e297; })},
      {1, rc::gen::map(rc::gen::inRange(-1000, 1001), [](int i) { return i * 4.9406564584124654e-324; })},
      {2, any_finite()},
  });
}

/// Coordinates of one configuration, drawn partly from a shared pool so that points
/// share x or y values (vertical and horizontal alignments, equal radii).
std::vector<D> discs(int n) {
  const auto pool = *rc::gen::container<std::vector<double>>(3, coordinate());
  auto value = [&] { return *rc::gen::oneOf(coordinate(), rc::gen::elementOf(pool)); };
  std::vector<D> out(n);
  for (D& d : out) d = {value(), value(), value()};
  // Sometimes a repeated disc.
  if (*rc::gen::inRange(0, 8) == 0) out[*rc::gen::inRange(1, n)] = out[0];
  return out;
}

Disc<Rational> exact(const D& d) { return {Rational(d.x), Rational(d.y), Rational(d.r)}; }

RC_GTEST_PROP(PredicatesProp, FilteredOrientIsExact, ()) {
  const auto d = discs(3);
  const Rational ref = reference_orient(d[0].x, d[0].y, d[1].x, d[1].y, d[2].x, d[2].y);
  RC_ASSERT(orient2d_filtered(d[0], d[1], d[2]) == sign_of(ref));
  const SemiStatic f = orient2d_semi_static(d[0].x, d[0].y, d[1].x, d[1].y, d[2].x, d[2].y);
  if (std::isnan(f.value)) RC_ASSERT(!f.decided);
  if (std::isfinite(f.bound) && std::isfinite(f.value))
    RC_ASSERT(abs(Rational(f.value) - ref) <= Rational(f.bound));
}

RC_GTEST_PROP(PredicatesProp, FilteredPowerIsExact, ()) {
  const auto d = discs(4);
  const Rational ref = reference_power(d[0], d[1], d[2], d[3]);
  RC_ASSERT(power_determinant(exact(d[0]), exact(d[1]), exact(d[2]), exact(d[3])) == ref);
  RC_ASSERT(power_test_filtered(d[0], d[1], d[2], d[3]) == sign_of(ref));
  for (const SemiStatic& f : power_filters(d[0], d[1], d[2], d[3])) {
    if (std::isnan(f.value)) RC_ASSERT(!f.decided);
    if (std::isfinite(f.bound) && std::isfinite(f.value))
      RC_ASSERT(abs(Rational(f.value) - ref) <= Rational(f.bound));
    if (f.decided) RC_ASSERT(number::sign_of(f.value) == sign_of(ref));
  }
}

RC_GTEST_PROP(PredicatesProp, FilteredPowerIsExactNearDegenerate, ()) {
  // A co-power-circular rectangle (scaled and shifted exactly), one disc nudged by a few
  // ulps: the inputs where the filter's bound is tested hardest.
  const int e = *rc::gen::inRange(-80, 80);
  const double k = std::ldexp(1.0, e);
  const double x0 = *rc::gen::inRange(-1000, 1000) * k, y0 = *rc::gen::inRange(-1000, 1000) * k;
  const double w = *rc::gen::inRange(1, 1000) * k, h = *rc::gen::inRange(1, 1000) * k;
  const double rad = *rc::gen::inRange(0, 1000) * k;
  std::vector<D> d = {{x0, y0, rad}, {x0 + w, y0, rad}, {x0 + w, y0 + h, rad}, {x0, y0 + h, rad}};
  D& moved = d[*rc::gen::inRange(0, 4)];
  for (double* c : {&moved.x, &moved.y, &moved.r}) {
    const int steps = *rc::gen::inRange(-3, 4);
    for (int i = 0; i < std::abs(steps); ++i) *c = std::nextafter(*c, steps > 0 ? 1e308 : -1e308);
  }
  const Rational ref = reference_power(d[0], d[1], d[2], d[3]);
  RC_ASSERT(power_test_filtered(d[0], d[1], d[2], d[3]) == sign_of(ref));
  for (const SemiStatic& f : power_filters(d[0], d[1], d[2], d[3])) {
    if (std::isfinite(f.bound)) RC_ASSERT(abs(Rational(f.value) - ref) <= Rational(f.bound));
    if (f.decided) RC_ASSERT(number::sign_of(f.value) == sign_of(ref));
  }
}

RC_GTEST_PROP(PredicatesProp, OrientAntisymmetry, ()) {
  const auto d = discs(3);
  const Sign s = orient2d_filtered(d[0], d[1], d[2]);
  RC_ASSERT(orient2d_filtered(d[1], d[0], d[2]) == -s);
  RC_ASSERT(orient2d_filtered(d[0], d[2], d[1]) == -s);
  RC_ASSERT(orient2d_filtered(d[2], d[1], d[0]) == -s);
  RC_ASSERT(orient2d_filtered(d[1], d[2], d[0]) == s);
  RC_ASSERT(orient2d_filtered(d[2], d[0], d[1]) == s);
}

RC_GTEST_PROP(PredicatesProp, PowerTestIsAnAlternatingDeterminant, ()) {
  // Any transposition of the four rows flips the sign, s included (the evaluation is
  // relative to s, so this also checks that the choice of base point does not matter).
  const auto d = discs(4);
  const Sign s = power_test_filtered(d[0], d[1], d[2], d[3]);
  RC_ASSERT(power_test_filtered(d[1], d[0], d[2], d[3]) == -s);
  RC_ASSERT(power_test_filtered(d[0], d[2], d[1], d[3]) == -s);
  RC_ASSERT(power_test_filtered(d[2], d[1], d[0], d[3]) == -s);
  RC_ASSERT(power_test_filtered(d[3], d[1], d[2], d[0]) == -s);
  RC_ASSERT(power_test_filtered(d[0], d[3], d[2], d[1]) == -s);
  RC_ASSERT(power_test_filtered(d[1], d[2], d[0], d[3]) == s);
  RC_ASSERT(power_test_filtered(d[1], d[0], d[3], d[2]) == s);
}

/// Values m * 2^e with |m| < 2^20: translations by +-2^k, k in [e, e + 30], and scalings
/// by 2^j stay exact doubles, so the exact sign must not change.
std::vector<D> grid_discs(int n, int e) {
  std::vector<D> out(n);
  auto v = [&] { return std::ldexp(double(*rc::gen::inRange(-(1 << 20), 1 << 20)), e); };
  for (D& d : out) d = {v(), v(), std::fabs(v()) * *rc::gen::inRange(0, 2)};
  return out;
}

RC_GTEST_PROP(PredicatesProp, ExactTranslationKeepsSigns, ()) {
  const int e = *rc::gen::inRange(-60, 60);
  auto d = grid_discs(4, e);
  if (*rc::gen::inRange(0, 3) == 0) d[1].x = d[0].x, d[2].y = d[0].y;  // alignments
  const double tx = (*rc::gen::arbitrary<bool>() ? 1 : -1) * std::ldexp(1.0, *rc::gen::inRange(e, e + 31));
  const double ty = *rc::gen::inRange(0, 2) * std::ldexp(1.0, *rc::gen::inRange(e, e + 31));
  auto t = d;
  for (D& x : t) {
    x.x += tx, x.y += ty;
  }
  for (int i = 0; i < 4; ++i) {
    RC_ASSERT(Rational(t[i].x) == Rational(d[i].x) + Rational(tx));  // the move really is exact
    RC_ASSERT(Rational(t[i].y) == Rational(d[i].y) + Rational(ty));
  }
  RC_ASSERT(power_test_filtered(t[0], t[1], t[2], t[3]) == power_test_filtered(d[0], d[1], d[2], d[3]));
  RC_ASSERT(orient2d_filtered(t[0], t[1], t[2]) == orient2d_filtered(d[0], d[1], d[2]));
  RC_ASSERT(power_test_filtered(d[0], d[1], d[2], d[3]) == sign_of(reference_power(d[0], d[1], d[2], d[3])));
}

RC_GTEST_PROP(PredicatesProp, PowerOfTwoScalingKeepsSigns, ()) {
  const int e = *rc::gen::inRange(-60, 60);
  const auto d = grid_discs(4, e);
  const int j = *rc::gen::inRange(-900, 900);
  auto t = d;
  for (D& x : t) x = {std::ldexp(x.x, j), std::ldexp(x.y, j), std::ldexp(x.r, j)};
  // |m 2^(e + j)| stays within [2^-960, 2^1000]: no rounding, checked rather than assumed.
  bool exact_scaling = true;
  for (int i = 0; i < 4; ++i)
    exact_scaling = exact_scaling && std::ldexp(t[i].x, -j) == d[i].x && std::ldexp(t[i].y, -j) == d[i].y &&
                    std::ldexp(t[i].r, -j) == d[i].r;
  RC_ASSERT(exact_scaling);
  RC_ASSERT(power_test_filtered(t[0], t[1], t[2], t[3]) == power_test_filtered(d[0], d[1], d[2], d[3]));
  RC_ASSERT(orient2d_filtered(t[0], t[1], t[2]) == orient2d_filtered(d[0], d[1], d[2]));
}

RC_GTEST_PROP(PredicatesProp, HeavierQueryConflictsMore, ()) {
  // For counterclockwise p, q, r the determinant grows with r_s^2 (its coefficient is the
  // orientation), so a heavier s never turns from conflict to legal.
  const int e = *rc::gen::inRange(-30, 30);
  auto d = grid_discs(4, e);
  RC_PRE(orient2d_filtered(d[0], d[1], d[2]) == Sign::positive);
  D heavier = d[3];
  heavier.r = std::fabs(heavier.r) + std::ldexp(double(*rc::gen::inRange(1, 1000)), e);
  RC_ASSERT(to_int(power_test_filtered(d[0], d[1], d[2], heavier)) >=
            to_int(power_test_filtered(d[0], d[1], d[2], d[3])));
}

}  // namespace
}  // namespace kinetri::geometry
