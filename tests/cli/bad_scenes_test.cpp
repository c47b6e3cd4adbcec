// Every malformed scene in data/bad is rejected by `kinetri triangulate` with exit code 2
// and one line that names the file, the JSON path (or line) of the problem and the
// problem itself. Files too big to commit are generated here.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>

#include "cli/run_command.hpp"

namespace kinetri {
namespace {

namespace fs = std::filesystem;
const fs::path kBad = fs::path(KINETRI_SOURCE_DIR) / "data" / "bad";

struct Expected {
  std::string path;     // the exact "FILE: PATH: " location ("" for file-level errors)
  std::string problem;  // a fragment the message must contain
};

const std::map<std::string, Expected>& expected() {
  static const std::map<std::string, Expected> m = {
      {"absurd_radius.json", {"discs[0].density", "is not positive and finite"}},
      {"bad_colour.json", {"discs[0].colour", "colour must be #rrggbb"}},
      {"beta0_range.json", {"contacts[1].beta0", "must be in [-1, 1] (got 2)"}},
      {"box_aspect.json", {"box", "aspect ratio"}},
      {"box_zero_width.json", {"box.width", "must be positive"}},
      {"contact_between_one.json", {"contacts[0].between", "two material names"}},
      {"contact_duplicate_pair.json", {"contacts[1].between", "already given by contacts[0]"}},
      {"contact_restitution_range.json", {"contacts[0].restitution", "must be in [0, 1] (got 1.5)"}},
      {"deep_nesting.json", {"discs[0]", "must be an object"}},
      {"density_and_mass.json", {"discs[0].mass", "not both"}},
      {"discs_not_array.json", {"discs", "must be an array"}},
      {"duplicate_key.json", {"", "duplicate key 'r'"}},
      {"empty.json", {"", "empty file"}},
      {"friction_negative.json", {"friction", "must be >= 0 (got -0.1)"}},
      {"friction_string.json", {"friction", "must be a number (got a string)"}},
      {"gas_too_dense.json", {"generators[0]", "cannot hold 1000 discs"}},
      {"gravity_length.json", {"gravity", "array of 2 numbers"}},
      {"grid_radius_range_bad.json", {"generators[0].radius", "0 < rmin <= rmax"}},
      {"huge_integer_digits.json", {"line 2, column 10", "overflows a double"}},
      {"huge_number_inf.json", {"line 2, column 18", "number 1e999 overflows a double"}},
      {"infinity_literal.json", {"line 2, column 28", "invalid literal"}},
      {"integer_not_exact.json", {"box.width", "not exactly representable"}},
      {"layers_and_colour.json", {"generators[0].layers", "colour or layers, not both"}},
      {"layers_zero_bands.json", {"generators[0].layers.bands", "between 1 and"}},
      {"material_bulk_without_thickness.json", {"materials.glass.thickness", "needs the discs' thickness"}},
      {"material_negative_density.json", {"materials.glass.density", "must be positive"}},
      {"missing_box.json", {"box", "missing required field"}},
      {"missing_field.json", {"discs[0].x", "missing required field"}},
      {"missing_version.json", {"kinetri_scene", "missing required field"}},
      {"nan_literal.json", {"line 2, column 17", "invalid literal"}},
      {"nan_string.json", {"discs[0].x", "JSON has no NaN"}},
      {"negative_mass.json", {"discs[0].mass", "must be positive"}},
      {"negative_radius.json", {"discs[1].r", "radius must be positive"}},
      {"negative_seed.json", {"seed", "non-negative integer"}},
      {"negative_tc.json", {"tc", "must be >= 0"}},
      {"not_an_object.json", {"", "must be a JSON object"}},
      {"not_utf8.json", {"line 3, column 16", "ill-formed UTF-8"}},
      {"oscillation_missing_frequency.json", {"walls.bottom.normal.frequency", "missing required field"}},
      {"oscillation_overflow.json", {"walls.bottom.normal.frequency", "overflows a double"}},
      {"outside_box.json", {"discs[1]", "is not inside the box"}},
      {"outside_box_rounding.json", {"discs[0]", "is not inside the box"}},
      {"outside_displaced_wall.json", {"discs[0]", "[0.05, 1] (the walls at t = 0"}},
      {"overlap.json", {"discs[0] and discs[2]", "discs overlap"}},
      {"overlap_generator.json", {"discs[0] and generators[0][0]", "discs overlap"}},
      {"overlap_rounding.json", {"discs[0] and discs[1]", "discs overlap by 1.39e-17 m"}},
      {"packing_fraction_range.json", {"generators[0].packing_fraction", "must be in (0, 0.9069)"}},
      {"poured_with_velocity.json", {"generators[0].v", "start at rest"}},
      {"random_cannot_place.json", {"generators[0]", "placed only"}},
      {"restitution_range.json", {"restitution", "must be in [0, 1]"}},
      {"subnormal_radius.json", {"discs[0].density", "= 0 is not positive"}},
      {"syntax_error.json", {"line 3, column 31", "invalid JSON"}},
      {"too_many_discs.json", {"generators[0].count", "between 0 and 10000000"}},
      {"trailing_garbage.json", {"line 3, column 1", "expected end of input"}},
      {"truncated.json", {"line 3, column 26", "unexpected end of input"}},
      {"unknown_generator_type.json", {"generators[0].type", "unknown generator type 'hexagon'"}},
      {"unknown_key.json", {"gravty", "did you mean 'gravity'?"}},
      {"unknown_key_disc.json", {"discs[0].color", "did you mean 'colour'?"}},
      {"unknown_key_generator.json", {"generators[0].radis", "did you mean 'radius'?"}},
      {"unknown_key_material.json", {"materials.glass.densty", "did you mean 'density'?"}},
      {"unknown_key_oscillation.json", {"walls.top.normal.amplitud", "did you mean 'amplitude'?"}},
      {"unknown_material.json", {"discs[0].material", "unknown material 'glas' (did you mean 'glass'?)"}},
      {"unknown_material_contact.json", {"contacts[0].between[1]", "unknown material 'steel'"}},
      {"unknown_wall.json", {"walls.botom", "did you mean 'bottom'?"}},
      {"utf16_bom.json", {"", "UTF-16 or UTF-32 (it starts with a byte order mark)"}},
      {"utf16_no_bom.json", {"", "UTF-16 or UTF-32 (it has NUL bytes)"}},
      {"wall_crushes_disc.json", {"discs[0]", "the walls would crush it"}},
      {"wall_frequency_nan_string.json", {"walls.left.tangential.frequency", "JSON has no NaN"}},
      {"wall_negative_amplitude.json", {"walls.bottom.normal.amplitude", "must be >= 0"}},
      {"wall_phase_range.json", {"walls.right.tangential.phase", "within [-1000, 1000]"}},
      {"walls_collapse_box.json", {"walls.right.normal.amplitude", "would close the box"}},
      {"walls_not_object.json", {"walls", "must be an object"}},
      {"wrong_type.json", {"discs[1].r", "must be a number"}},
      {"wrong_version.json", {"kinetri_scene", "unsupported format version 2"}},
      {"zero_density.json", {"discs[0].density", "must be positive"}},
      {"zero_radius.json", {"discs[0].r", "radius must be positive"}},
  };
  return m;
}

void expect_rejected(const fs::path& file, const Expected& want) {
  const auto svg = fs::temp_directory_path() / ("kinetri-bad-" + std::to_string(::getpid()) + ".svg");
  const auto r = testing::run_kinetri("triangulate '" + file.string() + "' --quiet --svg '" + svg.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const std::string prefix = file.string() + ": " + (want.path.empty() ? "" : want.path + ": ");
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << "stderr: " << r.err << "\nexpected prefix: " << prefix;
  EXPECT_NE(r.err.find(want.problem, prefix.size()), std::string::npos)
      << "stderr: " << r.err << "\nexpected to contain: " << want.problem;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one clear line
  EXPECT_LE(r.err.size(), 400u) << "a message is a line, not a dump of the file";
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(svg));  // nothing is written for bad input
}

class BadScene : public ::testing::TestWithParam<std::string> {};

TEST_P(BadScene, IsRejectedWithExitCode2NamingFilePathAndProblem) {
  const fs::path file = kBad / GetParam();
  ASSERT_TRUE(fs::exists(file));
  expect_rejected(file, expected().at(GetParam()));
}

std::vector<std::string> bad_files() {
  std::vector<std::string> v;
  for (const auto& [k, _] : expected()) v.push_back(k);
  return v;
}

INSTANTIATE_TEST_SUITE_P(DataBad, BadScene, ::testing::ValuesIn(bad_files()),
                         [](const auto& info) {
                           std::string n = info.param.substr(0, info.param.size() - 5);
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(BadScenes, EveryFileInDataBadHasAnExpectation) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(kBad)) {
    ++n;
    EXPECT_TRUE(expected().count(e.path().filename().string())) << e.path() << " has no test";
    EXPECT_LE(fs::file_size(e.path()), 1u << 20) << e.path() << ": generate big inputs in the test instead";
  }
  EXPECT_GE(n, 50u);
}

TEST(BadScenes, MissingFileAndBadFlagsExitWith2) {
  const auto r = testing::run_kinetri("triangulate /nonexistent/scene.json --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "/nonexistent/scene.json: no such file\n");
  const std::string good = (fs::path(KINETRI_SOURCE_DIR) / "data/scenes/ring.json").string();
  EXPECT_EQ(testing::run_kinetri("triangulate '" + good + "' --method lawson").exit_code, 2);
  EXPECT_EQ(testing::run_kinetri("triangulate").exit_code, 2);
}

// Huge inputs, written to a temporary file (never committed): the message stays one short
// line and the time is printed, not asserted.
class HugeFile : public ::testing::Test {
 protected:
  fs::path file = fs::temp_directory_path() / ("kinetri-huge-" + std::to_string(::getpid()) + ".json");
  void TearDown() override { fs::remove(file); }
  void write(const std::string& text) { std::ofstream(file, std::ios::binary) << text; }
  void check(const Expected& want) {
    const auto t0 = std::chrono::steady_clock::now();
    expect_rejected(file, want);
    std::printf("[huge] %.1f MB rejected in %.2f s\n", static_cast<double>(fs::file_size(file)) / 1e6,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
};

TEST_F(HugeFile, SixteenMegabyteKeyIsCutInTheMessage) {
  write(R"({"kinetri_scene": 1, "box": {"width": 1, "height": 1}, ")" + std::string(16u << 20, 'k') + R"(": 0})");
  check({"kkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkk...", "unknown key 'kkkk"});
}

TEST_F(HugeFile, SixteenMegabytesOfDescriptionThenAnError) {
  write(R"({"kinetri_scene": 1, "description": ")" + std::string(16u << 20, 'd') +
        "\",\n\"box\": {\"width\": 1, \"height\": 1},\n\"discs\": [{\"x\": 0.5, \"y\": 0.5, \"r\": -1}]}");
  check({"discs[0].r", "radius must be positive"});
}

TEST_F(HugeFile, MillionNestedArraysAreAnErrorNotACrash) {
  write(R"({"kinetri_scene": 1, "box": {"width": 1, "height": 1}, "generators": )" + std::string(1u << 20, '[') +
        std::string(1u << 20, ']') + "}");
  check({"generators[0]", "must be an object"});
}

}  // namespace
}  // namespace kinetri
