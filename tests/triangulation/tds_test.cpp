// Tds local operations keep the combinatorial invariants; a flip done twice restores the
// edge set. Checked on small triangulations built by the constructions.
#include <gtest/gtest.h>

#include <sstream>

#include "triangulation/disc_sets.hpp"

namespace kinetri::triangulation {
namespace {

using test::Disc;

std::vector<Disc> some_discs(std::size_t n, std::uint64_t seed) {
  return test::random_nonoverlapping(n, 10, 0.2, seed);
}

TEST(Tds, FlipTwiceRestoresEdgeSet) {
  const auto discs = some_discs(60, 7);
  StaticGeometry g(discs);
  Tds tds;
  ASSERT_TRUE(build_incremental(tds, g).ok);
  const auto before = test::edges_of(tds);
  int flipped = 0;
  for (HalfEdge h = 0; h < 3 * tds.face_capacity(); ++h) {
    if (!tds.face_alive(face_of(h))) continue;
    const VertexId u = tds.origin(h), w = tds.target(h);
    const HalfEdge d = tds.flip(h);
    std::ostringstream why;
    ASSERT_TRUE(tds.is_valid(&why)) << why.str();
    EXPECT_NE(test::edges_of(tds), before);  // a flip changes the edge set
    tds.flip(d);
    ASSERT_TRUE(tds.is_valid(&why)) << why.str();
    ASSERT_EQ(test::edges_of(tds), before) << "flip twice at " << u << "-" << w;
    ++flipped;
  }
  EXPECT_GT(flipped, 100);
  EXPECT_TRUE(is_valid(tds, g));
}

TEST(Tds, FlipChangesGeometricLegality) {
  const auto discs = some_discs(40, 3);
  StaticGeometry g(discs);
  Tds tds;
  ASSERT_TRUE(build_sweep(tds, g).ok);
  // Flipping any strictly legal flippable interior edge makes the triangulation invalid.
  int tested = 0;
  tds.for_each_edge([&](HalfEdge h) {
    if (tested >= 10 || edge_conflict(tds, g, h) != Sign::negative || !is_flippable(tds, g, h)) return;
    if (tds.origin(h) == kInfinite || tds.target(h) == kInfinite) return;
    Tds copy = tds;
    copy.flip(h);
    std::ostringstream why;
    EXPECT_FALSE(is_valid(copy, g, &why));
    EXPECT_NE(why.str().find("illegal"), std::string::npos) << why.str();
    ++tested;
  });
  EXPECT_EQ(tested, 10);
}

TEST(Tds, SplitAndRemoveDegree3AreInverse) {
  const auto discs = some_discs(50, 11);
  // Build on the first 49 discs, then split every finite face with the last and remove it.
  std::vector<Disc> first(discs.begin(), discs.end() - 1);
  StaticGeometry g(first);
  Tds tds;
  ASSERT_TRUE(build_incremental(tds, g).ok);
  tds.resize_vertex_slots(discs.size());
  const auto before = test::edges_of(tds);
  const VertexId p = static_cast<VertexId>(discs.size() - 1);
  int count = 0;
  for (FaceId f = 0; f < tds.face_capacity(); ++f) {
    if (!tds.face_alive(f)) continue;
    const auto faces_before = tds.num_faces();
    tds.split_face(f, p);
    std::ostringstream why;
    ASSERT_TRUE(tds.is_valid(&why)) << why.str();
    ASSERT_EQ(tds.degree(p), 3);
    ASSERT_EQ(tds.num_faces(), faces_before + 2);
    tds.remove_degree_3(p);
    ASSERT_TRUE(tds.is_valid(&why)) << why.str();
    ASSERT_FALSE(tds.contains(p));
    ASSERT_EQ(test::edges_of(tds), before);
    ++count;
  }
  EXPECT_GT(count, 50);
}

TEST(Tds, ReplaceVertexRenames) {
  const auto discs = some_discs(30, 5);
  StaticGeometry g(discs);
  Tds tds;
  ASSERT_TRUE(build_incremental(tds, g).ok);
  tds.resize_vertex_slots(31);
  const int deg = tds.degree(4);
  tds.replace_vertex(4, 30);
  std::ostringstream why;
  EXPECT_TRUE(tds.is_valid(&why)) << why.str();
  EXPECT_FALSE(tds.contains(4));
  EXPECT_EQ(tds.degree(30), deg);
}

TEST(Tds, IsValidDetectsBrokenTwin) {
  const auto discs = some_discs(20, 2);
  StaticGeometry g(discs);
  Tds tds;
  ASSERT_TRUE(build_incremental(tds, g).ok);
  tds.link(0, 4);  // two half-edges that are not reversed copies of each other
  std::ostringstream why;
  EXPECT_FALSE(tds.is_valid(&why));
  EXPECT_FALSE(why.str().empty());
}

}  // namespace
}  // namespace kinetri::triangulation
