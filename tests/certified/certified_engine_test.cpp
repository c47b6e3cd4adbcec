// Certified mode from the outside: the CLI name, the run command's summary, what it
// refuses, and the physics model it does not certify (moving walls) still running with
// the kinetic invariants intact.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "cli/run_command.hpp"
#include "kinetri/cli/number_dispatch.hpp"
#include "kinetri/kinetic/engine.hpp"

namespace kinetri::kinetic {
namespace {

TEST(CertifiedCli, NameDispatchesToDouble) {
  EXPECT_TRUE(cli::is_certified_number("certified"));
  EXPECT_FALSE(cli::is_certified_number("double"));
  const auto name = cli::with_number_type("certified", []<class T>() { return number::NumberTraits<T>::name(); });
  ASSERT_TRUE(name.has_value());
  EXPECT_EQ(*name, "double");
  EXPECT_NE(std::string(cli::kNumberNames).find("certified"), std::string::npos);
}

TEST(CertifiedCli, RunWritesACertifiedSummary) {
  const auto dir = std::filesystem::temp_directory_path() / ("kinetri-certified-" + std::to_string(::getpid()));
  const testing::CommandResult r =
      testing::run_kinetri(std::string("run '") + KINETRI_SOURCE_DIR + "/data/scenes/ring.json' --max-events 400 " +
                           "--number certified --quiet --out '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["number"], "certified");
  EXPECT_EQ(j["events"]["total"], 400);
  ASSERT_TRUE(j.contains("certified"));
  EXPECT_GT(j["certified"]["filtered"].get<std::uint64_t>(), 0u);
  // The ring is degenerate: some decisions needed exact arithmetic.
  EXPECT_GT(j["certified"]["exact_slots"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(j["contact_edge_violations"], 0);
  std::filesystem::remove_all(dir);
  const testing::CommandResult bad = testing::run_kinetri(std::string("run '") + KINETRI_SOURCE_DIR +
                                                          "/data/scenes/ring.json' --max-events 4 --number certain --quiet");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("certified"), std::string::npos) << bad.err;  // listed among the known names
}

TEST(CertifiedEngine, RefusedOnOtherNumberTypes) {
  EngineConfig c;
  c.certified = true;
  c.discs.push_back({0.5, 0.5, 0.1, 1.0, 1.0, 0.0});
  EXPECT_THROW(Engine<long double> e(c), UnsupportedScene);
  EXPECT_NO_THROW(Engine<double> e(c));
}

// Moving walls make the disc-wall contact transcendental: certified mode takes the plain
// search's answer there (counted in uncertified_walls) and certifies everything else; the
// kinetic invariants hold after every event.
TEST(CertifiedEngine, ShakenBoxRunsWithItsWallsUncertified) {
  EngineConfig c;
  c.gy = -9.81;
  std::mt19937_64 rng(5);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1p-53; };
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) {
      const double r = 0.02 + 0.02 * uniform();
      c.discs.push_back({0.1 + 0.13 * i, 0.1 + 0.13 * j, r, r * r, uniform() - 0.5, uniform() - 0.5});
    }
  c.materials = 2;
  c.laws = {{0.5, 0.5, 0.0}, {0.6, 0.4, 0.0}, {0.6, 0.4, 0.0}, {1.0, 0.0, 0.0}};
  const double f = 5, a = 3.5 * 9.81 / std::pow(2 * M_PI * f, 2);
  for (WallInit& w : c.walls) w.material = 1;
  c.walls[2].normal = {a, f, 0};
  c.walls[3].normal = {a, f, 0};
  c.certified = true;
  Engine<double> engine(c);
  engine.run(1e9, 3000, [&](const Engine<double>& e, const Event<double>&) {
    const double t = e.check_time();
    if (!(t > e.now())) return;
    ASSERT_TRUE(e.triangulation_is_valid(nullptr, t)) << "after event " << e.counts().total;
    ASSERT_TRUE(e.contact_edge_violations(1e-9, t).empty()) << "after event " << e.counts().total;
  });
  EXPECT_TRUE(engine.error().empty()) << engine.error();
  EXPECT_EQ(engine.counts().total, 3000u);
  EXPECT_GT(engine.certified_stats().uncertified_walls, 0u);
  EXPECT_LE(engine.max_overlap(), 1e-9);
}

}  // namespace
}  // namespace kinetri::kinetic
