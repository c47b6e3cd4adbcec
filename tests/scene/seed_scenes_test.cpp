// The seed paper's experiments as shipped scenes (data/scenes/seed-*.json): the numbers
// the paper gives (1 m box, 1000 discs of diameter 10-20 mm, 2.6 g/cm^3, friction and
// restitution in [0.4, 0.6], three big discs, two colours), the shaking of each case
// with Gamma = A (2 pi f)^2 / g in [2, 4], and that the files mean the same discs
// everywhere (pinned hashes).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri::scene {
namespace {

const std::string kScenes = std::string(KINETRI_SOURCE_DIR) + "/data/scenes/";
constexpr double kG = 9.81;

std::uint64_t hash(const Scene& s) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::uint64_t b) {
    for (int i = 0; i < 8; ++i) h = (h ^ ((b >> (8 * i)) & 0xff)) * 1099511628211ull;
  };
  for (const auto& d : s.discs) {
    for (double v : {d.x, d.y, d.r, d.mass, d.vx, d.vy, d.w}) mix(std::bit_cast<std::uint64_t>(v));
    mix(d.colour), mix(d.material);
  }
  return h;
}

double gamma(const SceneOscillation& o) { return o.peak_acceleration() / kG; }

enum class Mode { vertical, horizontal, shear };

struct SeedCase {
  const char* file;
  Mode mode;
  bool grid;
  std::uint64_t hash;
};

void PrintTo(const SeedCase& c, std::ostream* os) { *os << c.file; }

class SeedScene : public ::testing::TestWithParam<SeedCase> {
 protected:
  void SetUp() override {
    auto r = read_scene(kScenes + GetParam().file);
    ASSERT_TRUE(r.ok()) << r.error().format();
    s = r.value();
  }
  Scene s;
};

TEST_P(SeedScene, BoxGravityAndThe1000Plus3Discs) {
  EXPECT_EQ(s.width, 1.0);
  EXPECT_EQ(s.height, 1.0);
  EXPECT_EQ(s.gravity_x, 0.0);
  EXPECT_EQ(s.gravity_y, -kG);
  // 1000 small discs (the paper's "thousand discs with diameters between 10 and 20 mm")
  // plus the three big ones listed first.
  ASSERT_EQ(s.discs.size(), 1003u);
  std::size_t small = 0, big = 0;
  double dmin = 1, dmax = 0;
  for (std::size_t i = 0; i < s.discs.size(); ++i) {
    const SceneDisc& d = s.discs[i];
    const double diameter = 2 * d.r;
    if (i < 3) {
      EXPECT_EQ(s.origins[i].generator, -1);
      EXPECT_TRUE(diameter >= 0.06 && diameter <= 0.1) << diameter;
      ++big;
    } else {
      EXPECT_EQ(s.origins[i].generator, 0);
      EXPECT_TRUE(diameter >= 0.010 && diameter <= 0.020) << diameter;
      dmin = std::min(dmin, diameter), dmax = std::max(dmax, diameter);
      ++small;
    }
    EXPECT_EQ(d.vx, 0.0);  // dropped from rest (poured) or resting on the grid
    EXPECT_EQ(d.vy, 0.0);
    EXPECT_EQ(d.w, 0.0);
  }
  EXPECT_EQ(small, 1000u);
  EXPECT_EQ(big, 3u);
  EXPECT_LT(dmin, 0.011);  // the range is used, not one size
  EXPECT_GT(dmax, 0.019);
}

TEST_P(SeedScene, GlassOf2600KgPerCubicMetre) {
  const auto glass = s.material_index("glass");
  ASSERT_TRUE(glass);
  const SceneMaterial& m = s.materials[*glass];
  EXPECT_EQ(m.bulk_density, 2600.0);  // 2.6 g/cm^3
  EXPECT_EQ(m.thickness, 0.01);
  for (const SceneDisc& d : s.discs) {
    EXPECT_EQ(d.material, *glass);
    EXPECT_NEAR(d.mass, 2600 * 0.01 * std::numbers::pi * d.r * d.r, 1e-15 * d.mass);
  }
  for (const SceneWall& w : s.walls) EXPECT_EQ(w.material, kWallMaterial);
}

TEST_P(SeedScene, ImpactLawsInThePapersRange) {
  const std::uint32_t glass = *s.material_index("glass");
  ASSERT_EQ(s.laws.size(), s.materials.size() * s.materials.size());
  const SceneContactLaw dd = s.law(glass, glass), dw = s.law(glass, kWallMaterial);
  EXPECT_EQ(dd.e, 0.5);
  EXPECT_EQ(dd.mu, 0.5);
  EXPECT_EQ(dw.e, 0.6);
  EXPECT_EQ(dw.mu, 0.4);
  for (const SceneContactLaw& l : {dd, dw}) {
    EXPECT_TRUE(l.e >= 0.4 && l.e <= 0.6);
    EXPECT_TRUE(l.mu >= 0.4 && l.mu <= 0.6);
    EXPECT_EQ(l.beta0, 0.0);  // rigid Coulomb (Wang & Mason)
  }
  EXPECT_EQ(s.tc, 3e-5);  // docs/physics.md: the TC event budget
  const kinetic::EngineConfig c = kinetic::engine_config(s);
  EXPECT_EQ(c.tc, 3e-5);
  EXPECT_EQ(c.laws[glass * c.materials + kWallMaterial].e, 0.6);
  EXPECT_EQ(c.discs.size(), 1003u);
}

TEST_P(SeedScene, ShakingOfItsCaseWithGammaBetween2And4) {
  // Which motions are on: v = vertical, h = horizontal (n = normal, t = tangential).
  const SceneWall &L = s.walls[kLeft], &R = s.walls[kRight], &B = s.walls[kBottom], &T = s.walls[kTop];
  std::vector<const SceneOscillation*> on;
  for (const SceneWall* w : {&L, &R, &B, &T})
    for (const SceneOscillation* o : {&w->normal, &w->tangential})
      if (o->active()) on.push_back(o);
  ASSERT_EQ(on.size(), 4u);
  for (const SceneOscillation* o : on) {
    EXPECT_GE(gamma(*o), 2.0);
    EXPECT_LE(gamma(*o), 4.0);
    EXPECT_EQ(o->amplitude, on[0]->amplitude);  // one A and f for the whole box
    EXPECT_EQ(o->frequency, on[0]->frequency);
  }
  std::printf("[seed] %s: A = %g m, f = %g Hz, Gamma = %.3f\n", GetParam().file, on[0]->amplitude,
              on[0]->frequency, gamma(*on[0]));
  switch (GetParam().mode) {
    case Mode::vertical:  // the box as a whole: floor and ceiling along y, side walls slide along y
      EXPECT_TRUE(B.normal.active() && T.normal.active() && L.tangential.active() && R.tangential.active());
      EXPECT_EQ(L.tangential.phase, B.normal.phase);
      EXPECT_EQ(R.tangential.phase, B.normal.phase);
      EXPECT_EQ(T.normal.phase, B.normal.phase);
      break;
    case Mode::horizontal:
      EXPECT_TRUE(L.normal.active() && R.normal.active() && B.tangential.active() && T.tangential.active());
      EXPECT_EQ(R.normal.phase, L.normal.phase);
      EXPECT_EQ(B.tangential.phase, L.normal.phase);
      EXPECT_EQ(T.tangential.phase, L.normal.phase);
      break;
    case Mode::shear:  // floor and ceiling along y; side walls slide in opposite directions
      EXPECT_TRUE(B.normal.active() && T.normal.active() && L.tangential.active() && R.tangential.active());
      EXPECT_EQ(T.normal.phase, B.normal.phase);
      EXPECT_DOUBLE_EQ(std::abs(R.tangential.phase - L.tangential.phase), std::numbers::pi);
      break;
  }
  // The description explains Gamma and gives its value.
  char g[16];
  std::snprintf(g, sizeof g, "%.2f", gamma(*on[0]));
  EXPECT_NE(s.description.find("Gamma = A (2 pi f)^2 / g = " + std::string(g)), std::string::npos) << s.description;
  EXPECT_NE(s.description.find("from 2 to 4"), std::string::npos);
}

TEST_P(SeedScene, TwoColoursInHorizontalLayers) {
  // The small discs ordered by height show the colours in runs (bands), alternating.
  std::vector<std::size_t> order;
  for (std::size_t i = 3; i < s.discs.size(); ++i) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return s.discs[a].y < s.discs[b].y; });
  std::set<std::uint32_t> colours;
  std::vector<std::uint32_t> runs;
  for (std::size_t i : order) {
    colours.insert(s.discs[i].colour);
    if (runs.empty() || runs.back() != s.discs[i].colour) runs.push_back(s.discs[i].colour);
  }
  EXPECT_EQ(colours.size(), 2u);
  EXPECT_EQ(runs.size(), 6u);  // six bands
  for (std::size_t k = 2; k < runs.size(); ++k) EXPECT_EQ(runs[k], runs[k - 2]);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(colours.count(s.discs[i].colour), 0u) << "big disc " << i;
}

TEST_P(SeedScene, StartOfItsCase) {
  std::set<double> xs, ys;
  for (std::size_t i = 3; i < s.discs.size(); ++i) xs.insert(s.discs[i].x), ys.insert(s.discs[i].y);
  if (GetParam().grid) {
    EXPECT_EQ(xs.size(), 40u);
    EXPECT_EQ(ys.size(), 25u);
  } else {
    EXPECT_GT(xs.size(), 990u);  // poured at random
    EXPECT_GT(*ys.rbegin() - *ys.begin(), 0.9);  // over the whole box
  }
  // The big discs start at the bottom, under the small ones' mean height.
  double mean = 0;
  for (std::size_t i = 3; i < s.discs.size(); ++i) mean += s.discs[i].y / 1000;
  for (std::size_t i = 0; i < 3; ++i) EXPECT_LT(s.discs[i].y, mean);
}

TEST_P(SeedScene, IsPinned) {
  // The contract that a scene file means the same discs on every machine; update with
  // a commit message that says why if a generator changes on purpose.
  EXPECT_EQ(hash(s), GetParam().hash) << std::hex << hash(s);
}

INSTANTIATE_TEST_SUITE_P(Seed, SeedScene,
                         // The three poured scenes share one start (same seed and recipe):
                         // only their shaking differs.
                         ::testing::Values(SeedCase{"seed-vertical.json", Mode::vertical, false, 0xfd2f04632423ff28ull},
                                           SeedCase{"seed-horizontal.json", Mode::horizontal, false,
                                                    0xfd2f04632423ff28ull},
                                           SeedCase{"seed-shear.json", Mode::shear, false, 0xfd2f04632423ff28ull},
                                           SeedCase{"seed-grid.json", Mode::shear, true, 0xd53698a91c34e23bull}),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           n = n.substr(5, n.size() - 10);
                           return n;
                         });

}  // namespace
}  // namespace kinetri::scene
