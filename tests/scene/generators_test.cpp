// Generators: determinism (pinned hashes of generated scenes), placement without
// overlap (checked pairwise and exactly), the gas's physics (zero momentum, exact
// temperature, packing fraction), and the portable elementary functions.
#include "kinetri/scene/generators.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <numbers>

#include "kinetri/scene/exact_checks.hpp"
#include "kinetri/scene/portable_random.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri::scene {
namespace {

const std::string kData = std::string(KINETRI_SOURCE_DIR) + "/data/";

Scene parse_ok(const std::string& text) {
  auto r = parse_scene(text, "t.json");
  EXPECT_TRUE(r.ok()) << r.error().format();
  return r.ok() ? r.value() : Scene{};
}

std::string scene_with(const std::string& generators, const std::string& box = "1, \"height\": 1") {
  return R"({"kinetri_scene": 1, "box": {"width": )" + box + R"(}, "generators": [)" + generators + "]}";
}

// FNV-1a over the bit patterns of every generated number.
std::uint64_t hash(const Scene& s) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](double v) {
    const auto b = std::bit_cast<std::uint64_t>(v);
    for (int i = 0; i < 8; ++i) h = (h ^ ((b >> (8 * i)) & 0xff)) * 1099511628211ull;
  };
  for (const auto& d : s.discs) {
    mix(d.x), mix(d.y), mix(d.r), mix(d.mass), mix(d.vx), mix(d.vy);
  }
  return h;
}

void expect_no_overlap_pairwise(const Scene& s) {
  for (std::size_t i = 0; i < s.discs.size(); ++i) {
    const auto& a = s.discs[i];
    ASSERT_TRUE(inside_rect(a.x, a.y, a.r, 0, 0, s.width, s.height)) << i;
    for (std::size_t j = 0; j < i; ++j) {
      const auto& b = s.discs[j];
      ASSERT_FALSE(discs_overlap(a.x, a.y, a.r, b.x, b.y, b.r)) << j << " " << i;
    }
  }
}

TEST(Generators, DeterministicScenesArePinned) {
  // These hashes are the contract that a scene file means the same discs everywhere.
  // If a change to a generator is intended, update them and say so in the commit.
  auto gas = read_scene(kData + "scenes/gas-1024.json");
  ASSERT_TRUE(gas.ok()) << gas.error().format();
  auto def = read_scene(kData + "scenes/default.json");
  ASSERT_TRUE(def.ok()) << def.error().format();
  auto ring = read_scene(kData + "scenes/ring.json");
  ASSERT_TRUE(ring.ok()) << ring.error().format();
  EXPECT_EQ(hash(gas.value()), 0x70c4ee4b013f2a37ull) << std::hex << hash(gas.value());
  EXPECT_EQ(hash(def.value()), 0x6eee813008b42ff8ull) << std::hex << hash(def.value());
  EXPECT_EQ(hash(ring.value()), 0xedf2f10a6d406fc0ull) << std::hex << hash(ring.value());
  // And the same file read twice gives the same bits.
  EXPECT_EQ(hash(gas.value()), hash(read_scene(kData + "scenes/gas-1024.json").value()));
}

TEST(Generators, RandomPlacesEveryDiscWithoutOverlap) {
  const Scene s = parse_ok(R"({"kinetri_scene": 1, "box": {"width": 2, "height": 1},
      "discs": [{"x": 1, "y": 0.5, "r": 0.2}],
      "generators": [{"type": "random", "count": 600, "radius": [0.005, 0.02], "seed": 9, "speed": 2},
                     {"type": "random", "count": 50, "radius": 0.01, "region": [0, 0, 0.5, 0.5]}]})");
  ASSERT_EQ(s.discs.size(), 651u);
  expect_no_overlap_pairwise(s);
  for (std::size_t i = 1; i <= 600; ++i) {
    EXPECT_TRUE(s.discs[i].r >= 0.005 && s.discs[i].r <= 0.02);
    EXPECT_NEAR(std::hypot(s.discs[i].vx, s.discs[i].vy), 2.0, 1e-15);
  }
  for (std::size_t i = 601; i < 651; ++i) {
    EXPECT_LE(s.discs[i].x + s.discs[i].r, 0.5);
    EXPECT_LE(s.discs[i].y + s.discs[i].r, 0.5);
  }
  // Different seeds, different scenes; generators without a seed get distinct streams.
  EXPECT_NE(s.discs[1].x, s.discs[601].x);
}

TEST(Generators, RandomGivesUpWithAClearError) {
  auto r = parse_scene(scene_with(R"({"type": "random", "count": 400, "radius": 0.05, "max_attempts": 5000})"), "t.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().path, "generators[0]");
  EXPECT_NE(r.error().message.find("max_attempts = 5000"), std::string::npos) << r.error().message;
}

TEST(Generators, GridPositionsAreExact) {
  const Scene s = parse_ok(scene_with(R"({"type": "grid", "rows": 3, "cols": 4, "origin": [0.1, 0.2], "spacing": [0.2, 0.25], "radius": 0.05, "mass": 2})"));
  ASSERT_EQ(s.discs.size(), 12u);
  EXPECT_EQ(s.discs[5].x, 0.1 + 1 * 0.2);  // row 1, col 1
  EXPECT_EQ(s.discs[5].y, 0.2 + 1 * 0.25);
  EXPECT_EQ(s.discs[11].x, 0.1 + 3 * 0.2);
  EXPECT_EQ(s.discs[11].mass, 2.0);
  EXPECT_EQ(origin_path(s.origins[11]), "generators[0][11]");
}

TEST(Generators, GridThatLeavesTheBoxNamesTheDisc) {
  auto r = parse_scene(scene_with(R"({"type": "grid", "rows": 2, "cols": 6, "origin": [0.1, 0.1], "spacing": 0.2, "radius": 0.05})"), "t.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().path, "generators[0][5]");  // x = 1.1
}

TEST(Generators, RingLiesOnItsCircle) {
  const Scene s = parse_ok(scene_with(R"({"type": "ring", "count": 36, "centre": [0.5, 0.5], "ring_radius": 0.4, "radius": 0.02})"));
  ASSERT_EQ(s.discs.size(), 36u);
  for (const auto& d : s.discs) EXPECT_NEAR(std::hypot(d.x - 0.5, d.y - 0.5), 0.4, 2e-16);
  EXPECT_EQ(s.discs[0].x, 0.9);
  EXPECT_EQ(s.discs[0].y, 0.5);
  EXPECT_EQ(s.discs[9].x, 0.5 + 0.4 * portable_cos(2 * std::numbers::pi * 9 / 36));
  EXPECT_NEAR(s.discs[9].y, 0.9, 1e-16);
}

TEST(Generators, GasHasZeroMomentumAndTheRequestedTemperature) {
  const Scene s = parse_ok(scene_with(R"({"type": "gas", "count": 500, "packing_fraction": 0.45, "radius": [1, 2], "kT": 0.25, "density": 3})",
                                      "2, \"height\": 1"));
  ASSERT_EQ(s.discs.size(), 500u);
  expect_no_overlap_pairwise(s);
  double px = 0, py = 0, pabs = 0, ke = 0, area = 0, rmin = 1e9, rmax = 0;
  for (const auto& d : s.discs) {
    px += d.mass * d.vx, py += d.mass * d.vy;
    pabs += d.mass * std::hypot(d.vx, d.vy);
    ke += 0.5 * d.mass * (d.vx * d.vx + d.vy * d.vy);
    area += std::numbers::pi * d.r * d.r;
    rmin = std::min(rmin, d.r), rmax = std::max(rmax, d.r);
  }
  // Sums of 500 terms: rounding of order 500 u relative to their magnitudes.
  EXPECT_LT(std::abs(px), 1e-13 * pabs);
  EXPECT_LT(std::abs(py), 1e-13 * pabs);
  EXPECT_NEAR(ke / 500, 0.25, 1e-13);
  EXPECT_NEAR(area / 2.0, 0.45, 1e-13);
  EXPECT_LT(rmax / rmin, 2.0 + 1e-12);  // the [1, 2] range sets the size ratio
  EXPECT_GT(rmax / rmin, 1.5);
}

TEST(Generators, GasRmsSpeedAndMaxwellShape) {
  const Scene s = parse_ok(scene_with(R"({"type": "gas", "count": 4000, "packing_fraction": 0.3, "speed": 1.5})"));
  double v2 = 0, v4 = 0;
  for (const auto& d : s.discs) {
    const double q = d.vx * d.vx + d.vy * d.vy;
    v2 += q, v4 += q * q;
  }
  EXPECT_NEAR(std::sqrt(v2 / 4000), 1.5, 1e-13);
  // 2-D Maxwell: speed^2 is exponential, so <v^4> / <v^2>^2 = 2 (sampling error ~3%).
  EXPECT_NEAR((v4 / 4000) / ((v2 / 4000) * (v2 / 4000)), 2.0, 0.2);
}

TEST(Generators, GasThatDoesNotFitIsAClearError) {
  auto r = parse_scene(scene_with(R"({"type": "gas", "count": 100, "radius": 0.06})"), "t.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().path, "generators[0]");
  EXPECT_NE(r.error().message.find("cannot hold 100 discs"), std::string::npos) << r.error().message;
  // Dense but feasible: a hexagonal lattice is needed beyond the square packing pi/4.
  const Scene dense = parse_ok(scene_with(R"({"type": "gas", "count": 300, "packing_fraction": 0.8})"));
  expect_no_overlap_pairwise(dense);
  EXPECT_TRUE(choose_gas_lattice(1, 1, 300, dense.discs[0].r).hexagonal);
  // A lattice fill is limited by the largest disc: a size ratio of 2 at 0.6 does not fit.
  auto poly = parse_scene(scene_with(R"({"type": "gas", "count": 500, "packing_fraction": 0.6, "radius": [1, 2]})",
                                     "2, \"height\": 1"), "t.json");
  ASSERT_FALSE(poly.ok());
  EXPECT_NE(poly.error().message.find("cannot hold 500 discs"), std::string::npos);
}

TEST(PortableMath, LogSinCosAgreeWithLibmToAnUlpOrTwo) {
  Rng rng(3);
  auto ulps = [](double a, double b) { return std::abs(a - b) / std::max(std::abs(b) * 0x1p-52, 0x1p-1074); };
  for (int i = 0; i < 20000; ++i) {
    const double x = std::ldexp(rng.uniform_pos(), static_cast<int>(rng.below(200)) - 100);
    ASSERT_LE(ulps(portable_log(x), std::log(x)), 2.0) << x;
    const double a = rng.uniform(-10, 10);
    // Near zeros of sin/cos the relative error grows; compare absolutely there.
    ASSERT_NEAR(portable_sin(a), std::sin(a), 4e-16) << a;
    ASSERT_NEAR(portable_cos(a), std::cos(a), 4e-16) << a;
  }
  EXPECT_EQ(portable_log(1.0), 0.0);
  EXPECT_EQ(portable_sin(0.0), 0.0);
  EXPECT_EQ(portable_cos(0.0), 1.0);
}

TEST(PortableMath, RngIsTheStandardEngineAndUniformsAreInRange) {
  Rng a(42);
  std::mt19937_64 ref(42);
  EXPECT_EQ(a.bits(), ref());
  // The standard fixes the 10000th output of mt19937_64 seeded with 5489.
  Rng d(5489);
  for (int i = 0; i < 9999; ++i) d.bits();
  EXPECT_EQ(d.bits(), 9981545732273789042ull);
  double mean = 0, var = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = a.uniform();
    ASSERT_TRUE(u >= 0 && u < 1);
    ASSERT_LT(a.below(7), 7u);
    const double z = a.normal();
    mean += z, var += z * z;
  }
  mean /= n, var /= n;
  EXPECT_NEAR(mean, 0, 5 / std::sqrt(n));  // 5 sigma
  EXPECT_NEAR(var, 1, 5 * std::sqrt(2.0 / n));
}

}  // namespace
}  // namespace kinetri::scene
