// The scene format's physics: materials, impact laws by pair, wall oscillations, tc, and
// how engine_config carries them to the engine; containment in the box at t = 0 (walls
// displaced) decided exactly; the poured generator, layers and grid radius ranges.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <set>

#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/number/types.hpp"
#include "kinetri/scene/exact_checks.hpp"
#include "kinetri/scene/portable_random.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri::scene {
namespace {

const std::string kData = std::string(KINETRI_SOURCE_DIR) + "/data/";

std::string box_with(const std::string& extra) {
  return R"({"kinetri_scene": 1, "box": {"width": 1, "height": 1})" + extra + "}";
}

Scene parse_ok(const std::string& text) {
  auto r = parse_scene(text, "t.json");
  EXPECT_TRUE(r.ok()) << r.error().format();
  return r.ok() ? r.value() : Scene{};
}

SceneError expect_error(const std::string& text) {
  auto r = parse_scene(text, "t.json");
  EXPECT_FALSE(r.ok()) << text;
  return r.ok() ? SceneError{} : r.error();
}

TEST(ScenePhysics, OldFilesKeepTheirMeaning) {
  // No friction, beta0 or contacts: empty laws, i.e. frictionless impacts with e =
  // restitution; static walls; the two built-in materials; the engine sees the same.
  for (const char* name : {"default", "gas-1024", "grid", "ring"}) {
    auto r = read_scene(kData + "scenes/" + name + ".json");
    ASSERT_TRUE(r.ok()) << r.error().format();
    const Scene& s = r.value();
    EXPECT_TRUE(s.laws.empty()) << name;
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[kDefaultMaterial].name, "default");
    EXPECT_EQ(s.materials[kWallMaterial].name, "wall");
    for (const SceneWall& w : s.walls) {
      EXPECT_FALSE(w.normal.active());
      EXPECT_FALSE(w.tangential.active());
      EXPECT_EQ(w.material, kWallMaterial);
    }
    for (const SceneDisc& d : s.discs) EXPECT_EQ(d.material, kDefaultMaterial);
    const SceneContactLaw l = s.law(0, 1);
    EXPECT_EQ(l.e, s.restitution);
    EXPECT_EQ(l.mu, 0.0);
    const kinetic::EngineConfig c = kinetic::engine_config(s);
    EXPECT_TRUE(c.laws.empty());
    EXPECT_EQ(c.restitution, s.restitution);
    for (const auto& w : c.walls) EXPECT_FALSE(w.normal.active() || w.tangential.active());
  }
}

TEST(ScenePhysics, DefaultsFillEveryPairAndContactsOverrideSymmetrically) {
  const Scene s = parse_ok(box_with(R"(, "restitution": 0.8, "friction": 0.3, "beta0": -0.2,
      "materials": {"steel": {"density": 78}, "glass": {"density": 26}},
      "contacts": [{"between": ["glass", "steel"], "restitution": 0.6, "friction": 0.4},
                   {"between": ["glass", "glass"], "beta0": 0.5}])"));
  // Order: the built-ins, then the declared materials by name.
  ASSERT_EQ(s.materials.size(), 4u);
  EXPECT_EQ(s.materials[2].name, "glass");
  EXPECT_EQ(s.materials[3].name, "steel");
  ASSERT_EQ(s.laws.size(), 16u);
  const std::uint32_t glass = *s.material_index("glass"), steel = *s.material_index("steel");
  for (std::uint32_t a = 0; a < 4; ++a)
    for (std::uint32_t b = 0; b < 4; ++b) {
      const SceneContactLaw l = s.law(a, b), t = s.law(b, a);
      EXPECT_EQ(l.e, t.e);
      EXPECT_EQ(l.mu, t.mu);
      EXPECT_EQ(l.beta0, t.beta0);
      const bool gs = (a == glass && b == steel) || (a == steel && b == glass), gg = a == glass && b == glass;
      EXPECT_EQ(l.e, gs ? 0.6 : 0.8);
      EXPECT_EQ(l.mu, gs ? 0.4 : 0.3);        // a contact inherits what it does not give
      EXPECT_EQ(l.beta0, gg ? 0.5 : -0.2);
    }
  const kinetic::EngineConfig c = kinetic::engine_config(s);
  EXPECT_EQ(c.materials, 4u);
  ASSERT_EQ(c.laws.size(), 16u);
  EXPECT_EQ(c.laws[glass * 4 + steel].e, 0.6);
  EXPECT_EQ(c.laws[steel * 4 + glass].mu, 0.4);
  EXPECT_EQ(c.laws[glass * 4 + glass].beta0, 0.5);
}

TEST(ScenePhysics, FrictionAloneMakesTheTableFromTheDefaults) {
  const Scene s = parse_ok(box_with(R"(, "restitution": 0.5, "friction": 0.5)"));
  ASSERT_EQ(s.laws.size(), 4u);
  for (const SceneContactLaw& l : s.laws) {
    EXPECT_EQ(l.e, 0.5);
    EXPECT_EQ(l.mu, 0.5);
    EXPECT_EQ(l.beta0, 0.0);
  }
}

TEST(ScenePhysics, MaterialsGiveDensityAndColourUnlessADiscGivesItsOwn) {
  const Scene s = parse_ok(box_with(R"(,
      "materials": {"glass": {"bulk_density": 2600, "thickness": 0.01, "colour": "#102030"},
                    "default": {"density": 5}},
      "discs": [{"x": 0.2, "y": 0.2, "r": 0.1, "material": "glass"},
                {"x": 0.5, "y": 0.2, "r": 0.1, "material": "glass", "density": 3, "colour": "red"},
                {"x": 0.8, "y": 0.2, "r": 0.1, "material": "glass", "mass": 7},
                {"x": 0.2, "y": 0.6, "r": 0.1}],
      "generators": [{"type": "grid", "rows": 1, "cols": 2, "origin": [0.5, 0.8], "spacing": 0.3, "radius": 0.1,
                      "material": "glass"}])"));
  const std::uint32_t glass = *s.material_index("glass");
  EXPECT_EQ(s.materials[glass].density, 2600 * 0.01);
  EXPECT_EQ(s.materials[glass].bulk_density, 2600.0);
  EXPECT_EQ(s.materials[glass].thickness, 0.01);
  ASSERT_EQ(s.discs.size(), 6u);
  EXPECT_EQ(s.discs[0].material, glass);
  EXPECT_EQ(s.discs[0].mass, 26.0 * std::numbers::pi * 0.1 * 0.1);
  EXPECT_EQ(s.discs[0].colour, 0x102030u);
  EXPECT_EQ(s.discs[1].mass, 3.0 * std::numbers::pi * 0.1 * 0.1);
  EXPECT_EQ(s.discs[1].colour, 0xc03030u);
  EXPECT_EQ(s.discs[2].mass, 7.0);
  EXPECT_EQ(s.discs[3].material, kDefaultMaterial);  // "default" redefined: density 5
  EXPECT_EQ(s.discs[3].mass, 5.0 * std::numbers::pi * 0.1 * 0.1);
  for (std::size_t i : {4u, 5u}) {
    EXPECT_EQ(s.discs[i].material, glass);
    EXPECT_EQ(s.discs[i].colour, 0x102030u);
  }
  const kinetic::EngineConfig c = kinetic::engine_config(s);
  EXPECT_EQ(c.discs[0].material, glass);
  EXPECT_EQ(c.discs[3].material, kDefaultMaterial);
}

TEST(ScenePhysics, WallsTcAndTheirEngineConfig) {
  const Scene s = parse_ok(box_with(R"(, "tc": 2e-5, "materials": {"steel": {"density": 1}},
      "walls": {"bottom": {"normal": {"amplitude": 0.01, "frequency": 20, "phase": 0.5}, "material": "steel"},
                "left": {"tangential": {"amplitude": 0.02, "frequency": 5}}})"));
  EXPECT_EQ(s.tc, 2e-5);
  EXPECT_EQ(s.walls[kBottom].normal.amplitude, 0.01);
  EXPECT_EQ(s.walls[kBottom].normal.frequency, 20.0);
  EXPECT_EQ(s.walls[kBottom].normal.phase, 0.5);
  EXPECT_EQ(s.walls[kBottom].material, *s.material_index("steel"));
  EXPECT_EQ(s.walls[kTop].material, kWallMaterial);
  EXPECT_EQ(s.walls[kLeft].tangential.amplitude, 0.02);
  EXPECT_EQ(s.walls[kLeft].tangential.phase, 0.0);
  EXPECT_DOUBLE_EQ(s.walls[kBottom].normal.peak_acceleration(), 0.01 * std::pow(2 * std::numbers::pi * 20, 2));
  const BoxAtZero b = s.box_at_zero();
  EXPECT_EQ(b.y0, 0.01 * portable_sin(0.5));
  EXPECT_EQ(b.x0, 0.0);  // tangential motion moves no wall off its line
  EXPECT_EQ(b.x1, 1.0);
  EXPECT_EQ(b.y1, 1.0);
  const kinetic::EngineConfig c = kinetic::engine_config(s);
  EXPECT_EQ(c.tc, 2e-5);
  EXPECT_EQ(c.walls[kinetri::scene::kBottom].normal.frequency, 20.0);
  EXPECT_EQ(c.walls[kBottom].normal.phase, 0.5);
  EXPECT_EQ(c.walls[kBottom].material, *s.material_index("steel"));
  EXPECT_EQ(c.walls[kLeft].tangential.amplitude, 0.02);
  EXPECT_TRUE(c.walls[kLeft].tangential.active());
  EXPECT_FALSE(c.walls[kRight].normal.active());
  EXPECT_EQ(parse_ok(box_with("")).tc, 1e-5);  // the engine's default
}

TEST(ScenePhysics, AnInactiveOscillationDisplacesNothing) {
  // f = 0 (or A = 0) is no motion in the engine, whatever the phase; so here too.
  const Scene s = parse_ok(box_with(R"(, "walls": {"bottom": {"normal": {"amplitude": 0.2, "frequency": 0,
      "phase": 1.5707963267948966}}}, "discs": [{"x": 0.5, "y": 0.1, "r": 0.1}])"));
  EXPECT_EQ(s.box_at_zero().y0, 0.0);
}

TEST(ScenePhysics, ContainmentIsInTheDisplacedBoxExactly) {
  // sin(pi/2 rounded) rounds to 1, so the floor starts at 0.25 and the top at 1 - 0.125.
  const std::string walls = R"(, "walls": {"bottom": {"normal": {"amplitude": 0.25, "frequency": 3,
      "phase": 1.5707963267948966}}, "top": {"normal": {"amplitude": 0.125, "frequency": 3,
      "phase": -1.5707963267948966}}}, )";
  ASSERT_EQ(portable_sin(1.5707963267948966), 1.0);
  const Scene s = parse_ok(box_with(walls + R"("discs": [{"x": 0.5, "y": 0.375, "r": 0.125},
      {"x": 0.5, "y": 0.75, "r": 0.125}])"));  // touching the floor and the ceiling is allowed
  EXPECT_EQ(s.box_at_zero().y0, 0.25);
  EXPECT_EQ(s.box_at_zero().y1, 0.875);
  // One ulp lower pokes through the floor.
  SceneError e = expect_error(box_with(walls + R"("discs": [{"x": 0.5, "y": 0.37499999999999994, "r": 0.125}])"));
  EXPECT_EQ(0.37499999999999994, std::nextafter(0.375, 0.0));
  EXPECT_EQ(e.path, "discs[0]");
  EXPECT_NE(e.message.find("[0.25, 0.875] (the walls at t = 0"), std::string::npos) << e.message;
  // A rounding case: 0.625 + 0.25000000000000006 rounds to 0.875 in double but is above it.
  e = expect_error(box_with(walls + R"("discs": [{"x": 0.5, "y": 0.625, "r": 0.25000000000000006}])"));
  EXPECT_EQ(0.625 + 0.25000000000000006, 0.875);
  EXPECT_EQ(e.path, "discs[0]");
}

TEST(ScenePhysics, GeneratorsFillTheDisplacedBox) {
  const Scene s = parse_ok(box_with(R"(, "walls": {"left": {"normal": {"amplitude": 0.2, "frequency": 1,
      "phase": 1.5707963267948966}}}, "generators": [{"type": "poured", "count": 200, "radius": 0.02}])"));
  ASSERT_EQ(s.discs.size(), 200u);
  for (const SceneDisc& d : s.discs) EXPECT_GE(d.x - d.r, 0.2);
}

TEST(ScenePhysics, OppositeWallsMustNotCloseTheBox) {
  auto walls = [](const std::string& a, const std::string& b) {
    return box_with(R"(, "walls": {"left": {"normal": {"amplitude": )" + a +
                    R"(, "frequency": 1}}, "right": {"normal": {"amplitude": )" + b + R"(, "frequency": 1}}})");
  };
  parse_ok(walls("0.5", "0.49999999999999994"));
  SceneError e = expect_error(walls("0.5", "0.5"));
  EXPECT_EQ(e.path, "walls.right.normal.amplitude");
  // Exact: 0.7 + 0.30000000000000004 rounds to 1 in double but is above it.
  EXPECT_EQ(0.7 + 0.30000000000000004, 1.0);
  e = expect_error(walls("0.7", "0.30000000000000004"));
  EXPECT_EQ(e.path, "walls.left.normal.amplitude");
  // And 0.7 + 0.29999999999999993 = 0.99999999999999993 < 1 exactly, accepted.
  parse_ok(walls("0.7", "0.29999999999999993"));
  // Tangential oscillations move no wall towards the other.
  parse_ok(box_with(R"(, "walls": {"left": {"tangential": {"amplitude": 5, "frequency": 1}},
      "right": {"tangential": {"amplitude": 5, "frequency": 1}}})"));
}

TEST(ScenePhysics, TheLargestDiscMustFitBetweenWallsAtTheirClosest) {
  const std::string walls = R"(, "walls": {"bottom": {"normal": {"amplitude": 0.25, "frequency": 2}},
      "top": {"normal": {"amplitude": 0.25, "frequency": 2}}}, )";
  parse_ok(box_with(walls + R"("discs": [{"x": 0.5, "y": 0.5, "r": 0.24}, {"x": 0.1, "y": 0.1, "r": 0.05}])"));
  SceneError e = expect_error(
      box_with(walls + R"("discs": [{"x": 0.1, "y": 0.1, "r": 0.05}, {"x": 0.5, "y": 0.5, "r": 0.25}])"));
  EXPECT_EQ(e.path, "discs[1]");  // diameter 0.5 = 1 - 0.25 - 0.25: it would be squeezed
  EXPECT_NE(e.message.find("crush"), std::string::npos);
}

TEST(ScenePhysics, ErrorsNameTheirPaths) {
  struct Case {
    std::string extra, path;
  };
  const Case cases[] = {
      {R"(, "friction": -1)", "friction"},
      {R"(, "friction": "Infinity")", "friction"},
      {R"(, "beta0": -1.5)", "beta0"},
      {R"(, "restitution": 0.5, "contacts": [{"between": ["default", "wall"], "friction": -0.1}])",
       "contacts[0].friction"},
      {R"(, "contacts": {"between": ["default", "wall"]})", "contacts"},
      {R"(, "contacts": [{"restitution": 0.5}])", "contacts[0].between"},
      {R"(, "contacts": [{"between": ["default", 3]}])", "contacts[0].between[1]"},
      {R"(, "contacts": [{"between": ["wall", "wal"]}])", "contacts[0].between[1]"},
      {R"(, "materials": {"glass": {"density": 1, "bulk_density": 2600}})", "materials.glass.bulk_density"},
      {R"(, "materials": {"glass": {"thickness": 0.01}})", "materials.glass.bulk_density"},
      {R"(, "materials": {"glass": {"bulk_density": 1e200, "thickness": 1e200}})", "materials.glass.bulk_density"},
      {R"(, "materials": {"glass": {"colour": "glassy"}})", "materials.glass.colour"},
      {R"(, "materials": {"": {"density": 1}})", "materials"},
      {R"(, "materials": [])", "materials"},
      {R"(, "walls": {"left": {"material": "steel"}})", "walls.left.material"},
      {R"(, "walls": {"left": {"normal": 0.01}})", "walls.left.normal"},
      {R"(, "walls": {"left": {"normal": {"frequency": 1}}})", "walls.left.normal.amplitude"},
      {R"(, "walls": {"left": {"normal": {"amplitude": 0.1, "frequency": -1}}})", "walls.left.normal.frequency"},
      {R"(, "walls": {"left": {"shake": {}}})", "walls.left.shake"},
      {R"(, "tc": "1e-5")", "tc"},
      {R"(, "discs": [{"x": 0.5, "y": 0.5, "r": 0.1, "material": 1}])", "discs[0].material"},
      {R"(, "generators": [{"type": "poured", "count": 1, "radius": 0.1, "speed": 1}])", "generators[0].speed"},
      {R"(, "generators": [{"type": "poured", "count": 1, "radius": 0.1, "material": "x"}])",
       "generators[0].material"},
      {R"(, "generators": [{"type": "poured", "count": 1, "radius": 0.1, "layers": {"bands": 2}}])",
       "generators[0].layers.colours"},
      {R"(, "generators": [{"type": "poured", "count": 1, "radius": 0.1, "layers": {"colours": ["red"]}}])",
       "generators[0].layers.bands"},
      {R"(, "generators": [{"type": "poured", "count": 1, "radius": 0.1, "layers": {"bands": 2, "colours": []}}])",
       "generators[0].layers.colours"},
      {R"(, "generators": [{"type": "ring", "count": 4, "centre": [0.5, 0.5], "ring_radius": 0.3, "radius": 0.05,
           "layers": {"bands": 2, "colours": ["red", "nope"]}}])",
       "generators[0].layers.colours[1]"},
  };
  for (const Case& c : cases) {
    const SceneError e = expect_error(box_with(c.extra));
    EXPECT_EQ(e.path, c.path) << c.extra << "\n" << e.format();
    EXPECT_FALSE(e.message.empty());
  }
}

TEST(ScenePhysics, AtMost256Materials) {
  std::string m;
  for (int i = 0; i < 254; ++i) m += (i ? ", \"m" : "\"m") + std::to_string(1000 + i) + "\": {}";
  parse_ok(box_with(", \"materials\": {" + m + "}"));
  const SceneError e = expect_error(box_with(", \"materials\": {" + m + ", \"zz\": {}}"));
  EXPECT_EQ(e.path, "materials.zz");
}

TEST(ScenePhysics, MessagesStayOneShortLine) {
  // A key with a newline and a very long one: escaped and cut, never printed raw.
  SceneError e = expect_error(box_with(R"(, "bad\nkey": 1)"));
  EXPECT_EQ(e.path, "bad\\x0akey");
  e = expect_error(box_with(", \"" + std::string(5000, 'k') + "\": 1"));
  EXPECT_LT(e.format().size(), 400u);
  e = expect_error(box_with(R"(, "discs": [{"x": 0.5, "y": 0.5, "r": 0.1, "material": "caf\u00e9\u00e9\u00e9"}])"));
  EXPECT_NE(e.message.find("caf\xc3\xa9\xc3\xa9\xc3\xa9"), std::string::npos) << e.message;  // UTF-8 kept
}

TEST(ScenePoured, PlacesAtRestWithoutOverlapAndDeterministically) {
  const std::string text = box_with(R"(, "seed": 7, "generators": [{"type": "poured", "count": 300,
      "radius": [0.005, 0.02], "region": [0, 0.5, 1, 1], "w": 1}])");
  const Scene a = parse_ok(text), b = parse_ok(text);
  ASSERT_EQ(a.discs.size(), 300u);
  for (std::size_t i = 0; i < a.discs.size(); ++i) {
    const SceneDisc& d = a.discs[i];
    EXPECT_EQ(d.vx, 0.0);
    EXPECT_EQ(d.vy, 0.0);
    EXPECT_EQ(d.w, 1.0);
    EXPECT_TRUE(inside_rect(d.x, d.y, d.r, 0, 0.5, 1, 1));
    EXPECT_TRUE(d.r >= 0.005 && d.r <= 0.02);
    EXPECT_EQ(d.x, b.discs[i].x);
    EXPECT_EQ(d.r, b.discs[i].r);
    for (std::size_t j = 0; j < i; ++j)
      ASSERT_FALSE(discs_overlap(d.x, d.y, d.r, a.discs[j].x, a.discs[j].y, a.discs[j].r)) << i << " " << j;
  }
  // Poured is random at rest: the same placements as a random generator of that seed.
  const Scene r = parse_ok(box_with(R"(, "seed": 7, "generators": [{"type": "random", "count": 300,
      "radius": [0.005, 0.02], "region": [0, 0.5, 1, 1], "w": 1}])"));
  for (std::size_t i = 0; i < r.discs.size(); ++i) EXPECT_EQ(r.discs[i].y, a.discs[i].y);
}

TEST(SceneLayers, BandsOfEqualHeightAlternateFromTheBottomUp) {
  const Scene s = parse_ok(box_with(R"(, "generators": [{"type": "poured", "count": 400, "radius": 0.01,
      "layers": {"bands": 5, "colours": ["red", "blue"]}}])"));
  double lo = 1, hi = 0;
  for (const SceneDisc& d : s.discs) lo = std::min(lo, d.y), hi = std::max(hi, d.y);
  for (const SceneDisc& d : s.discs) {
    const int band = std::min(4, static_cast<int>(std::floor(5 * (d.y - lo) / (hi - lo))));
    EXPECT_EQ(d.colour, band % 2 == 0 ? 0xc03030u : 0x3060c0u) << d.y;
  }
  // A grid: every row one colour, rows coloured in runs.
  const Scene g = parse_ok(box_with(R"(, "generators": [{"type": "grid", "rows": 10, "cols": 10, "origin": [0.05, 0.05],
      "spacing": 0.1, "radius": [0.02, 0.04], "seed": 3, "layers": {"bands": 5, "colours": ["red", "blue", "green"]}}])"));
  ASSERT_EQ(g.discs.size(), 100u);
  for (int row = 0; row < 10; ++row) {
    const std::uint32_t want = std::array{0xc03030u, 0x3060c0u, 0x30a040u}[(row / 2) % 3];
    for (int col = 0; col < 10; ++col) EXPECT_EQ(g.discs[row * 10 + col].colour, want) << row << " " << col;
  }
}

TEST(SceneGrid, RadiusRangeDrawsEachDiscInTheRange) {
  const std::string text = box_with(R"(, "generators": [{"type": "grid", "rows": 10, "cols": 10,
      "origin": [0.05, 0.05], "spacing": 0.1, "radius": [0.02, 0.04], "seed": 11}])");
  const Scene s = parse_ok(text);
  std::set<double> radii;
  for (const SceneDisc& d : s.discs) {
    EXPECT_TRUE(d.r >= 0.02 && d.r <= 0.04) << d.r;
    radii.insert(d.r);
  }
  EXPECT_GT(radii.size(), 90u);
  const Scene t = parse_ok(text);
  for (std::size_t i = 0; i < s.discs.size(); ++i) EXPECT_EQ(s.discs[i].r, t.discs[i].r);
}

// Containment in a displaced box agrees with rational arithmetic for every nudge of a
// disc that touches the displaced floor.
RC_GTEST_PROP(ScenePhysicsProp, DisplacedFloorContainmentIsExact, ()) {
  const double amp = *rc::gen::inRange(1, 400) / 1000.0;
  const double phase = *rc::gen::inRange(-3000, 3000) / 1000.0;
  const double r = *rc::gen::inRange(1, 100) / 1000.0;
  const int nudge = *rc::gen::inRange(-3, 4);
  Scene s;
  s.width = s.height = 1;
  s.walls[kBottom].normal = {amp, 1, phase};
  const double y0 = s.box_at_zero().y0;
  double y = y0 + r;
  for (int k = 0; k < std::abs(nudge); ++k) y = std::nextafter(y, nudge > 0 ? 2.0 : -2.0);
  s.discs.push_back({0.5, y, r, 1});
  s.origins.push_back({-1, 0});
  using number::Rational;
  const bool inside = Rational(y) - Rational(r) >= Rational(y0) && Rational(y) + Rational(r) <= Rational(1.0);
  RC_ASSERT(validate_discs(s, "p").ok() == inside);
}

}  // namespace
}  // namespace kinetri::scene
