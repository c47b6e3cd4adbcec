// `kinetri triangulate` on the shipped scenes: exit 0, a valid triangulation that agrees
// with CGAL (--check), both constructions, the summary's numbers, and the SVG file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "cli/run_command.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri {
namespace {

namespace fs = std::filesystem;
using testing::summary_field;
const fs::path kScenes = fs::path(KINETRI_SOURCE_DIR) / "data" / "scenes";

struct Case {
  std::string scene, method;
};

class Triangulate : public ::testing::TestWithParam<Case> {};

TEST_P(Triangulate, ValidAgreesWithCgalAndDraws) {
  const auto& [name, method] = GetParam();
  const fs::path file = kScenes / (name + ".json");
  const fs::path svg = fs::temp_directory_path() / ("kinetri-tri-" + std::to_string(::getpid()) + "-" + name + "-" + method + ".svg");
  fs::remove(svg);
  const auto r = testing::run_kinetri("triangulate '" + file.string() + "' --check --method " + method + " --svg '" + svg.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("valid     yes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cgal      agrees"), std::string::npos) << r.out;
  auto sc = scene::read_scene(file);
  ASSERT_TRUE(sc.ok());
  const long n = static_cast<long>(sc.value().discs.size());
  EXPECT_EQ(summary_field(r.out, "discs"), n);
  EXPECT_EQ(summary_field(r.out, "vertices"), n);  // non-overlapping discs: none is hidden
  EXPECT_EQ(summary_field(r.out, "hidden"), 0);
  // Euler for a triangulation of n points with h on the hull (no hidden point):
  // edges = 3n - 3 - h, when the hull counts every collinear boundary point.
  EXPECT_EQ(summary_field(r.out, "edges"), 3 * n - 3 - summary_field(r.out, "hull")) << r.out;
  const std::string pic = testing::read_all(svg);
  std::size_t circles = 0;
  for (auto p = pic.find("<circle "); p != std::string::npos; p = pic.find("<circle ", p + 1)) ++circles;
  EXPECT_EQ(static_cast<long>(circles), n);
  EXPECT_NE(pic.find("id=\"edges\""), std::string::npos);
  fs::remove(svg);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Triangulate,
                         ::testing::Values(Case{"default", "incremental"}, Case{"default", "sweep"},
                                           Case{"gas-1024", "incremental"}, Case{"gas-1024", "sweep"},
                                           Case{"grid", "incremental"}, Case{"grid", "sweep"},
                                           Case{"ring", "incremental"}, Case{"ring", "sweep"}),
                         [](const auto& info) {
                           std::string n = info.param.scene + "_" + info.param.method;
                           for (auto& c : n) if (c == '-') c = '_';
                           return n;
                         });

TEST(TriangulateCli, QuietPrintsNothing) {
  const auto svg = fs::temp_directory_path() / ("kinetri-quiet-" + std::to_string(::getpid()) + ".svg");
  const auto r = testing::run_kinetri("triangulate '" + (kScenes / "ring.json").string() + "' --quiet --svg '" + svg.string() + "'");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(fs::exists(svg));
  fs::remove(svg);
}

TEST(TriangulateCli, CollinearAndTinyScenesAgreeWithCgal) {
  // Fewer than three discs, or all centres on a line: no 2-D triangulation, the edges
  // are the chain along the line, and CGAL reports the same dimension and edges.
  for (int n : {0, 1, 2, 5}) {
    const fs::path f = fs::temp_directory_path() / ("kinetri-line-" + std::to_string(::getpid()) + ".json");
    std::string text = R"({"kinetri_scene": 1, "box": {"width": 1, "height": 1}, "discs": [)";
    for (int i = 0; i < n; ++i)
      text += (i ? ", " : "") + std::string(R"({"x": )") + std::to_string(0.1 + 0.2 * i) + R"(, "y": 0.5, "r": 0.05})";
    text += "]}";
    { std::ofstream(f) << text; }
    const auto r = testing::run_kinetri("triangulate '" + f.string() + "' --check --svg ''");
    EXPECT_EQ(r.exit_code, 0) << n << "\n" << r.out << r.err;
    EXPECT_EQ(summary_field(r.out, "edges"), std::max(0, n - 1)) << r.out;
    EXPECT_EQ(summary_field(r.out, "vertices"), n) << r.out;
    EXPECT_NE(r.out.find("cgal      agrees"), std::string::npos) << r.out;
    fs::remove(f);
  }
}

}  // namespace
}  // namespace kinetri
