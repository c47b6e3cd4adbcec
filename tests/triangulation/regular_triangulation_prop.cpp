// Both constructions against each other, against the exact validity check and against
// CGAL's Regular_triangulation_2 (exact kernel). Default sizes stay small; KINETRI_LONG=1
// enlarges the fixed cases, RC_PARAMS the randomized ones.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cstdlib>
#include <set>
#include <sstream>

#include "triangulation/disc_sets.hpp"
#include "verify/cgal_oracle.hpp"

namespace kinetri::triangulation {
namespace {

using test::Disc;
using Edges = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

/// Failures recorded so far in this test: lets a RapidCheck property fail (and shrink)
/// on the gtest expectations of the current case only.
int failures() {
  return ::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count();
}

bool long_run() { return std::getenv("KINETRI_LONG") != nullptr; }

std::string check_valid(const Tds& tds, const StaticGeometry& g) {
  std::ostringstream why;
  return is_valid(tds, g, &why) ? std::string() : why.str();
}

/// Edges that every regular triangulation of the set contains: hull edges and edges
/// whose two faces are not co-power-circular (strictly legal).
Edges forced_edges(const Tds& tds, const StaticGeometry& g) {
  Edges e;
  tds.for_each_edge([&](HalfEdge h) {
    const VertexId a = tds.origin(h), b = tds.target(h);
    if (a == kInfinite || b == kInfinite) return;
    const bool hull = tds.apex(h) == kInfinite || tds.apex(tds.twin(h)) == kInfinite;
    if (hull || edge_conflict(tds, g, h) == Sign::negative) e.emplace_back(std::min(a, b), std::max(a, b));
  });
  std::sort(e.begin(), e.end());
  return e;
}

bool subset(const Edges& a, const Edges& b) { return std::includes(b.begin(), b.end(), a.begin(), a.end()); }

/// Checks shared by every non-overlapping set: both constructions valid, nothing hidden,
/// every touching pair an edge; the incremental edge set equals CGAL's exactly (same tie
/// breaking); the sweep agrees with CGAL on every forced edge and on the edge count.
void check_nonoverlapping(const std::vector<Disc>& discs, bool expect_general_position) {
  StaticGeometry g(discs);
  Tds sweep, inc;
  const BuildResult rs = build_sweep(sweep, g);
  const BuildResult ri = build_incremental(inc, g);
  ASSERT_TRUE(rs.ok) << rs.error;
  ASSERT_TRUE(ri.ok) << ri.error;
  ASSERT_EQ(rs.dimension, 2);
  ASSERT_EQ(ri.dimension, 2);
  ASSERT_EQ(check_valid(sweep, g), "");
  ASSERT_EQ(check_valid(inc, g), "");
  EXPECT_TRUE(rs.hidden.empty());
  EXPECT_TRUE(ri.hidden.empty()) << ri.hidden.size() << " hidden, first " << ri.hidden[0];
  for (VertexId v = 0; v < discs.size(); ++v) ASSERT_TRUE(sweep.contains(v) && inc.contains(v));
  const Edges es = test::edges_of(sweep), ei = test::edges_of(inc);
  for (auto t : test::touching_pairs(discs)) {
    EXPECT_TRUE(std::binary_search(es.begin(), es.end(), t)) << "sweep misses touching " << t.first << "-" << t.second;
    EXPECT_TRUE(std::binary_search(ei.begin(), ei.end(), t)) << "incremental misses touching " << t.first << "-" << t.second;
  }
  const verify::OracleTriangulation cg = verify::cgal_regular_triangulation(discs);
  EXPECT_TRUE(cg.hidden.empty());
  EXPECT_EQ(ei, cg.edges) << "incremental differs from CGAL";
  // Without a co-power-circular edge the regular triangulation is unique: the sweep's
  // must then be CGAL's. (Touching partners of one disc built from 3-4-5 offsets can be
  // cocircular, so random sets are not always in general position.)
  bool degenerate = false;
  sweep.for_each_edge([&](HalfEdge h) { degenerate |= edge_conflict(sweep, g, h) == Sign::zero; });
  if (!degenerate) EXPECT_EQ(es, cg.edges) << "sweep differs from CGAL";
  if (expect_general_position) EXPECT_FALSE(degenerate);
  EXPECT_EQ(es.size(), cg.edges.size());
  EXPECT_TRUE(subset(forced_edges(sweep, g), cg.edges)) << "a forced sweep edge is not CGAL's";
}

TEST(RegularTriangulation, RandomPolydisperseMatchesCgal) {
  const std::size_t n = long_run() ? 20000 : 2000;
  const auto discs = test::random_nonoverlapping(n, 1000, 0.3, 42);
  ASSERT_GT(discs.size(), n * 9 / 10);
  ASSERT_GT(test::touching_pairs(discs).size(), discs.size() / 10);
  check_nonoverlapping(discs, false);
  // Without touching partners random dyadic centres are in general position.
  check_nonoverlapping(test::random_nonoverlapping(n / 2, 1000, 0.0, 43), true);
}

RC_GTEST_PROP(RegularTriangulationProp, RandomNonOverlapping, ()) {
  const auto n = *rc::gen::inRange<std::size_t>(3, 300);
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const double ratio = *rc::gen::element(1.0, 2.0, 30.0, 1000.0);
  const auto discs = test::random_nonoverlapping(n, ratio, 0.3, seed);
  RC_PRE(discs.size() >= 3);
  const int before = failures();
  check_nonoverlapping(discs, false);
  RC_ASSERT(failures() == before);
}

TEST(RegularTriangulation, GridsAreDegenerateButValid) {
  for (auto [nx, ny] : {std::pair{2, 2}, {3, 3}, {7, 5}, {1, 9}, {20, 20}, {45, 45}}) {
    for (double r : {0.5, 0.25}) {
      SCOPED_TRACE(testing::Message() << nx << "x" << ny << " r=" << r);
      const auto discs = test::grid(nx, ny, r);
      StaticGeometry g(discs);
      if (nx == 1) {  // collinear: dimension 1, nothing built
        Tds t;
        const auto rs = build_sweep(t, g);
        EXPECT_TRUE(rs.ok);
        EXPECT_EQ(rs.dimension, 1);
        EXPECT_EQ(t.num_faces(), 0u);
        const auto ri = build_incremental(t, g);
        EXPECT_EQ(ri.dimension, 1);
        EXPECT_EQ(t.num_faces(), 0u);
        continue;
      }
      check_nonoverlapping(discs, false);
    }
  }
}

TEST(RegularTriangulation, RingsOfCocircularDiscs) {
  for (double scale : {5.0, 25.0})
    for (bool centre : {false, true})
      for (double r : {0.5, 1.0}) {
        SCOPED_TRACE(testing::Message() << "scale " << scale << " centre " << centre << " r " << r);
        auto discs = test::ring(scale, r, centre);
        // A second ring beside the first, sharing cocircular structure.
        const auto more = test::ring(scale, r, centre, 4 * scale, 0);
        discs.insert(discs.end(), more.begin(), more.end());
        check_nonoverlapping(discs, false);
      }
}

std::size_t weighted_2d = 0, weighted_hidden = 0;  // what check_weighted exercised
/// Incremental construction with redundant discs: same hidden set and edge set as CGAL.
void check_weighted(const std::vector<Disc>& discs) {
  StaticGeometry g(discs);
  Tds inc;
  const BuildResult ri = build_incremental(inc, g);
  const verify::OracleTriangulation cg = verify::cgal_regular_triangulation(discs);
  if (cg.dimension < 2) {
    EXPECT_LT(ri.dimension, 2);
    return;
  }
  ASSERT_TRUE(ri.ok) << ri.error;
  ASSERT_EQ(ri.dimension, 2);
  ASSERT_EQ(check_valid(inc, g), "");
  std::vector<std::uint32_t> hidden(ri.hidden.begin(), ri.hidden.end());
  EXPECT_EQ(hidden, cg.hidden);
  EXPECT_EQ(test::edges_of(inc), cg.edges);
  ++weighted_2d;
  weighted_hidden += hidden.size();
}

TEST(RegularTriangulation, RedundantDiscsMatchCgal) {
  for (std::uint64_t seed = 0; seed < (long_run() ? 200u : 20u); ++seed) {
    SCOPED_TRACE(seed);
    check_weighted(test::random_weighted(1000, false, seed));
  }
}

TEST(RegularTriangulation, TiesAndDuplicatesMatchCgal) {
  weighted_2d = weighted_hidden = 0;
  for (std::uint64_t seed = 0; seed < (long_run() ? 2000u : 200u); ++seed) {
    SCOPED_TRACE(seed);
    check_weighted(test::random_weighted(5 + seed % 60, true, seed));
    if (testing::Test::HasFailure()) return;
  }
  // The cases must exercise what they claim: two-dimensional and with hidden discs.
  EXPECT_GT(weighted_2d, 150u);
  EXPECT_GT(weighted_hidden, 1000u);
}

RC_GTEST_PROP(RegularTriangulationProp, TiesMatchCgal, ()) {
  const auto n = *rc::gen::inRange<std::size_t>(1, 80);
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const int before = failures();
  check_weighted(test::random_weighted(n, true, seed));
  RC_ASSERT(failures() == before);
}

TEST(RegularTriangulation, SweepReportsRedundantVertex) {
  // Three big overlapping discs and a small one in the middle, hidden by them.
  const std::vector<Disc> discs{{0, 0, 3}, {4, 0, 3}, {2, 3, 3}, {2, 1, 0.1}};
  const auto cg = verify::cgal_regular_triangulation(discs);
  ASSERT_EQ(cg.hidden, std::vector<std::uint32_t>{3});
  StaticGeometry g(discs);
  Tds tds;
  const BuildResult rs = build_sweep(tds, g);
  EXPECT_FALSE(rs.ok);
  EXPECT_NE(rs.error.find("not flippable"), std::string::npos) << rs.error;
  EXPECT_NE(rs.error.find('3'), std::string::npos) << rs.error;
  const BuildResult ri = build_incremental(tds, g);
  EXPECT_TRUE(ri.ok);
  EXPECT_EQ(ri.hidden, std::vector<VertexId>{3});
  EXPECT_EQ(check_valid(tds, g), "");
}

TEST(RegularTriangulation, SweepStopsOnManyRedundantVertices) {
  // Random overlapping discs: the sweep must end (ok or not) and never loop.
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto discs = test::random_weighted(300, false, seed);
    StaticGeometry g(discs);
    Tds tds;
    const auto cg = verify::cgal_regular_triangulation(discs);
    const BuildResult rs = build_sweep(tds, g);
    if (cg.hidden.empty()) {
      EXPECT_TRUE(rs.ok) << rs.error;
    } else {
      EXPECT_FALSE(rs.ok);
      EXPECT_FALSE(rs.error.empty());
    }
  }
}

TEST(RegularTriangulation, LowDimensions) {
  const std::vector<std::vector<Disc>> cases{
      {}, {{1, 1, 0.5}}, {{0, 0, 1}, {0, 0, 1}}, {{0, 0, 1}, {3, 0, 1}},
      {{0, 0, 1}, {3, 0, 1}, {6, 0, 1}, {9, 0, 2}}, {{0, 0, 1}, {0, 0, 2}, {0, 0, 1}},
      {{1, 1, 0.1}, {2, 2, 0.1}, {3, 3, 0.1}, {3, 3, 0.1}}};
  for (const auto& discs : cases) {
    StaticGeometry g(discs);
    Tds tds;
    const auto rs = build_sweep(tds, g);
    bool duplicates = false;
    for (std::size_t i = 0; i < discs.size(); ++i)
      for (std::size_t j = i + 1; j < discs.size(); ++j)
        duplicates |= discs[i].x == discs[j].x && discs[i].y == discs[j].y;
    if (duplicates) {  // the sweep needs distinct centres and says so
      EXPECT_FALSE(rs.ok);
      EXPECT_NE(rs.error.find("same centre"), std::string::npos) << rs.error;
    } else {
      EXPECT_TRUE(rs.ok);
      EXPECT_LT(rs.dimension, 2);
    }
    EXPECT_EQ(tds.num_faces(), 0u);
    const auto ri = build_incremental(tds, g);
    EXPECT_TRUE(ri.ok);
    EXPECT_LT(ri.dimension, 2);
    EXPECT_EQ(tds.num_faces(), 0u);
    EXPECT_TRUE(is_valid(tds, g));
  }
}

TEST(RegularTriangulation, EdgeConflictConventions) {
  // A square of four equal discs is co-power-circular: its diagonal is zero both ways.
  const std::vector<Disc> square{{0, 0, 0.1}, {1, 0, 0.1}, {1, 1, 0.1}, {0, 1, 0.1}};
  StaticGeometry g(square);
  Tds tds;
  ASSERT_TRUE(build_incremental(tds, g).ok);
  int diagonals = 0, spokes = 0, hull = 0;
  tds.for_each_edge([&](HalfEdge h) {
    const bool spoke = tds.origin(h) == kInfinite || tds.target(h) == kInfinite;
    const bool on_hull = tds.apex(h) == kInfinite || tds.apex(tds.twin(h)) == kInfinite;
    const Sign s = edge_conflict(tds, g, h);
    EXPECT_EQ(s, edge_conflict(tds, g, tds.twin(h)));  // symmetric in the half-edge
    if (spoke) { ++spokes; EXPECT_EQ(s, Sign::negative); }
    else if (on_hull) { ++hull; EXPECT_EQ(s, Sign::negative); }
    else {
      ++diagonals;
      EXPECT_EQ(s, Sign::zero);
      EXPECT_TRUE(is_flippable(tds, g, h));
    }
  });
  EXPECT_EQ(diagonals, 1);
  EXPECT_EQ(spokes, 4);
  EXPECT_EQ(hull, 4);

  // A hull vertex in the middle of a hull segment: redundant when heavy enough neighbours
  // hide it (spoke illegal), kept otherwise.
  for (double rmid : {0.1, 0.0}) {
    for (double rend : {0.1, 1.2}) {
      const std::vector<Disc> line{{0, 0, rend}, {1, 0, rmid}, {2, 0, rend}, {1, -2, 0.1}};
      StaticGeometry gl(line);
      Tds t;
      const auto r = build_incremental(t, gl);
      const auto cg = verify::cgal_regular_triangulation(line);
      std::vector<std::uint32_t> hidden(r.hidden.begin(), r.hidden.end());
      EXPECT_EQ(hidden, cg.hidden) << rmid << " " << rend;
      EXPECT_EQ(test::edges_of(t), cg.edges);
      EXPECT_EQ(check_valid(t, gl), "");
      // Put the middle vertex back by hand: the spoke at it must then be illegal iff CGAL
      // hides it, and the sweep (which keeps every vertex) must fail exactly then.
      Tds s;
      const auto rs = build_sweep(s, gl);
      EXPECT_EQ(rs.ok, cg.hidden.empty()) << rs.error;
    }
  }
}

}  // namespace
}  // namespace kinetri::triangulation
