// The interval shadow: its enclosures contain the exact trajectory where that is known in
// closed form (a bouncing disc), the double run stays inside them on simple motions, a
// chaotic gas reaches a horizon that more bits push later, and simultaneous impacts
// (Newton's cradle) are a horizon at once.
#include "verify/interval_shadow.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "kinetic/engine_scenes.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/scene/reader.hpp"
#include "support/verify_support.hpp"

namespace kinetri::verify {
namespace {

using kinetic::Engine;
using kinetic::EngineConfig;
using number::Mpfr;
namespace bmp = boost::multiprecision;

bool contains(const number::Interval& x, const Mpfr& v) {
  return Mpfr(bmp::lower(x)) <= v && v <= Mpfr(bmp::upper(x));
}

// A disc dropped from rest at height h bounces elastically with impacts at (2k + 1) t1,
// t1 = sqrt(2 (h - r) / g): between impacts y(t) = r + g t1 s - g s^2 / 2, s the time
// since the last impact. The enclosures contain this exact y (computed with 256 bits),
// the double impact times are within 1e-14 s of the enclosures (the double run's own
// rounding can put them a few ulps outside), and nothing is undetermined in ten
// bounces. (The enclosure widens about sixfold per bounce although the exact uncertainty
// grows only linearly: the wrapping effect of a plain interval run, docs/verifier.md.)
TEST(IntervalShadow, EnclosesTheExactBouncingDisc) {
  const double h = 0.5, r = 0.05, g = 9.81;
  EngineConfig c;
  c.gy = -g;
  c.discs.push_back({0.5, h, r, 1.0});
  // Exact reference first, at 256 bits (the shadow then sets its own precision).
  number::set_mpfr_bits(256);
  const Mpfr G = Mpfr(c.gy) * -1, t1 = sqrt(Mpfr(2) * (Mpfr(h) - Mpfr(r)) / G);
  std::vector<double> times;
  std::vector<Mpfr> exact_y;
  for (int k = 0; k < 10; ++k) {
    const Mpfr t_k = Mpfr(2 * k + 1) * t1;
    const double t = (t_k + Mpfr(0.3) * t1).convert_to<double>();
    const Mpfr s = Mpfr(t) - t_k;
    times.push_back(t);
    exact_y.push_back(Mpfr(r) + G * t1 * s - G * s * s / 2);
  }
  Engine<double> engine(c);
  IntervalShadow shadow(engine, 53);
  std::size_t next = 0;
  while (next < times.size()) {
    if (!engine.step(times[next], [&](const auto& e, const auto& ev) { shadow.observe(e, ev); })) {
      const auto y = shadow.position(0, times[next]).y;
      EXPECT_TRUE(contains(y, exact_y[next])) << "bounce " << next << ": [" << bmp::lower(y) << ", " << bmp::upper(y)
                                              << "] misses " << exact_y[next];
      ++next;
    }
  }
  const HorizonReport& rep = shadow.report();
  EXPECT_FALSE(rep.reached) << rep.horizon_reason;
  EXPECT_EQ(rep.impacts, 10u);
  EXPECT_LE(rep.worst_outside, 1e-14);
  EXPECT_LT(rep.max_time_width, 1e-6);
  std::printf("bouncing disc: widest time enclosure after 10 bounces %g s\n", rep.max_time_width);
}

// Two discs head-on in the box (all-pairs detection): the first impacts are determined,
// the double times stay within 1e-14 s of the enclosures, and the enclosures stay narrow.
TEST(IntervalShadow, HeadOnCollisionsStayDetermined) {
  EngineConfig c;
  c.discs.push_back({0.3, 0.5, 0.05, 1.0, 1.0, 0.0});
  c.discs.push_back({0.7, 0.5, 0.05, 1.0, -1.0, 0.0});
  HorizonRunSpec spec;
  spec.max_events = 8;
  const HorizonReport r = horizon_run(c, spec);
  EXPECT_FALSE(r.reached) << r.horizon_reason;
  EXPECT_EQ(r.impacts, 8u);
  EXPECT_LE(r.worst_outside, 1e-14);
  EXPECT_LT(r.max_time_width, 1e-9);
  ASSERT_FALSE(r.samples.empty());
  EXPECT_LT(r.samples.back().max_width, 1e-9);
  spec.max_events = 1000;
  const HorizonReport all = horizon_run(c, spec);
  std::printf("head-on: horizon after %llu impacts (%s)\n", static_cast<unsigned long long>(all.impacts),
              all.reached ? all.horizon_reason.c_str() : "not reached");
}

// A chaotic gas amplifies every rounding: the shadow reaches a horizon, widths grow
// by orders of magnitude on the way, and 113 bits push the horizon later than 53 do.
TEST(IntervalShadow, ChaoticGasHasAHorizonThatMoreBitsPushLater) {
  const EngineConfig c = kinetic::testing::lattice_gas(40, 1.0, 0.03, 0.05, 1.0, 7);
  HorizonReport r53, r113;
  ASSERT_NO_FATAL_FAILURE(testing::horizons_53_and_113(c, "horizon", r53, r113));
  ASSERT_GE(r53.samples.size(), 2u);
  EXPECT_GT(r53.samples.back().max_width, 1e6 * r53.samples[1].max_width);  // widths grow by orders
  EXPECT_EQ(r53.final_width.size(), 40u);
}

// Newton's cradle: the impacts along the row happen at one exact time, so no enclosure
// can order them.
TEST(IntervalShadow, SimultaneousImpactsAreAHorizon) {
  const auto s = scene::read_scene(std::string(KINETRI_SOURCE_DIR) + "/data/extremes/newtons-cradle.json");
  ASSERT_TRUE(s) << s.error().format();
  HorizonRunSpec spec;
  spec.max_events = 10000;
  const HorizonReport r = horizon_run(kinetic::engine_config(s.value()), spec);
  ASSERT_TRUE(r.reached);
  EXPECT_EQ(r.horizon_kind, "disc_disc");
  EXPECT_LE(r.impacts, 2u) << r.horizon_reason;
  std::printf("cradle: %s after %llu impacts\n", r.horizon_reason.c_str(), static_cast<unsigned long long>(r.impacts));
}

TEST(IntervalShadow, RefusesPrecisionBelowDouble) {
  EngineConfig c;
  c.discs.push_back({0.5, 0.5, 0.05, 1.0, 1.0, 0.0});
  Engine<double> engine(c);
  EXPECT_THROW(IntervalShadow(engine, 40), std::invalid_argument);
}

}  // namespace
}  // namespace kinetri::verify
