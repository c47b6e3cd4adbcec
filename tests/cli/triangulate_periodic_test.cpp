// `kinetri triangulate` on periodic scenes (docs/periodic.md): the engine's triangulation
// of the torus (a cylinder's walled direction padded), valid by the exact torus check,
// agreeing with CGAL's triangulation of the 3 x 3 copies (--check), Euler's relation on the
// torus (E = 3N, F = 2N), and a picture whose edges across the seam are drawn from both
// ends in their own group; --method sweep and scenes the torus construction cannot take
// are refused with exit 2 and a message naming the file and the "periodic" field.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "cli/run_command.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri {
namespace {

namespace fs = std::filesystem;
using testing::summary_field;
const fs::path kScenes = fs::path(KINETRI_SOURCE_DIR) / "data" / "scenes";

/// Lines of the SVG group with this id (-1 if there is no such group).
long lines_in_group(const std::string& svg, const std::string& id) {
  const std::size_t at = svg.find("<g id=\"" + id + "\"");
  if (at == std::string::npos) return -1;
  const std::size_t end = svg.find("</g>", at);
  long n = 0;
  for (std::size_t p = svg.find("<line ", at); p != std::string::npos && p < end; p = svg.find("<line ", p + 1)) ++n;
  return n;
}

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("kinetri-tri-periodic-" + std::to_string(::getpid()) + "-" + name);
}

struct Summary {
  long discs, edges, faces, seam, padded;
};

Summary expect_valid_torus(const fs::path& file, long n, bool cylinder) {
  const fs::path svg = temp(file.stem().string() + ".svg");
  fs::remove(svg);
  const auto r = testing::run_kinetri("triangulate '" + file.string() + "' --check --svg '" + svg.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("method    periodic"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("valid     yes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cgal      agrees"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(cylinder ? "padded to" : "torus"), std::string::npos) << r.out;
  Summary s{summary_field(r.out, "discs"), summary_field(r.out, "edges"), summary_field(r.out, "faces"),
            summary_field(r.out, "seam"), 0};
  std::smatch m;
  if (std::regex_search(r.out, m, std::regex("\\(([0-9]+) across the padded seam\\)"))) s.padded = std::stol(m[1]);
  EXPECT_EQ(s.discs, n);
  EXPECT_EQ(summary_field(r.out, "vertices"), n);
  EXPECT_EQ(summary_field(r.out, "hidden"), 0);
  // Euler on the torus: V - E + F = 0 with 3F = 2E.
  EXPECT_EQ(s.edges, 3 * n) << r.out;
  EXPECT_EQ(s.faces, 2 * n) << r.out;
  EXPECT_GT(s.seam, 0) << r.out;
  EXPECT_EQ(s.padded > 0, cylinder) << r.out;
  const std::string pic = testing::read_all(svg);
  std::size_t circles = 0;
  for (auto p = pic.find("<circle "); p != std::string::npos; p = pic.find("<circle ", p + 1)) ++circles;
  EXPECT_EQ(static_cast<long>(circles), n);
  // Edges inside the box once; each across a seam from both of its ends, clipped to the box.
  EXPECT_EQ(lines_in_group(pic, "edges"), s.edges - s.seam);
  EXPECT_EQ(lines_in_group(pic, "seam"), 2 * (s.seam - s.padded));
  EXPECT_EQ(lines_in_group(pic, "padded-seam"), cylinder ? 2 * s.padded : -1);
  EXPECT_NE(pic.find("clip-path=\"url(#torus-box)\""), std::string::npos);
  EXPECT_EQ(lines_in_group(pic, "hull"), -1);  // the torus has no hull
  fs::remove(svg);
  return s;
}

TEST(TriangulatePeriodic, ShippedScenes) {
  for (const char* name : {"periodic-gas-1024", "periodic-gas-1024-phi0.3", "periodic-x-channel"}) {
    const fs::path file = kScenes / (std::string(name) + ".json");
    auto sc = scene::read_scene(file);
    ASSERT_TRUE(sc.ok()) << name;
    ASSERT_TRUE(sc.value().periodic_x || sc.value().periodic_y) << name;
    const bool cylinder = sc.value().periodic_x != sc.value().periodic_y;
    expect_valid_torus(file, static_cast<long>(sc.value().discs.size()), cylinder);
  }
}

/// A 5 x 5 jittered grid of discs of radius r in a unit box shifted so that a column and a
/// row straddle the seams (centre 0.98, radius 0.05); periodic as given.
fs::path small_scene(const std::string& name, const std::string& periodic, double r = 0.05) {
  std::ostringstream s;
  s << R"({"kinetri_scene": 1, "name": ")" << name << R"(", "box": {"width": 1, "height": 1}, "periodic": )"
    << periodic << R"(, "discs": [)";
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      const bool x_wraps = periodic.find("\"x\"") != std::string::npos;
      const bool y_wraps = periodic.find("\"y\"") != std::string::npos;
      const double x = (x_wraps ? 0.18 : 0.1) + 0.2 * i + 0.01 * ((7 * i + 3 * j) % 5) / 5;
      const double y = (y_wraps ? 0.18 : 0.1) + 0.2 * j + 0.01 * ((3 * i + 2 * j) % 5) / 5;
      s << (i + j ? ", " : "") << R"({"x": )" << (x >= 1 ? x - 1 : x) << R"(, "y": )" << (y >= 1 ? y - 1 : y)
        << R"(, "r": )" << r << "}";
    }
  s << "]}";
  const fs::path file = temp(name + ".json");
  std::ofstream(file) << s.str();
  return file;
}

TEST(TriangulatePeriodic, SmallScenesWithDiscsOnTheSeam) {
  const fs::path torus = small_scene("torus", R"({"x": true, "y": true})");
  const Summary t = expect_valid_torus(torus, 25, false);
  // Five columns and five rows: at least the edges of the straddling column and row to
  // their neighbours through the seam.
  EXPECT_GE(t.seam, 10);
  const fs::path channel = small_scene("channel", R"({"x": true})");
  expect_valid_torus(channel, 25, true);
  const fs::path column = small_scene("column", R"({"y": true})");
  expect_valid_torus(column, 25, true);
  for (const auto& f : {torus, channel, column}) fs::remove(f);
}

TEST(TriangulatePeriodic, SweepIsRefusedNamingTheField) {
  const fs::path file = kScenes / "periodic-gas-1024.json";
  const auto r = testing::run_kinetri("triangulate '" + file.string() + "' --method sweep --svg ''");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find(file.string() + ": periodic:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--method sweep"), std::string::npos) << r.err;
}

TEST(TriangulatePeriodic, TooSparseSceneIsRefusedNamingTheField) {
  // Five small discs in a corner of the torus: power circles wider than the 3 x 3 copies.
  const fs::path file = temp("sparse.json");
  std::ofstream(file) << R"({"kinetri_scene": 1, "box": {"width": 1, "height": 1}, "periodic": {"x": true, "y": true},
    "discs": [{"x": 0.1, "y": 0.1, "r": 0.01}, {"x": 0.13, "y": 0.12, "r": 0.01}, {"x": 0.16, "y": 0.1, "r": 0.01},
              {"x": 0.19, "y": 0.12, "r": 0.01}, {"x": 0.22, "y": 0.1, "r": 0.01}]})";
  const fs::path svg = temp("sparse.svg");
  const auto r = testing::run_kinetri("triangulate '" + file.string() + "' --svg '" + svg.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(file.string() + ": periodic:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("too small or sparse"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(svg));
  fs::remove(file);
}

}  // namespace
}  // namespace kinetri
