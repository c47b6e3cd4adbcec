// fuzz::cgal_oracle (Epick when every r^2 is a double) must answer exactly as
// verify::cgal_regular_triangulation (Epeck): same dimension, hidden set and edges, on
// degenerate sets (cocircular grids, duplicates, collinear runs, ties of equal weight)
// and random ones; and it must fall back to Epeck when some r^2 is not a double.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "fuzz/cgal_fast_oracle.hpp"

namespace kinetri::fuzz {
namespace {

using geometry::Disc;

void expect_same(const std::vector<Disc<double>>& discs, const char* what) {
  const verify::OracleTriangulation fast = cgal_oracle(discs);
  const verify::OracleTriangulation exact = verify::cgal_regular_triangulation(discs);
  EXPECT_EQ(fast.dimension, exact.dimension) << what;
  EXPECT_EQ(fast.hidden, exact.hidden) << what;
  EXPECT_EQ(fast.edges, exact.edges) << what;
}

TEST(FuzzOracle, ExactSquareDetectsRoundedWeights) {
  EXPECT_TRUE(exact_square(3.0));
  EXPECT_TRUE(exact_square(0x1.fffp-40));
  EXPECT_TRUE(exact_square(0.0));
  EXPECT_FALSE(exact_square(0.1));                    // 0.1^2 is not a double
  EXPECT_FALSE(exact_square(1.0 + 0x1p-30));          // 61 significant bits
  EXPECT_FALSE(exact_square(0x1p-460));               // exact, but below the checked range
  EXPECT_FALSE(exact_square(0x1p600));                // overflows
}

TEST(FuzzOracle, SameAsEpeckOnDegenerateSets) {
  std::vector<Disc<double>> grid;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) grid.push_back({i * 2.0, j * 2.0, 1.0});
  expect_same(grid, "touching grid (cocircular cells)");
  std::vector<Disc<double>> dup = {{0, 0, 1}, {0, 0, 1}, {0, 0, 2}, {4, 0, 1}, {0, 4, 1}, {4, 4, 1}, {2, 2, 0.5}};
  expect_same(dup, "duplicates and equal-weight ties");
  std::vector<Disc<double>> line = {{0, 0, 1}, {1, 1, 0.25}, {2, 2, 1}, {3, 3, 0.5}};
  expect_same(line, "collinear (dimension 1)");
  expect_same({{0, 0, 1}, {0, 0, 3}}, "hidden by a larger disc, dimension 0");
  std::vector<Disc<double>> ring = {{25, 0, 2}, {24, 7, 2}, {20, 15, 2}, {15, 20, 2}, {7, 24, 2}, {0, 25, 2},
                                    {-25, 0, 2}, {-24, -7, 2}, {0, 0, 10}};
  expect_same(ring, "cocircular ring and centre");
  std::vector<Disc<double>> rounded = {{0, 0, 0.1}, {1, 0, 0.3}, {0, 1, 0.7}, {1, 1, 0.2}};
  expect_same(rounded, "weights not doubles: the Epeck fallback");
}

TEST(FuzzOracle, SameAsEpeckOnRandomSets) {
  std::mt19937_64 rng(17);
  for (int round = 0; round < 200; ++round) {
    std::vector<Disc<double>> discs;
    const int n = 3 + round % 30;
    for (int i = 0; i < n; ++i) {
      // Small integers (many ties and cocircularities) or full-precision values.
      if (round % 2 == 0) discs.push_back({double(rng() % 8), double(rng() % 8), double(1 + rng() % 4) / 4});
      else
        discs.push_back({std::ldexp(double(rng() >> 11), -53), std::ldexp(double(rng() >> 11), -53),
                         std::ldexp(double(1 + (rng() >> 40)), -30)});
    }
    expect_same(discs, "random");
  }
}

}  // namespace
}  // namespace kinetri::fuzz
