// The scene reader: values and defaults of valid scenes, the exact containment and overlap
// decisions (cases where plain double arithmetic gets them wrong), message format, speed.
#include "kinetri/scene/reader.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "kinetri/number/types.hpp"
#include "kinetri/scene/exact_checks.hpp"

namespace kinetri::scene {
namespace {

const std::string kData = std::string(KINETRI_SOURCE_DIR) + "/data/";

std::string box_with(const std::string& extra) {
  return R"({"kinetri_scene": 1, "box": {"width": 1, "height": 1})" + extra + "}";
}

SceneError expect_error(const std::string& text) {
  auto r = parse_scene(text, "t.json");
  EXPECT_FALSE(r.ok()) << text;
  return r.ok() ? SceneError{} : r.error();
}

TEST(SceneReader, ReadsTheDefaultScene) {
  auto r = read_scene(kData + "scenes/default.json");
  ASSERT_TRUE(r.ok()) << r.error().format();
  const Scene& s = r.value();
  EXPECT_EQ(s.name, "default");
  EXPECT_EQ(s.discs.size(), 203u);
  EXPECT_EQ(s.origins.size(), s.discs.size());
  EXPECT_EQ(s.gravity_y, -9.81);
  EXPECT_EQ(s.restitution, 1.0);  // elastic until the TC model exists
  EXPECT_EQ(origin_path(s.origins[2]), "discs[2]");
  EXPECT_EQ(origin_path(s.origins[3]), "generators[0][0]");
  EXPECT_EQ(origin_path(s.origins[202]), "generators[1][99]");
  // Layers: generator 0 fills y in [0, 0.35] in red, generator 1 [0.35, 0.7] in blue.
  for (std::size_t i = 3; i < s.discs.size(); ++i) {
    const auto& d = s.discs[i];
    const bool lower = s.origins[i].generator == 0;
    EXPECT_EQ(d.colour, lower ? 0xc03030u : 0x3060c0u);
    EXPECT_GE(d.y - d.r, lower ? 0.0 : 0.35);
    EXPECT_LE(d.y + d.r, lower ? 0.35 : 0.70);
    EXPECT_TRUE(d.r >= 0.012 && d.r <= 0.025) << d.r;
    EXPECT_DOUBLE_EQ(d.mass, 26.0 * std::numbers::pi * d.r * d.r);
  }
}

TEST(SceneReader, DefaultsAndMass) {
  auto r = parse_scene(box_with(R"(, "discs": [{"x": 0.5, "y": 0.5, "r": 0.1},
      {"x": 0.2, "y": 0.2, "r": 0.05, "mass": 3, "v": [1, -2], "w": 4, "colour": "red"}])"),
                       "t.json");
  ASSERT_TRUE(r.ok()) << r.error().format();
  const Scene& s = r.value();
  EXPECT_EQ(s.gravity_x, 0.0);
  EXPECT_EQ(s.gravity_y, 0.0);
  EXPECT_EQ(s.restitution, 1.0);
  EXPECT_EQ(s.discs[0].mass, std::numbers::pi * 0.1 * 0.1);  // default density 1 kg/m^2
  EXPECT_EQ(s.discs[0].vx, 0.0);
  EXPECT_EQ(s.discs[1].mass, 3.0);
  EXPECT_EQ(s.discs[1].vy, -2.0);
  EXPECT_EQ(s.discs[1].w, 4.0);
  EXPECT_EQ(s.discs[1].colour, 0xc03030u);
}

TEST(SceneReader, MessageFormatNamesFileAndPath) {
  const SceneError e = expect_error(box_with(R"(, "discs": [{"x": 0.5, "y": 0.5, "r": 0.1},
      {"x": 0.2, "y": 0.2, "r": -1}])"));
  EXPECT_EQ(e.format(), "t.json: discs[1].r: radius must be positive and finite (got -1)");
}

TEST(SceneReader, SyntaxErrorGivesLine) {
  const SceneError e = expect_error("{\n\"kinetri_scene\": 1,\n\"box\": {\"width\": 1,, \"height\": 1}}");
  EXPECT_EQ(e.path, "line 3, column 20") << e.format();
}

TEST(SceneReader, OverflowingLiteralIsRejectedWithItsLine) {
  const SceneError e = expect_error(box_with(",\n\"discs\": [{\"x\": 0.5, \"y\": -1e999, \"r\": 0.1}]"));
  EXPECT_EQ(e.path, "line 2, column 27") << e.format();
  EXPECT_NE(e.message.find("1e999"), std::string::npos);
}

TEST(SceneReader, UnknownKeysAreErrorsWithASuggestion) {
  EXPECT_EQ(expect_error(box_with(R"(, "restitusion": 0.5)")).format(),
            "t.json: restitusion: unknown key 'restitusion' (did you mean 'restitution'?)");
  const SceneError e = expect_error(box_with(R"(, "zzzzzzzz": 1)"));
  EXPECT_NE(e.message.find("known keys"), std::string::npos) << e.message;
}

TEST(SceneReader, TypesAndRanges) {
  EXPECT_EQ(expect_error(box_with(R"(, "seed": 1.5)")).path, "seed");
  EXPECT_EQ(expect_error(box_with(R"(, "gravity": [0, "down"])")).path, "gravity[1]");
  EXPECT_EQ(expect_error(box_with(R"(, "restitution": -0.1)")).path, "restitution");
  EXPECT_EQ(expect_error(box_with(R"(, "name": 3)")).path, "name");
  EXPECT_EQ(expect_error(box_with(R"(, "discs": [{"x": 0.5, "y": 0.5, "r": 0.1, "density": -1}])")).path,
            "discs[0].density");
  EXPECT_EQ(expect_error(R"({"kinetri_scene": 1, "box": {"width": 1e-300, "height": 1e300}})").path, "box");
  EXPECT_EQ(expect_error(R"({"kinetri_scene": "1", "box": {"width": 1, "height": 1}})").path, "kinetri_scene");
  EXPECT_EQ(expect_error(box_with(R"(, "generators": [{"type": "grid", "rows": 2, "cols": 2, "origin": [0.1, 0.1], "spacing": 0, "radius": 0.01}])")).path,
            "generators[0].spacing");
  EXPECT_EQ(expect_error(box_with(R"(, "generators": [{"type": "ring", "count": 4, "centre": [0.5, 0.5], "ring_radius": 0.3}])")).path,
            "generators[0].radius");
}

// parse_scene's max_discs (the fuzz target's limit) applies to listed discs, to a
// generator's count and to the scene's total, with the usual file, path and message; the
// reader's own limit is 10 million and cannot be raised.
TEST(SceneReader, LowerDiscLimitNamesTheField) {
  const std::string listed = box_with(R"(, "discs": [{"x": 0.2, "y": 0.5, "r": 0.1}, {"x": 0.7, "y": 0.5, "r": 0.1}])");
  EXPECT_TRUE(parse_scene(listed, "t", std::nullopt, 2).ok());
  auto r = parse_scene(listed, "t", std::nullopt, 1);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().path, "discs");
  EXPECT_EQ(r.error().format(), "t: discs: too many discs (2 > 1)");
  const std::string gen = box_with(R"(, "generators": [{"type": "random", "count": 5, "radius": 0.01}])");
  EXPECT_TRUE(parse_scene(gen, "t", std::nullopt, 5).ok());
  r = parse_scene(gen, "t", std::nullopt, 4);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().path, "generators[0].count");
  const std::string both = box_with(R"(, "discs": [{"x": 0.5, "y": 0.5, "r": 0.1}],
      "generators": [{"type": "random", "count": 3, "radius": 0.01}])");
  r = parse_scene(both, "t", std::nullopt, 3);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().path, "generators[0]");
  EXPECT_NE(r.error().message.find("(4 > 3)"), std::string::npos) << r.error().message;
  r = parse_scene(box_with(R"(, "generators": [{"type": "random", "count": 10000001, "radius": 1e-6}])"), "t",
                  std::nullopt, std::uint64_t{1} << 40);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().path, "generators[0].count");
}

TEST(SceneReader, DuplicateKeysAreErrors) {
  EXPECT_EQ(expect_error(box_with(R"(, "discs": [{"x": 0.5, "y": 0.5, "r": 0.1, "r": 0.2}])")).message,
            "duplicate key 'r' in an object (JSON keeps only one)");
  // The same key in different objects is fine.
  EXPECT_TRUE(parse_scene(box_with(R"(, "discs": [{"x": 0.2, "y": 0.5, "r": 0.1}, {"x": 0.7, "y": 0.5, "r": 0.1}])"), "t").ok());
}

TEST(SceneReader, EmptyMissingAndDirectory) {
  EXPECT_EQ(expect_error("  \n").message.substr(0, 10), "empty file");
  auto r = read_scene(kData + "does-not-exist.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().format(), kData + "does-not-exist.json: no such file");
  auto d = read_scene(kData + "scenes");
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().message.find("directory"), std::string::npos);
}

TEST(SceneReader, TouchingIsAllowed) {
  // Touching each other exactly (0.25 + 0.25 = 0.75 - 0.25) and the walls exactly.
  auto r = parse_scene(box_with(R"(, "discs": [{"x": 0.25, "y": 0.5, "r": 0.25}, {"x": 0.75, "y": 0.5, "r": 0.25},
      {"x": 0.125, "y": 0.875, "r": 0.125}])"), "t.json");
  EXPECT_TRUE(r.ok()) << r.error().format();
  // 0.9 + 0.1 rounds to 1.0, but the doubles nearest 0.9 and 0.1 add up to more than 1.
  ASSERT_EQ(0.9 + 0.1, 1.0);
  EXPECT_EQ(expect_error(box_with(R"(, "discs": [{"x": 0.1, "y": 0.9, "r": 0.1}])")).path, "discs[0]");
}

TEST(SceneReader, ContainmentIsExactWhereDoubleRoundsInside) {
  const double x = 0.5, r = 0.5000000000000001;
  ASSERT_EQ(x + r, 1.0);  // the naive double test would accept this disc
  EXPECT_FALSE(inside_rect(x, 0.5, r, 0, 0, 1, 1));
  EXPECT_EQ(expect_error(box_with(R"(, "discs": [{"x": 0.5, "y": 0.5, "r": 0.5000000000000001}])")).path,
            "discs[0]");
}

TEST(SceneReader, OverlapIsExactWhereDoubleSaysTouching) {
  const double xa = 0.247, ra = 0.1, xb = 0.421, rb = 0.074;
  ASSERT_LE((ra + rb) * (ra + rb), (xa - xb) * (xa - xb));  // double: no overlap
  EXPECT_TRUE(discs_overlap(xa, 0.5, ra, xb, 0.5, rb));
  const SceneError e = expect_error(box_with(R"(, "discs": [{"x": 0.247, "y": 0.5, "r": 0.1}, {"x": 0.421, "y": 0.5, "r": 0.074}])"));
  EXPECT_EQ(e.path, "discs[0] and discs[1]");
  EXPECT_NE(e.message.find("1.39e-17 m"), std::string::npos) << e.message;
}

// Exact reference for the two checks.
bool overlap_exact(double xa, double ya, double ra, double xb, double yb, double rb) {
  using number::Rational;
  const Rational dx = Rational(xa) - Rational(xb), dy = Rational(ya) - Rational(yb), s = Rational(ra) + Rational(rb);
  return s * s > dx * dx + dy * dy;
}

RC_GTEST_PROP(SceneReaderProp, OverlapMatchesRationalNearContact, ()) {
  // Pairs at distance ra + rb plus a few ulps, in random directions and scales: the
  // region where the filter must hand over to exact arithmetic.
  const double scale = std::ldexp(1.0, *rc::gen::inRange(-30, 30));
  const double xa = scale * *rc::gen::inRange(0, 1000000) / 1e6, ya = scale * *rc::gen::inRange(0, 1000000) / 1e6;
  const double ra = scale * (1 + *rc::gen::inRange(0, 1000000)) / 1e7, rb = scale * (1 + *rc::gen::inRange(0, 1000000)) / 1e7;
  const double ang = *rc::gen::inRange(0, 6283) / 1000.0;
  double xb = xa + (ra + rb) * std::cos(ang), yb = ya + (ra + rb) * std::sin(ang);
  const int kx = *rc::gen::inRange(-4, 5), ky = *rc::gen::inRange(-4, 5);
  for (int i = 0; i < std::abs(kx); ++i) xb = std::nextafter(xb, kx > 0 ? INFINITY : -INFINITY);
  for (int i = 0; i < std::abs(ky); ++i) yb = std::nextafter(yb, ky > 0 ? INFINITY : -INFINITY);
  RC_ASSERT(discs_overlap(xa, ya, ra, xb, yb, rb) == overlap_exact(xa, ya, ra, xb, yb, rb));
  RC_ASSERT(discs_overlap(xb, yb, rb, xa, ya, ra) == overlap_exact(xa, ya, ra, xb, yb, rb));
}

RC_GTEST_PROP(SceneReaderProp, ContainmentMatchesRational, ()) {
  using number::Rational;
  const double W = *rc::gen::inRange(1, 1000) / 7.0;
  const double r = *rc::gen::inRange(1, 1000000) * W / 4e6;
  double x = W - r;
  const int k = *rc::gen::inRange(-3, 4);
  for (int i = 0; i < std::abs(k); ++i) x = std::nextafter(x, k > 0 ? INFINITY : -INFINITY);
  const bool exact = Rational(x) + Rational(r) <= Rational(W) && Rational(x) - Rational(r) >= 0;
  RC_ASSERT(inside_rect(x, W / 2, r, 0, 0, W, W) == exact);
}

TEST(SceneReader, HundredThousandJitteredDiscsValidate) {
  Scene s;
  s.width = s.height = 1;
  const int n = 316;  // 316^2 ~ 1e5 discs, jittered grid, touching neighbours allowed
  const double h = 1.0 / n, r = 0.45 * h;
  std::uint64_t state = 12345;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      const double jit = 0.04 * h * (static_cast<double>(state >> 11) * 0x1p-53 - 0.5);
      s.discs.push_back({(i + 0.5) * h + jit, (j + 0.5) * h - jit, r, 1, 0, 0, 0, 0});
      s.origins.push_back({-1, static_cast<std::uint32_t>(s.discs.size() - 1)});
    }
  const auto t0 = std::chrono::steady_clock::now();
  auto ok = validate_discs(s, "grid");
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(ok.ok()) << ok.error().format();
  // The time is printed, not asserted: timed assertions flake on a shared machine.
  std::printf("validate_discs, %zu discs: %.3f s\n", s.discs.size(), secs);
  // One disc moved onto its neighbour must be found, named by both paths.
  s.discs[50000].x = s.discs[50001].x - 1.5 * r;
  auto bad = validate_discs(s, "grid");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().path, "discs[50000] and discs[50001]");
}

TEST(SceneReader, HundredThousandDiscFileParsesAndValidates) {
  std::string text = R"({"kinetri_scene": 1, "box": {"width": 1, "height": 1}, "discs": [)";
  const int n = 316;
  const double h = 0x1p-9;  // binary spacing: neighbours touch exactly, every pair is a tie
  char buf[128];
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      std::snprintf(buf, sizeof buf, "%s{\"x\": %.17g, \"y\": %.17g, \"r\": %.17g}", i + j ? ", " : "",
                    (i + 0.5) * h, (j + 0.5) * h, 0.5 * h);  // touching neighbours: exact ties
      text += buf;
    }
  text += "]}";
  const auto t0 = std::chrono::steady_clock::now();
  auto r = parse_scene(text, "big.json");
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(r.ok()) << r.error().format();
  EXPECT_EQ(r.value().discs.size(), 99856u);  // time printed below, not asserted
  const std::uint64_t before = exact_check_fallbacks();
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_TRUE(validate_discs(r.value(), "big.json").ok());
  const double vsecs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  std::printf("parse_scene, 99856 discs (%zu bytes): %.3f s, of which validation %.3f s (%llu rational)\n",
              text.size(), secs, vsecs, static_cast<unsigned long long>(exact_check_fallbacks() - before));
}

}  // namespace
}  // namespace kinetri::scene
