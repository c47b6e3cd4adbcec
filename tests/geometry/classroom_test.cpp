// The "classroom examples" method (Kettner, Mehlhorn, Pion, Schirra, Yap, "Classroom
// examples of robustness problems in geometric computations", ESA 2004), ported to the
// power test: start from an exactly degenerate configuration, move one disc by k and l
// ulps in x and y over a 256 x 256 grid, and compare every answer with the exact one.
// The filtered predicate must never differ; plain double must differ sometimes (the
// method has to bite), and the rate is printed for docs/predicates.md.
#include <gtest/gtest.h>

#include <cstdio>

#include "geometry/predicate_support.hpp"

namespace kinetri::geometry {
namespace {

using namespace test_support;

/// x moved by k ulps (k may be negative).
double ulps(double x, int k) {
  for (; k > 0; --k) x = std::nextafter(x, 1e308);
  for (; k < 0; ++k) x = std::nextafter(x, -1e308);
  return x;
}

struct GridResult {
  int inputs = 0, plain_wrong = 0, filtered_wrong = 0, generic_wrong = 0;
  int zeros = 0, fallbacks = 0;
  double worst_error_over_bound = 0;  // max |double - exact| / bound over the grid
  double worst_error_over_chat2 = 0;  // the same for the cheap first stage (chat^2) alone
  double worst_error_over_filter = 0;  // and for the bound the two-stage filter returns
  bool two_stage = true;  // false for orient2d (one bound)
};

/// |value - exact| / bound, or 0 when the bound is infinite (undecidable input).
double error_over_bound(const SemiStatic& f, const Rational& exact_det) {
  if (!std::isfinite(f.bound) || !(f.bound > 0)) return 0;
  return number::to_double(Rational(abs(Rational(f.value) - exact_det) / Rational(f.bound)));
}

/// Perturbs disc `which` (0 = p .. 3 = s) of a co-power-circular quadruple, k, l in
/// [-128, 128): the degenerate input sits in the middle of the grid.
GridResult power_grid(D d[4], int which) {
  GridResult g;
  const D base = d[which];
  const std::uint64_t fallbacks_before = filter_stats().power_exact;
  for (int k = -128; k < 128; ++k) {
    for (int l = -128; l < 128; ++l) {
      d[which] = {ulps(base.x, k), ulps(base.y, l), base.r};
      const Rational exact_det = reference_power(d[0], d[1], d[2], d[3]);
      const Sign exact = sign_of(exact_det);
      ++g.inputs;
      g.zeros += exact == Sign::zero;
      g.plain_wrong += power_test(d[0], d[1], d[2], d[3]) != exact;
      g.filtered_wrong += power_test_filtered(d[0], d[1], d[2], d[3]) != exact;
      g.generic_wrong += power_test_exact(d[0], d[1], d[2], d[3]) != exact;
      g.worst_error_over_bound = std::max(g.worst_error_over_bound,
          error_over_bound(power_test_semi_static_abc(d[0], d[1], d[2], d[3]), exact_det));
      g.worst_error_over_chat2 = std::max(g.worst_error_over_chat2,
          error_over_bound(power_test_semi_static_chat2(d[0], d[1], d[2], d[3]), exact_det));
      g.worst_error_over_filter = std::max(g.worst_error_over_filter,
          error_over_bound(power_test_semi_static(d[0], d[1], d[2], d[3]), exact_det));
    }
  }
  d[which] = base;
  g.fallbacks = static_cast<int>(filter_stats().power_exact - fallbacks_before);
  return g;
}

void report(const char* name, const GridResult& g) {
  std::printf("[classroom] %-34s inputs %d  exact zeros %d  plain double wrong %d (%.3f%%)  "
              "filtered wrong %d  filter fallbacks %d (%.3f%%)  max |err|/bound %.3g",
              name, g.inputs, g.zeros, g.plain_wrong, 100.0 * g.plain_wrong / g.inputs,
              g.filtered_wrong, g.fallbacks, 100.0 * g.fallbacks / g.inputs,
              g.worst_error_over_bound);
  if (g.two_stage) std::printf(" (chat^2 stage %.3g)", g.worst_error_over_chat2);
  std::printf("\n");
}

void expect_sound(const GridResult& g) {
  EXPECT_EQ(g.inputs, 65536);
  EXPECT_EQ(g.filtered_wrong, 0);
  EXPECT_EQ(g.generic_wrong, 0);
  EXPECT_GE(g.zeros, 1);  // the unperturbed input is in the grid and is degenerate
  EXPECT_LE(g.worst_error_over_bound, 1.0);
  EXPECT_LE(g.worst_error_over_chat2, 1.0);
  EXPECT_LE(g.worst_error_over_filter, 1.0);
  // The method bites: plain double gets some signs wrong. (The rate itself is printed.)
  EXPECT_GT(g.plain_wrong, 0);
}

// The circle x^2 + y^2 = 65^2 scaled by 2^-7, so coordinates are about 0.5 and every
// perturbed coordinate carries 53 significant bits into the squares.
constexpr double kS = 1.0 / 128;

TEST(Classroom, PowerTestPerturbQuery) {
  D d[4] = {{63 * kS, 16 * kS, 0}, {-33 * kS, 56 * kS, 0}, {-52 * kS, -39 * kS, 0},
            {25 * kS, -60 * kS, 0}};
  ASSERT_EQ(sign_of(reference_power(d[0], d[1], d[2], d[3])), Sign::zero);
  const GridResult g = power_grid(d, 3);
  report("unweighted, perturb s", g);
  expect_sound(g);
}

TEST(Classroom, PowerTestPerturbFirstShifted) {
  // Shifted by (1.5, 1.25): exact, and the ulps of the moved disc are coarser than the
  // relative coordinates' own.
  D d[4] = {{63 * kS, 16 * kS, 0}, {-33 * kS, 56 * kS, 0}, {-52 * kS, -39 * kS, 0},
            {25 * kS, -60 * kS, 0}};
  for (D& x : d) x.x += 1.5, x.y += 1.25;
  ASSERT_EQ(sign_of(reference_power(d[0], d[1], d[2], d[3])), Sign::zero);
  const GridResult g = power_grid(d, 0);
  report("unweighted, shifted, perturb p", g);
  expect_sound(g);
}

TEST(Classroom, PowerTestWeightedPerturbQuery) {
  // x^2 + y^2 - r^2 = 65^2 for each disc: orthogonal to the same circle.
  constexpr double k = 1.0 / 256;
  D d[4] = {{87 * k, -16 * k, 60 * k}, {65 * k, 36 * k, 36 * k}, {-47 * k, 79 * k, 65 * k},
            {-65 * k, -45 * k, 45 * k}};
  ASSERT_EQ(sign_of(reference_power(d[0], d[1], d[2], d[3])), Sign::zero);
  const GridResult g = power_grid(d, 3);
  report("weighted, perturb s", g);
  expect_sound(g);
}

TEST(Classroom, Orient2dKettnerOriginal) {
  // The paper's own example: p = (0.5, 0.5), q = (12, 12), r = (24, 24), p moved by
  // k, l ulps for k, l in [0, 256).
  GridResult g;
  g.two_stage = false;
  const std::uint64_t fallbacks_before = filter_stats().orient_exact;
  for (int k = 0; k < 256; ++k) {
    for (int l = 0; l < 256; ++l) {
      const double px = ulps(0.5, k), py = ulps(0.5, l);
      const Sign exact = sign_of(reference_orient(px, py, 12, 12, 24, 24));
      ++g.inputs;
      g.zeros += exact == Sign::zero;
      g.plain_wrong += orient2d(px, py, 12.0, 12.0, 24.0, 24.0) != exact;
      g.filtered_wrong += orient2d_filtered(px, py, 12, 12, 24, 24) != exact;
      g.generic_wrong += orient2d_exact(px, py, 12, 12, 24, 24) != exact;
      const SemiStatic f = orient2d_semi_static(px, py, 12, 12, 24, 24);
      const Rational exact_det = reference_orient(px, py, 12, 12, 24, 24);
      g.worst_error_over_bound = std::max(
          g.worst_error_over_bound,
          number::to_double(Rational(abs(Rational(f.value) - exact_det) / Rational(f.bound))));
    }
  }
  g.fallbacks = static_cast<int>(filter_stats().orient_exact - fallbacks_before);
  report("orient2d (0.5,0.5),(12,12),(24,24)", g);
  expect_sound(g);
}

}  // namespace
}  // namespace kinetri::geometry
