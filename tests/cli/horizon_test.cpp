// `kinetri horizon`: writes its report and plot with the documented fields, and refuses
// bad flags and bad scenes with exit 2 and a message, writing nothing.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "cli/run_command.hpp"

namespace kinetri {
namespace {

namespace fs = std::filesystem;

const std::string kScenes = std::string(KINETRI_SOURCE_DIR) + "/data/scenes/";

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("kinetri-horizon-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

TEST(HorizonCommand, WritesTheReportAndThePlot) {
  const fs::path d = fresh_dir("ok");
  const auto r = testing::run_kinetri("horizon '" + kScenes + "default.json' --max-events 2000 --report '" +
                                      (d / "h.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("horizon"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(testing::read_all(d / "h.json"));
  for (const char* k : {"bits", "discs", "events", "impacts", "sim_time", "stop", "determined_throughout", "horizon",
                        "widths", "final_width", "double_outside", "worst_outside", "max_time_width"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["bits_requested"], 53);
  EXPECT_GE(j["bits"].get<int>(), 53);  // Boost sets precision in decimal digits: 55 bits
  EXPECT_EQ(j["final_width"].size(), j["discs"].get<std::size_t>());
  EXPECT_FALSE(j["widths"].empty());
  EXPECT_NE(testing::read_all(d / "h.svg").find("<polyline"), std::string::npos);
  fs::remove_all(d);
}

struct Bad {
  const char* name;
  std::string args;
  std::string message;
};

class HorizonBadInput : public ::testing::TestWithParam<Bad> {};

TEST_P(HorizonBadInput, ExitsWith2AndWritesNothing) {
  const fs::path d = fresh_dir(GetParam().name);
  const auto r = testing::run_kinetri("horizon " + GetParam().args + " --report '" + (d / "h.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d));
}

INSTANTIATE_TEST_SUITE_P(
    Cli, HorizonBadInput,
    ::testing::Values(Bad{"BitsBelowDouble", "'" + kScenes + "ring.json' --bits 40", "--bits must be in [53, 100000]"},
                      Bad{"NegativeUntil", "'" + kScenes + "ring.json' --until -1", "--until must be >= 0"},
                      Bad{"NoSamples", "'" + kScenes + "ring.json' --samples 0", "--samples must be in"},
                      Bad{"BadScene", "'" + std::string(KINETRI_SOURCE_DIR) + "/data/bad/negative_radius.json'",
                          "negative_radius.json: discs[1].r: radius must be positive"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace kinetri
