// Every malformed scene in data/bad is rejected by `kinetri triangulate` with exit code 2
// and a message that names the file and the JSON path (or line) of the problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "cli/run_command.hpp"

namespace kinetri {
namespace {

namespace fs = std::filesystem;
const fs::path kBad = fs::path(KINETRI_SOURCE_DIR) / "data" / "bad";

// File -> the exact "FILE: PATH: " location its message must carry ("" for file-level).
const std::map<std::string, std::string>& expected() {
  static const std::map<std::string, std::string> m = {
      {"bad_colour.json", "discs[0].colour"},
      {"box_aspect.json", "box"},
      {"box_zero_width.json", "box.width"},
      {"density_and_mass.json", "discs[0].mass"},
      {"discs_not_array.json", "discs"},
      {"duplicate_key.json", ""},
      {"empty.json", ""},
      {"gas_too_dense.json", "generators[0]"},
      {"gravity_length.json", "gravity"},
      {"huge_number_inf.json", "line 2, column 18"},
      {"integer_not_exact.json", "box.width"},
      {"missing_box.json", "box"},
      {"missing_field.json", "discs[0].x"},
      {"missing_version.json", "kinetri_scene"},
      {"negative_mass.json", "discs[0].mass"},
      {"negative_radius.json", "discs[1].r"},
      {"negative_seed.json", "seed"},
      {"not_an_object.json", ""},
      {"not_utf8.json", "line 3, column 16"},
      {"outside_box.json", "discs[1]"},
      {"outside_box_rounding.json", "discs[0]"},
      {"overlap.json", "discs[0] and discs[2]"},
      {"overlap_generator.json", "discs[0] and generators[0][0]"},
      {"overlap_rounding.json", "discs[0] and discs[1]"},
      {"packing_fraction_range.json", "generators[0].packing_fraction"},
      {"random_cannot_place.json", "generators[0]"},
      {"restitution_range.json", "restitution"},
      {"syntax_error.json", "line 3, column 31"},
      {"too_many_discs.json", "generators[0].count"},
      {"unknown_generator_type.json", "generators[0].type"},
      {"unknown_key.json", "gravty"},
      {"unknown_key_disc.json", "discs[0].color"},
      {"unknown_key_generator.json", "generators[0].radis"},
      {"wrong_type.json", "discs[1].r"},
      {"wrong_version.json", "kinetri_scene"},
      {"zero_density.json", "discs[0].density"},
      {"zero_radius.json", "discs[0].r"},
  };
  return m;
}

class BadScene : public ::testing::TestWithParam<std::string> {};

TEST_P(BadScene, IsRejectedWithExitCode2NamingFileAndPath) {
  const fs::path file = kBad / GetParam();
  ASSERT_TRUE(fs::exists(file));
  const auto svg = fs::temp_directory_path() / ("kinetri-bad-" + std::to_string(::getpid()) + ".svg");
  const auto r = testing::run_kinetri("triangulate '" + file.string() + "' --quiet --svg '" + svg.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const std::string path = expected().at(GetParam());
  const std::string prefix = file.string() + ": " + (path.empty() ? "" : path + ": ");
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << "stderr: " << r.err << "\nexpected prefix: " << prefix;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one clear line
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(svg));  // nothing is written for bad input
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
  }
  EXPECT_GE(n, 20u);
}

TEST(BadScenes, MissingFileAndBadFlagsExitWith2) {
  const auto r = testing::run_kinetri("triangulate /nonexistent/scene.json --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "/nonexistent/scene.json: no such file\n");
  const std::string good = (fs::path(KINETRI_SOURCE_DIR) / "data/scenes/ring.json").string();
  EXPECT_EQ(testing::run_kinetri("triangulate '" + good + "' --method lawson").exit_code, 2);
  EXPECT_EQ(testing::run_kinetri("triangulate").exit_code, 2);
}

}  // namespace
}  // namespace kinetri
