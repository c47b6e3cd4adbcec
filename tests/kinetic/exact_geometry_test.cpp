// ExactGeometry's interval filter: every sign it returns must equal the sign of the plain
// rational predicate (geometry::orient2d / power_test / power_test_collinear on the same
// rationals), on random, exactly degenerate and near-degenerate inputs; and its fallback
// counters must show the filter doing the work on generic input and deferring on
// degenerate input (an interval never certifies zero).
#include "kinetri/kinetic/exact_geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <vector>

#include "kinetic/engine_scenes.hpp"
#include "kinetri/kinetic/engine.hpp"
#include "kinetri/triangulation/regular_triangulation.hpp"
#include "kinetri/triangulation/regular_triangulation_impl.hpp"

namespace kinetri::kinetic {
namespace {

using R = number::Rational;
using D = geometry::Disc<R>;
using triangulation::VertexId;

R rat(std::int64_t num, std::int64_t den) { return R(num) / R(den); }

/// Fallbacks of orient and power on calls whose exact sign is nonzero (generic input).
struct NonzeroFallbacks {
  std::uint64_t orient = 0, power = 0;
};

/// Checks every orient, power, power_collinear and less_xy on `count` random index tuples
/// against the rational predicates; returns the geometry's fallback counts.
ExactGeometryStats check_random_tuples(const std::vector<D>& discs, int count, std::uint64_t seed,
                                       NonzeroFallbacks* nonzero = nullptr) {
  const ExactGeometry g(discs);
  exact_geometry_stats() = {};
  NonzeroFallbacks nz;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, discs.size() - 1);
  for (int i = 0; i < count; ++i) {
    const VertexId a = pick(rng), b = pick(rng), c = pick(rng), d = pick(rng);
    const std::uint64_t oe = exact_geometry_stats().orient_exact, pe = exact_geometry_stats().power_exact;
    const Sign o = geometry::orient2d(discs[a], discs[b], discs[c]);
    EXPECT_EQ(g.orient(a, b, c), o) << a << b << c;
    const Sign p = geometry::power_test(discs[a], discs[b], discs[c], discs[d]);
    EXPECT_EQ(g.power(a, b, c, d), p);
    nz.orient += o != Sign::zero && exact_geometry_stats().orient_exact != oe;
    nz.power += p != Sign::zero && exact_geometry_stats().power_exact != pe;
    if (discs[a].x != discs[b].x || discs[a].y != discs[b].y) {
      EXPECT_EQ(g.power_collinear(a, b, c), geometry::power_test_collinear(discs[a], discs[b], discs[c]));
    }
    const bool less = discs[a].x < discs[b].x || (discs[a].x == discs[b].x && discs[a].y < discs[b].y);
    EXPECT_EQ(g.less_xy(a, b), less);
    EXPECT_EQ(g.x(a), discs[a].x.convert_to<double>());
  }
  if (nonzero) *nonzero = nz;
  return exact_geometry_stats();
}

TEST(ExactGeometry, EnclosureContainsTheRational) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 20000; ++i) {
    const std::int64_t num = static_cast<std::int64_t>(rng() >> 2) - (std::int64_t(1) << 61);
    const std::int64_t den = static_cast<std::int64_t>(rng() >> (1 + rng() % 60)) + 1;
    const R q = rat(num, den);
    const auto iv = ExactGeometry::enclose(q);
    ASSERT_TRUE(iv.has_value());
    EXPECT_LE(R(iv->lo), q);
    EXPECT_GE(R(iv->hi), q);
    EXPECT_LE(iv->hi, std::nextafter(std::nextafter(iv->lo, 1e300), 1e300));  // <= 2 ulps wide
  }
  EXPECT_EQ(ExactGeometry::enclose(R(3))->lo, 3.0);
  EXPECT_EQ(ExactGeometry::enclose(R(3))->hi, 3.0);
  EXPECT_FALSE(ExactGeometry::enclose(R(1e300)).has_value());  // outside the filtered range
  const R tiny = rat(1, 3) * R(1e-300) * R(1e-300);              // underflows a double
  const auto t = ExactGeometry::enclose(tiny);
  ASSERT_TRUE(t.has_value());
  EXPECT_LE(R(t->lo), tiny);
  EXPECT_GE(R(t->hi), tiny);
}

TEST(ExactGeometry, RandomRationalsMatchAndRarelyFallBack) {
  std::mt19937_64 rng(11);
  std::vector<D> discs;
  for (int i = 0; i < 200; ++i) {
    auto u = [&] { return rat(static_cast<std::int64_t>(rng() % 2000001) - 1000000, 1 + rng() % 999983); };
    discs.push_back({u(), u(), rat(1 + rng() % 1000, 1 + rng() % 3001)});
  }
  NonzeroFallbacks nz;
  const ExactGeometryStats s = check_random_tuples(discs, 20000, 1, &nz);
  EXPECT_EQ(s.orient_calls, 20000u);
  // Repeated indices in a random tuple give exact zeros, which always fall back; a
  // nonzero sign should essentially never need the rationals on this input.
  EXPECT_LE(nz.orient + nz.power, 20u) << nz.orient << " " << nz.power;
  EXPECT_GT(s.orient_exact, 0u);  // the zeros did fall back
  std::cout << "random: nonzero-sign fallbacks orient " << nz.orient << ", power " << nz.power << "\n";
  std::cout << "random: orient exact " << s.orient_exact << "/" << s.orient_calls << ", power exact "
            << s.power_exact << "/" << s.power_calls << ", collinear exact " << s.collinear_exact << "/"
            << s.collinear_calls << "\n";
}

TEST(ExactGeometry, CocircularThirdsGridIsExactlyDegenerateAndFallsBack) {
  // Points k/3 on a 5x5 grid with one radius: any four corners of a rectangle are cocircular
  // with equal weights (power determinant exactly 0); thirds are not doubles, so the
  // intervals have width and never contain only 0.
  std::vector<D> discs;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) discs.push_back({rat(i, 3), rat(j, 3), rat(1, 7)});
  const ExactGeometry g(discs);
  exact_geometry_stats() = {};
  int zeros = 0;
  for (int x0 = 0; x0 < 5; ++x0)
    for (int x1 = x0 + 1; x1 < 5; ++x1)
      for (int y0 = 0; y0 < 5; ++y0)
        for (int y1 = y0 + 1; y1 < 5; ++y1) {
          const VertexId p = x0 * 5 + y0, q = x1 * 5 + y0, r = x1 * 5 + y1, s = x0 * 5 + y1;
          ASSERT_EQ(g.power(p, q, r, s), Sign::zero);
          ASSERT_EQ(geometry::power_test(discs[p], discs[q], discs[r], discs[s]), Sign::zero);
          ++zeros;
          // Collinear triples along a row and a column.
          ASSERT_EQ(g.orient(p, q, x0 < 3 ? p + 5 * (x1 - x0 > 1 ? 1 : 2) : p), Sign::zero);
          ASSERT_EQ(g.orient(p, s, p), Sign::zero);
        }
  const ExactGeometryStats s = exact_geometry_stats();
  EXPECT_EQ(s.power_exact, s.power_calls);    // every zero came from the rational fallback
  EXPECT_EQ(s.orient_exact, s.orient_calls);
  EXPECT_EQ(s.power_calls, static_cast<std::uint64_t>(zeros));
  // And all the other tuples of the grid agree with the rational predicate.
  check_random_tuples(discs, 20000, 2);
}

TEST(ExactGeometry, CollinearTriplesAndTouchingDiscs) {
  std::vector<D> discs;
  // Collinear: points a + t (b - a) on a line of slope 2/7 with rational t.
  const R ax = rat(1, 3), ay = rat(-2, 11), dx = rat(7, 13), dy = rat(2, 13);
  for (int t = -4; t <= 4; ++t) discs.push_back({ax + R(t) / R(5) * dx, ay + R(t) / R(5) * dy, rat(1 + (t + 4) % 3, 17)});
  // Touching pairs: centres 1/3 apart along x with radii 1/7 and 1/3 - 1/7.
  for (int k = 0; k < 6; ++k) {
    discs.push_back({rat(k, 1), rat(1, 9), rat(1, 7)});
    discs.push_back({rat(k, 1) + rat(1, 3), rat(1, 9), rat(1, 3) - rat(1, 7)});
  }
  const ExactGeometry g(discs);
  exact_geometry_stats() = {};
  for (VertexId a = 0; a < 9; ++a)
    for (VertexId b = 0; b < 9; ++b)
      for (VertexId c = 0; c < 9; ++c) {
        ASSERT_EQ(g.orient(a, b, c), Sign::zero);
        if (a != b) {
          ASSERT_EQ(g.power_collinear(a, b, c), geometry::power_test_collinear(discs[a], discs[b], discs[c]));
        }
      }
  EXPECT_EQ(exact_geometry_stats().orient_exact, 9u * 9u * 9u);
  check_random_tuples(discs, 20000, 3);
}

TEST(ExactGeometry, NearDegeneratePerturbationsMatch) {
  // The cocircular grid with one coordinate moved by +-1e-30 (or an exact rational of that
  // size): far below a double's resolution, so the filter must defer, and the rational
  // answer (nonzero) must come back.
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<D> discs;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) discs.push_back({rat(i, 3), rat(j, 3), rat(1, 7)});
    const R eps = R(trial % 2 ? 1e-30 : -1e-30) * rat(1 + trial, 3);
    discs[5 + trial % 6].x += eps;
    discs[(trial * 7) % 16].r += eps;
    check_random_tuples(discs, 3000, 100 + trial);
    // Rectangle through the perturbed disc: a tiny but nonzero determinant.
    const ExactGeometry g(discs);
    const VertexId p = 0, q = 12, r = 15, s = 3;
    const std::uint64_t before = exact_geometry_stats().power_exact;
    EXPECT_EQ(g.power(p, q, r, s), geometry::power_test(discs[p], discs[q], discs[r], discs[s]));
    if (geometry::power_test(discs[p], discs[q], discs[r], discs[s]) != Sign::zero) {
      // |det| ~ 1e-30 is far inside the ~1e-16 interval width: the filter must defer.
      EXPECT_EQ(exact_geometry_stats().power_exact, before + 1);
    }
  }
}

TEST(ExactGeometry, LargeAndTinyCoordinatesMatch) {
  std::mt19937_64 rng(5);
  std::vector<D> discs;
  for (int i = 0; i < 60; ++i) {
    const double scale = std::ldexp(1.0, static_cast<int>(rng() % 300) - 150);
    auto u = [&] { return R(scale) * rat(static_cast<std::int64_t>(rng() % 2001) - 1000, 1 + rng() % 97); };
    discs.push_back({u(), u(), u() * (rng() % 2 ? 1 : -1)});
  }
  discs.push_back({R(1e200), R(3), R(1)});  // outside the filtered range: always rational
  check_random_tuples(discs, 20000, 4);
}

/// The pre-filter ExactGeometry (rational predicates only), for the before/after timing.
class RationalOnlyGeometry {
 public:
  explicit RationalOnlyGeometry(std::vector<D> discs) : d_(std::move(discs)) {}
  std::size_t size() const { return d_.size(); }
  const D& disc(VertexId v) const { return d_[v]; }
  double x(VertexId v) const { return d_[v].x.convert_to<double>(); }
  double y(VertexId v) const { return d_[v].y.convert_to<double>(); }
  bool less_xy(VertexId a, VertexId b) const {
    return d_[a].x < d_[b].x || (d_[a].x == d_[b].x && d_[a].y < d_[b].y);
  }
  Sign orient(VertexId a, VertexId b, VertexId c) const { return geometry::orient2d(d_[a], d_[b], d_[c]); }
  Sign power(VertexId p, VertexId q, VertexId r, VertexId s) const {
    return geometry::power_test(d_[p], d_[q], d_[r], d_[s]);
  }
  Sign power_collinear(VertexId p, VertexId q, VertexId t) const {
    return geometry::power_test_collinear(d_[p], d_[q], d_[t]);
  }

 private:
  std::vector<D> d_;
};

/// Timing (prints, asserts only validity): median of triangulation_is_valid at check_time
/// on a 200-disc lattice gas after some events.
TEST(ExactGeometry, TimingValidityCheck200) {
  Engine<double> engine(testing::lattice_gas(200, 1.0, 0.005, 0.02, 1.0, 42));
  engine.run(1e9, 500);
  const auto t = engine.check_time();
  std::vector<double> ms, conv, before;
  for (int i = 0; i < 15; ++i) {
    auto tb = std::chrono::steady_clock::now();
    const bool ok_before = triangulation::is_valid(engine.tds(), RationalOnlyGeometry(engine.discs_exact(t)));
    auto te = std::chrono::steady_clock::now();
    ASSERT_TRUE(ok_before);
    before.push_back(std::chrono::duration<double, std::milli>(te - tb).count());
    auto t0 = std::chrono::steady_clock::now();
    const bool ok = engine.triangulation_is_valid(nullptr, t);
    auto t1 = std::chrono::steady_clock::now();
    ASSERT_TRUE(ok);
    const auto d = engine.discs_exact(t);
    auto t2 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    conv.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
  }
  std::sort(ms.begin(), ms.end());
  std::sort(conv.begin(), conv.end());
  std::sort(before.begin(), before.end());
  exact_geometry_stats() = {};
  ASSERT_TRUE(engine.triangulation_is_valid(nullptr, t));
  const ExactGeometryStats s = exact_geometry_stats();
  std::cout << "triangulation_is_valid(200 discs): median " << ms[ms.size() / 2] << " ms (min " << ms[0]
            << ", max " << ms.back() << "); discs_exact alone median " << conv[conv.size() / 2] << " ms; rational-only geometry (before) median "
            << before[before.size() / 2] << " ms (min " << before[0] << ", max " << before.back() << ")\n"
            << "  orient exact " << s.orient_exact << "/" << s.orient_calls << ", power exact " << s.power_exact
            << "/" << s.power_calls << ", collinear exact " << s.collinear_exact << "/" << s.collinear_calls
            << ", less_xy exact " << s.less_exact << "/" << s.less_calls << "\n";
}

}  // namespace
}  // namespace kinetri::kinetic
