// `kinetri run` with bad flags or a bad scene argument exits with code 2, says what is
// wrong (naming the flag or the file) and writes nothing: no output directory, no
// summary, and a file given as --out is left as it was.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli/run_command.hpp"

namespace kinetri {
namespace {

namespace fs = std::filesystem;

const std::string kSource = std::string("'") + KINETRI_SOURCE_DIR;  // quoted paths: '<dir>/...'
const std::string kRing = kSource + "/data/scenes/ring.json'";

struct BadFlag {
  const char* name;
  std::string args;     // after "run"; OUT stands for a fresh output directory
  std::string message;  // a fragment stderr must contain
};

std::string replace_out(std::string s, const std::string& out) {
  for (std::size_t at; (at = s.find("OUT")) != std::string::npos;) s.replace(at, 3, "'" + out + "'");
  return s;
}

// Every case also carries a small --until or --max-events where the flag under test
// allows one, so that a regression that accepts the flag ends quickly instead of hanging.
const BadFlag kCases[] = {
    {"UnknownFlag", kRing + " --until 0.01 --bogus --out OUT", "--bogus"},
    {"UnknownNumberType", kRing + " --until 0.01 --number nonsense --out OUT", "unknown number type 'nonsense'"},
    {"NegativeUntil", kRing + " --until -1 --out OUT", "--until must be a finite time >= 0 in seconds (got -1)"},
    {"NanUntil", kRing + " --until NaN --max-events 10 --out OUT", "--until must be a finite time >= 0 in seconds (got nan)"},
    {"NanUntilAlone", kRing + " --until NaN --out OUT", "--until must be a finite time >= 0 in seconds (got nan)"},
    {"InfiniteUntil", kRing + " --until inf --out OUT", "--until must be a finite time >= 0 in seconds (got inf)"},
    {"MaxEventsNegative", kRing + " --until 0.01 --max-events -5 --out OUT", "must be a non-negative integer (got '-5')"},
    {"SeedNegative", kRing + " --until 0.01 --seed -1 --out OUT", "must be a non-negative integer (got '-1')"},
    {"UntilWithoutValue", kRing + " --max-events 10 --out OUT --until", "--until"},
    {"MaxEventsNotANumber", kRing + " --until 0.01 --max-events abc --out OUT", "must be a non-negative integer (got 'abc')"},
    {"MaxEventsFraction", kRing + " --until 0.01 --max-events 1.5 --out OUT", "must be a non-negative integer (got '1.5')"},
    {"NoEnd", kRing + " --out OUT", "give --until T or --max-events N"},
    {"SeedNotANumber", kRing + " --until 0.01 --seed abc --out OUT", "must be a non-negative integer (got 'abc')"},
    {"MissingSceneArgument", "--until 0.01 --out OUT", "scene is required"},
    {"MissingSceneFile", "/nonexistent/scene.json --until 0.01 --out OUT", "/nonexistent/scene.json: no such file"},
    {"DirectoryAsScene", kSource + "/data' --until 0.01 --out OUT",
     "/data: is a directory, not a scene file"},
    {"BadScene", kSource + "/data/bad/negative_radius.json' --until 0.01 --out OUT",
     "negative_radius.json: discs[1].r: radius must be positive"},
};

class RunBadFlag : public ::testing::TestWithParam<BadFlag> {};

TEST_P(RunBadFlag, ExitsWith2NamingTheProblemAndWritesNothing) {
  const fs::path out = fs::temp_directory_path() / ("kinetri-badflag-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto r = testing::run_kinetri("run " + replace_out(GetParam().args, out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos)
      << "stderr: " << r.err << "\nexpected to contain: " << GetParam().message;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(out)) << "bad input must not create " << out;
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Cli, RunBadFlag, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(RunBadFlags, OutPointingAtAFileIsRefusedAndTheFileKept) {
  const fs::path file = fs::temp_directory_path() / ("kinetri-outfile-" + std::to_string(::getpid()));
  std::ofstream(file) << "keep me\n";
  const auto r = testing::run_kinetri("run " + kRing + " --max-events 10 --quiet --out '" + file.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + file.string() + ": not a directory"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "") << "refused before simulating";
  EXPECT_TRUE(fs::is_regular_file(file));
  EXPECT_EQ(testing::read_all(file), "keep me\n");
  fs::remove(file);
}

// The reference for the cases above: the same command with good flags succeeds and
// writes its two files, so "writes nothing" above is not an accident of the setup.
TEST(RunBadFlags, GoodFlagsWriteSummaryAndPicture) {
  const fs::path out = fs::temp_directory_path() / ("kinetri-goodflag-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto r = testing::run_kinetri("run " + kRing + " --max-events 10 --quiet --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "final.svg"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace kinetri
