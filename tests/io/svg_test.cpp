// SVG output and atomic writes: what the picture contains (one circle per disc, the
// y flip, the requested edges), XML escaping, and that writes replace files whole.
#include "kinetri/io/svg.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "kinetri/io/atomic_file.hpp"

namespace kinetri::io {
namespace {

namespace fs = std::filesystem;

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

scene::Scene three_discs() {
  scene::Scene s;
  s.name = "a<b & \"c\"";
  s.width = 2;
  s.height = 1;
  s.discs = {{0.5, 0.25, 0.1, 1, 0, 0, 0, 0xc03030}, {1.5, 0.5, 0.2, 1, 0, 0, 0, 0x3060c0},
             {1.0, 0.8, 0.1, 1, 0, 0, 0, 0x30a040}};
  return s;
}

TEST(Svg, DrawsEveryDiscTheBoxAndTheFlip) {
  const std::string svg = render_svg(three_discs());
  EXPECT_EQ(count(svg, "<circle "), 3u);
  EXPECT_NE(svg.find("<circle cx=\"0.5\" cy=\"0.25\" r=\"0.1\" fill=\"#c03030\"/>"), std::string::npos) << svg;
  EXPECT_NE(svg.find("fill=\"#3060c0\""), std::string::npos);
  EXPECT_NE(svg.find("viewBox=\"-0.04 -0.04 2.08 1.08\""), std::string::npos) << svg;
  // y up: (x, y) -> (x, H - y) with H = 1.
  EXPECT_NE(svg.find("transform=\"matrix(1 0 0 -1 0 1)\""), std::string::npos);
  EXPECT_NE(svg.find("<rect id=\"box\" x=\"0\" y=\"0\" width=\"2\" height=\"1\""), std::string::npos);
  EXPECT_NE(svg.find("width=\"800\""), std::string::npos);  // longer side in pixels
  EXPECT_EQ(count(svg, "<line "), 0u);
  EXPECT_NE(svg.find("<title>a&lt;b &amp; &quot;c&quot;</title>"), std::string::npos);
}

TEST(Svg, DrawsEdgesAndHull) {
  SvgOptions o;
  o.edges = {{0, 1}, {1, 2}, {0, 2}};
  o.hull = {{0, 1}, {1, 2}, {0, 2}};
  const std::string svg = render_svg(three_discs(), o);
  EXPECT_EQ(count(svg, "<line "), 6u);
  EXPECT_NE(svg.find("<line x1=\"0.5\" y1=\"0.25\" x2=\"1.5\" y2=\"0.5\"/>"), std::string::npos);
  EXPECT_NE(svg.find("id=\"hull\""), std::string::npos);
  // Edge strokes stay thinner than the smallest disc.
  EXPECT_NE(svg.find("stroke-width=\"0.0025\""), std::string::npos) << svg;
}

TEST(AtomicWrite, WritesReplacesAndLeavesNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / ("kinetri-io-test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path f = dir / "sub" / "x.svg";
  ASSERT_EQ(atomic_write(f, "first"), "");  // creates the missing directories
  EXPECT_EQ(slurp(f), "first");
  ASSERT_EQ(atomic_write(f, "second, longer"), "");
  EXPECT_EQ(slurp(f), "second, longer");
  EXPECT_FALSE(fs::exists(f.string() + ".tmp"));
  // A parent that is a file: a message naming it, and the file untouched.
  const std::string err = atomic_write(f / "child", "z");
  EXPECT_NE(err.find(f.string()), std::string::npos) << err;
  EXPECT_EQ(slurp(f), "second, longer");
  fs::remove_all(dir);
}

TEST(AtomicWrite, SvgFileMatchesRender) {
  const fs::path f = fs::temp_directory_path() / ("kinetri-svg-" + std::to_string(::getpid()) + ".svg");
  ASSERT_EQ(write_svg(f.string(), three_discs()), "");
  EXPECT_EQ(slurp(f), render_svg(three_discs()));
  fs::remove(f);
}

}  // namespace
}  // namespace kinetri::io
