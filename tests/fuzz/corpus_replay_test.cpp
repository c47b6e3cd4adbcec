// Replays every file of data/fuzz/<target>/ through the same fuzz bodies as the libFuzzer
// targets (fuzz/*.cpp), in the ordinary build: the seed corpora and every committed
// reproducer stay checked by the default test command, with or without clang.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz/fuzz_support.hpp"

namespace kinetri::fuzz {
int kinetri_fuzz_predicates(const std::uint8_t*, std::size_t);
int kinetri_fuzz_roots(const std::uint8_t*, std::size_t);
int kinetri_fuzz_scene(const std::uint8_t*, std::size_t);
int kinetri_fuzz_triangulation_updates(const std::uint8_t*, std::size_t);

namespace {

using Body = int (*)(const std::uint8_t*, std::size_t);

void replay(const char* target, Body body) {
  const std::filesystem::path dir = std::filesystem::path(KINETRI_SOURCE_DIR) / "data" / "fuzz" / target;
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty()) << "no seeds in " << dir;
  const auto start = std::chrono::steady_clock::now();
  for (const auto& file : files) {
    std::ifstream in(file, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
      EXPECT_EQ(body(bytes.data(), bytes.size()), 0) << file;
    } catch (const FuzzFailure& e) {
      ADD_FAILURE() << file << ": " << e.what();
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("[replay] %s: %zu inputs in %.3f s\n", target, files.size(), s);
}

TEST(FuzzCorpus, Predicates) { replay("fuzz_predicates", kinetri_fuzz_predicates); }
TEST(FuzzCorpus, Roots) { replay("fuzz_roots", kinetri_fuzz_roots); }
TEST(FuzzCorpus, Scene) { replay("fuzz_scene", kinetri_fuzz_scene); }
TEST(FuzzCorpus, TriangulationUpdates) { replay("fuzz_triangulation_updates", kinetri_fuzz_triangulation_updates); }

// The failure path itself: a failed check in the replay build throws, naming the check.
TEST(FuzzCorpus, FailedCheckThrowsWithItsMessage) {
  try {
    KINETRI_FUZZ_CHECK(1 + 1 == 3, "arithmetic");
    FAIL() << "no throw";
  } catch (const FuzzFailure& e) {
    EXPECT_NE(std::string(e.what()).find("arithmetic"), std::string::npos);
  }
}

}  // namespace
}  // namespace kinetri::fuzz
