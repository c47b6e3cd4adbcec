// The pressure measurements (src/kinetri/measure/, docs/pressure.md): block averaging on
// synthetic series with a known answer; the engine's impact reports satisfy the exact
// virial identity in four number types; the collision virial agrees with the momentum
// flux measured across fixed lines (and with the walls' momentum flux) within the
// block-averaged error; kT is KE / N; collision rate, mean free time and the Enskog
// contact relation agree; Z tends to the ideal gas at low density; gas-1024's Z next to
// Henderson's equation of state (printed, not asserted); and kinetri run's summary block.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/run_command.hpp"
#include "kinetri/kinetic/engine.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/measure/block_average.hpp"
#include "kinetri/measure/pressure.hpp"
#include "kinetri/number/types.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri {
namespace {

using kinetic::Engine;
using kinetic::EngineConfig;
using kinetic::ImpactRecord;
using measure::BlockEstimate;
using number::Float128;
using number::Mpfr;

// An elastic gas of n equal discs at packing fraction eta in a unit box (the scene
// reader's gas generator: a lattice fill with Maxwell velocities, rms speed 1 m/s).
EngineConfig gas(int n, double eta, std::uint64_t seed) {
  const std::string text = R"({"kinetri_scene": 1, "name": "pressure-test", "box": {"width": 1, "height": 1},
    "restitution": 1.0, "generators": [{"type": "gas", "count": )" +
                           std::to_string(n) + R"(, "packing_fraction": )" + std::to_string(eta) +
                           R"(, "speed": 1.0, "seed": )" + std::to_string(seed) + "}]}";
  auto s = scene::parse_scene(text, "pressure-test.json");
  if (!s) throw std::runtime_error(s.error().format());
  return kinetic::engine_config(s.value());
}

// --- block averaging -------------------------------------------------------------------

TEST(BlockAverage, IndependentSamplesGiveTheMeanAndSigmaOverSqrtN) {
  // 400 repetitions of 20,000 N(3, 2^2) samples in 20 blocks: the error estimate must be
  // sigma / sqrt(n) = 0.01414 on average (its own spread with 20 blocks is ~16% / sqrt(400)),
  // and the mean must fall within 3 errors of 3 about 99.7% of the time.
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> normal(3.0, 2.0);
  const int reps = 400, n = 20000;
  double sum_err2 = 0;
  int outside = 0;
  std::vector<double> x(n);
  for (int r = 0; r < reps; ++r) {
    for (double& v : x) v = normal(rng);
    const BlockEstimate e = measure::block_average(x, 20);
    ASSERT_EQ(e.blocks, 20u);
    sum_err2 += e.error * e.error;
    if (std::fabs(e.mean - 3.0) > 3 * e.error) ++outside;
  }
  const double rms_err = std::sqrt(sum_err2 / reps), expected = 2.0 / std::sqrt(double(n));
  EXPECT_NEAR(rms_err / expected, 1.0, 0.05);
  EXPECT_LE(outside, 8) << "expected about 0.3% + t-distribution tails of " << reps;
}

TEST(BlockAverage, CorrelatedSamplesNeedBlocksLongerThanTheCorrelationTime) {
  // AR(1): x_k = rho x_{k-1} + sqrt(1 - rho^2) N(0, 1), unit variance, rho = 0.9. The
  // variance of the mean of n samples is (1 + rho) / (1 - rho) / n = 19 / n for n >> 1:
  // the naive sigma / sqrt(n) underestimates the error by sqrt(19) = 4.4; 20 blocks of
  // 5,000 samples (correlation time ~10) recover it.
  std::mt19937_64 rng(777);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double rho = 0.9;
  const int reps = 300, n = 100000;
  double sum_err2 = 0, sum_naive2 = 0, sum_dev2 = 0;
  std::vector<double> x(n);
  for (int r = 0; r < reps; ++r) {
    double v = normal(rng);
    for (double& s : x) s = v = rho * v + std::sqrt(1 - rho * rho) * normal(rng);
    const BlockEstimate e = measure::block_average(x, 20);
    const BlockEstimate naive = measure::block_average(x, n);  // one sample per block
    sum_err2 += e.error * e.error;
    sum_naive2 += naive.error * naive.error;
    sum_dev2 += e.mean * e.mean;
  }
  const double expected = std::sqrt(19.0 / n);
  EXPECT_NEAR(std::sqrt(sum_err2 / reps) / expected, 1.0, 0.06);
  EXPECT_NEAR(std::sqrt(sum_dev2 / reps) / expected, 1.0, 0.15) << "the actual scatter of the means";
  EXPECT_NEAR(std::sqrt(sum_naive2 / reps) / expected, 1 / std::sqrt(19.0), 0.02) << "the naive estimate";
}

TEST(BlockAverage, EdgeCases) {
  const std::vector<double> one{5.0};
  const BlockEstimate a = measure::block_mean(one);
  EXPECT_EQ(a.mean, 5.0);
  EXPECT_TRUE(std::isnan(a.error));
  EXPECT_EQ(measure::block_average(one, 2).blocks, 0u);
  // Blocks of equal weight: the 7th sample is dropped.
  const std::vector<double> seven{1, 1, 1, 3, 3, 3, 100};
  const BlockEstimate b = measure::block_average(seven, 2);
  EXPECT_EQ(b.mean, 2.0);
  EXPECT_DOUBLE_EQ(b.error, 1.0);  // s = sqrt(2), / sqrt(2)
}

TEST(Henderson, KnownValues) {
  EXPECT_DOUBLE_EQ(measure::henderson_z(0.0), 1.0);
  EXPECT_NEAR(measure::henderson_z(0.5), 4.125, 1e-12);     // (1 + 1/32) / (1/4)
  EXPECT_NEAR(measure::henderson_z(0.3), 2.0638, 1e-4);     // 1.01125 / 0.49
  EXPECT_NEAR(measure::henderson_z(0.01), 1.0203, 1e-4);    // ~ 1 + 2 eta: B2 = pi sigma^2 / 2
}

// --- the exact virial identity, every number type --------------------------------------

// d/dt sum_i m_i v_i . c_i = 2 KE between impacts, and an impact changes the sum by
// dp . r (disc-disc: dp . (c_i - c_j)) or dp . c_i (wall). So over any stretch
//   G(t1) - G(t0) = 2 KE (t1 - t0) + sum_impacts (r . dp, or c . dp at walls),
// exactly up to rounding: a check of what the impact observer reports.
template <class T>
class VirialIdentity : public ::testing::Test {
 protected:
  void SetUp() override { number::set_mpfr_bits(256); }
};
using FloatTypes = ::testing::Types<double, long double, Float128, Mpfr>;
TYPED_TEST_SUITE(VirialIdentity, FloatTypes);

TYPED_TEST(VirialIdentity, ImpactReportsAccountForTheChangeOfSumMvDotC) {
  using T = TypeParam;
  using Traits = number::NumberTraits<T>;
  Engine<T> engine(gas(40, 0.3, 5));
  auto g_sum = [&] {
    T g(0);
    for (std::uint32_t i = 0; i < engine.size(); ++i) {
      const auto p = engine.position(i), v = engine.velocity(i);
      g += engine.mass(i) * (v.x * p.x + v.y * p.y);
    }
    return g;
  };
  engine.run(0.05, 100000);  // leave the lattice start
  const T g0 = g_sum(), t0 = engine.now(), ke = measure::translational_kT(engine) * T(40);
  T impacts(0), scale(0);
  std::uint64_t walls = 0, pairs = 0;
  engine.set_impact_observer([&](const ImpactRecord<T>& r) {
    const T term = r.wall ? r.centre.x * r.dp.x + r.centre.y * r.dp.y : r.r.x * r.dp.x + r.r.y * r.dp.y;
    impacts += term;
    scale += Traits::abs(term);
    ++(r.wall ? walls : pairs);
  });
  engine.run(10.0, 4000);
  ASSERT_TRUE(engine.error().empty()) << engine.error();
  ASSERT_GT(walls, 20u);
  ASSERT_GT(pairs, 500u);
  const T lhs = g_sum() - g0, rhs = T(2) * ke * (engine.now() - t0) + impacts;
  const double residual = Traits::to_double(Traits::abs(lhs - rhs)) / Traits::to_double(scale);
  T eps(1);  // the unit roundoff of T, whatever its precision
  while (T(1) + eps / T(2) != T(1)) eps /= T(2);
  std::printf("[%s] %llu disc-disc and %llu wall impacts: relative residual %.3g\n", Traits::name().c_str(),
              static_cast<unsigned long long>(pairs), static_cast<unsigned long long>(walls), residual);
  // A few thousand terms and ~40 products per term: far below 1e4 roundoffs.
  EXPECT_LT(residual, 1e4 * Traits::to_double(eps));
}

TEST(ImpactObserver, ChangesNothing) {
  // The same run with and without a (counting) observer: the same events, bit for bit.
  Engine<double> plain(gas(60, 0.4, 9)), observed(gas(60, 0.4, 9));
  std::uint64_t reports = 0;
  observed.set_impact_observer([&](const ImpactRecord<double>&) { ++reports; });
  plain.run(5.0, 20000);
  observed.run(5.0, 20000);
  EXPECT_EQ(plain.event_hash(), observed.event_hash());
  EXPECT_EQ(plain.now(), observed.now());
  const auto& c = observed.counts();
  EXPECT_GT(reports, 0u);
  EXPECT_LE(reports, c.disc_disc + c.disc_wall);  // receding contacts are not reported
  EXPECT_GE(reports, (c.disc_disc + c.disc_wall) * 99 / 100);
  for (std::uint32_t i = 0; i < 60; ++i) {
    EXPECT_EQ(plain.position(i).x, observed.position(i).x);
    EXPECT_EQ(plain.velocity(i).y, observed.velocity(i).y);
  }
}

// --- virial against the momentum flux across fixed lines -------------------------------

// The momentum flux through the line x = c (or y = c) in time blocks: the kinetic part,
// m |v_x| for every disc that crosses it, and the collisional part, the impulse a disc on
// one side gives its partner on the other. In steady state it is the force per length the
// line transmits, P_xx, the same at every c, and equal to the force on the walls parallel
// to it. Measured from engine state after each event, not from the pressure meter.
class LineFlux {
 public:
  LineFlux(const Engine<double>& engine, double t0, double t1, std::size_t blocks)
      : t0_(t0), dt_((t1 - t0) / blocks), kin_{std::vector<double>(blocks), std::vector<double>(blocks)},
        col_{std::vector<double>(blocks), std::vector<double>(blocks)} {
    for (std::uint32_t i = 0; i < engine.size(); ++i)
      state_.push_back({engine.position(i), engine.velocity(i)});
  }
  // Called from the impact observer (state before the impact).
  void impact(const ImpactRecord<double>& r) {
    touched_.push_back(r.disc);
    if (r.wall) return;
    touched_.push_back(r.partner);
    const std::ptrdiff_t b = block(r.time);
    if (b < 0) return;
    const double ci[2] = {r.centre.x, r.centre.y}, cj[2] = {r.centre.x - r.r.x, r.centre.y - r.r.y};
    const double dp[2] = {r.dp.x, r.dp.y};
    for (int axis = 0; axis < 2; ++axis) {
      const bool i_right = ci[axis] >= 0.5, j_right = cj[axis] >= 0.5;
      if (i_right == j_right) continue;
      col_[axis][b] += i_right ? dp[axis] : -dp[axis];  // the impulse on the disc beyond the line
    }
  }
  // Called from the event observer: the touched discs' free flights up to now.
  void after_event(const Engine<double>& engine) {
    for (std::uint32_t i : touched_) advance(engine, i);
    touched_.clear();
  }
  void finish(const Engine<double>& engine) {
    for (std::uint32_t i = 0; i < engine.size(); ++i) advance(engine, i);
  }
  // P along axis (0: P_xx through x = 1/2, 1: P_yy through y = 1/2) in block b, unit box.
  double pressure(int axis, std::size_t b) const { return (kin_[axis][b] + col_[axis][b]) / dt_; }
  double kinetic_share(int axis) const {
    double k = 0, all = 0;
    for (std::size_t b = 0; b < kin_[axis].size(); ++b) {
      k += kin_[axis][b];
      all += kin_[axis][b] + col_[axis][b];
    }
    return k / all;
  }

 private:
  struct State {
    kinetic::Vec2<double> p, v;
  };
  std::ptrdiff_t block(double t) const {
    const double k = std::floor((t - t0_) / dt_);
    return t >= t0_ && k < static_cast<double>(kin_[0].size()) ? static_cast<std::ptrdiff_t>(k) : -1;
  }
  void advance(const Engine<double>& engine, std::uint32_t i) {
    State& s = state_[i];
    const kinetic::Vec2<double> p = engine.position(i);
    const double from[2] = {s.p.x, s.p.y}, to[2] = {p.x, p.y}, v[2] = {s.v.x, s.v.y};
    for (int axis = 0; axis < 2; ++axis) {
      if ((from[axis] >= 0.5) == (to[axis] >= 0.5)) continue;
      // One straight flight crosses the line once, at engine.now() - (to - 1/2) / v.
      const std::ptrdiff_t b = block(engine.now() - (to[axis] - 0.5) / v[axis]);
      if (b >= 0) kin_[axis][b] += engine.mass(i) * std::fabs(v[axis]);
    }
    s = {p, engine.velocity(i)};
  }
  double t0_, dt_;
  std::array<std::vector<double>, 2> kin_, col_;
  std::vector<State> state_;
  std::vector<std::uint32_t> touched_;
};

struct GasRun {
  measure::PressureResult result;
  std::vector<double> pxx, pyy;  // line fluxes per block
  double radius, mass, kT;
  double mean_interval;  // mean time between successive collisions of one disc
  std::uint64_t events;
};

// Runs an n-disc gas at eta, equilibrates for t0 and measures over [t0, t1] in 20 blocks.
GasRun measure_gas(int n, double eta, std::uint64_t seed, double t0, double t1) {
  const std::size_t blocks = 20;
  Engine<double> engine(gas(n, eta, seed));
  engine.run(t0, ~0ull);
  measure::PressureMeter<double> meter(t0, t1, blocks, n, 1.0, 1.0);
  LineFlux line(engine, t0, t1, blocks);
  std::vector<double> last(n, -1);
  double interval_sum = 0;
  std::uint64_t intervals = 0;
  engine.set_impact_observer([&](const ImpactRecord<double>& r) {
    meter.record(r);
    line.impact(r);
    if (r.wall) return;
    for (std::uint32_t k : {r.disc, r.partner}) {
      if (last[k] >= 0) {
        interval_sum += r.time - last[k];
        ++intervals;
      }
      last[k] = r.time;
    }
  });
  const auto start = std::chrono::steady_clock::now();
  engine.run(t1, ~0ull, [&](const Engine<double>& e, const kinetic::Event<double>&) { line.after_event(e); });
  EXPECT_TRUE(engine.error().empty()) << engine.error();
  line.finish(engine);
  GasRun out;
  out.radius = engine.radius(0);
  out.mass = engine.mass(0);
  out.kT = measure::translational_kT(engine);
  out.result = meter.result(engine.now(), out.kT);
  out.events = engine.counts().total;
  out.mean_interval = interval_sum / intervals;
  for (std::size_t b = 0; b < blocks; ++b) {
    out.pxx.push_back(line.pressure(0, b));
    out.pyy.push_back(line.pressure(1, b));
  }
  const measure::PressureResult& m = out.result;
  std::printf("  %d discs, eta %.3g, %.3g s after %.3g s: Z %.4f +- %.4f (virial), %.4f +- %.4f (walls), "
              "Henderson %.4f; rate %.4g +- %.2g /s, mean free time %.4g +- %.2g s\n"
              "  line flux: kinetic share of P_xx %.3f, P_yy %.3f; %.3g s wall for %llu events\n",
              n, eta, t1 - t0, t0, m.z.mean, m.z.error, m.z_wall.mean, m.z_wall.error,
              measure::henderson_z(eta),
              m.collision_rate.mean, m.collision_rate.error, m.mean_free_time, m.mean_free_time_error,
              line.kinetic_share(0), line.kinetic_share(1),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              static_cast<unsigned long long>(out.events));
  return out;
}

// Mean and block error of a - b, block by block (the two fluctuate together).
BlockEstimate difference(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) d[k] = a[k] - b[k];
  return measure::block_mean(d);
}

// The checks on one run of 200 discs at eta = 0.3 in the unit box, 100 s after 2 s (4e5
// collisions); one test, because ctest runs every test in its own process.
void virial_agrees_with_the_momentum_flux_across_fixed_lines(const GasRun& g);
void wall_pressure_is_the_momentum_flux_across_a_line(const GasRun& g);
void kT_is_the_kinetic_energy_per_disc(const GasRun& g);
void collision_rate_mean_free_time_and_the_enskog_relation(const GasRun& g);

TEST(Pressure, GasAtPackingFraction03) {
  const GasRun g = measure_gas(200, 0.3, 3, 2.0, 102.0);
  {
    SCOPED_TRACE("virial against the line fluxes");
    virial_agrees_with_the_momentum_flux_across_fixed_lines(g);
  }
  {
    SCOPED_TRACE("walls against the line fluxes");
    wall_pressure_is_the_momentum_flux_across_a_line(g);
  }
  {
    SCOPED_TRACE("kT");
    kT_is_the_kinetic_energy_per_disc(g);
  }
  {
    SCOPED_TRACE("collision rate");
    collision_rate_mean_free_time_and_the_enskog_relation(g);
  }
}

void virial_agrees_with_the_momentum_flux_across_fixed_lines(const GasRun& g) {
  // The virial theorem in the walled box: N kT + sum r.dp / (2 t) = (wall virial) / 2 =
  // [F_x (W - 2r) + F_y (H - 2r)] / 2, F_x the mean force on a side wall, since the walls
  // stop centres at r from the wall line (equal discs). Momentum balance of the gas
  // between a side wall and the line x = 1/2 gives F_x = P_xx H. So the collision virial
  // is predicted from the line fluxes alone; compared block by block.
  const measure::PressureResult& m = g.result;
  ASSERT_EQ(m.blocks, 20u);
  const double nkt = 200 * g.kT, r = g.radius;
  std::vector<double> virial, predicted;
  for (std::size_t b = 0; b < m.blocks; ++b) {
    virial.push_back(m.z_blocks[b] * nkt);  // P A = Z N kT
    predicted.push_back((g.pxx[b] * (1 - 2 * r) + g.pyy[b] * (1 - 2 * r)) / 2);
  }
  const BlockEstimate d = difference(virial, predicted);
  const BlockEstimate v = measure::block_mean(virial);
  std::printf("  virial %.5g, from the line fluxes %.5g: difference %.3g +- %.2g (%.2g%%)\n", v.mean,
              v.mean - d.mean, d.mean, d.error, 100 * d.mean / v.mean);
  EXPECT_LT(std::fabs(d.mean), 3 * d.error);
  // Not vacuous: ignoring the 2r the centres keep from the walls is a 2r / W = 4% error,
  // many standard errors.
  EXPECT_GT(2 * r * v.mean, 10 * d.error);
  // The line fluxes in x and y agree (isotropy), and they include a collisional part.
  const BlockEstimate xy = difference(g.pxx, g.pyy);
  EXPECT_LT(std::fabs(xy.mean), 3 * xy.error);
}

void wall_pressure_is_the_momentum_flux_across_a_line(const GasRun& g) {
  // The walls' momentum flux per length against the fluxes through x = 1/2 and y = 1/2:
  // P_wall = (2 P_xx H + 2 P_yy W) / perimeter, by momentum balance of each half.
  const measure::PressureResult& m = g.result;
  const double nkt = 200 * g.kT;
  std::vector<double> wall, line;
  for (std::size_t b = 0; b < m.blocks; ++b) {
    wall.push_back(m.z_wall_blocks[b] * nkt);  // P_wall A, A = 1
    line.push_back((2 * g.pxx[b] + 2 * g.pyy[b]) / 4);
  }
  const BlockEstimate d = difference(wall, line);
  std::printf("  wall pressure %.5g, line %.5g: difference %.3g +- %.2g\n", measure::block_mean(wall).mean,
              measure::block_mean(line).mean, d.mean, d.error);
  EXPECT_LT(std::fabs(d.mean), 3 * d.error);
}

void kT_is_the_kinetic_energy_per_disc(const GasRun& g) {
  EXPECT_EQ(g.result.kT, g.kT);
  // The gas generator scales to rms speed 1 m/s: KE / N = m <v^2> / 2 = m / 2 at any time
  // (elastic, no gravity), to rounding.
  EXPECT_NEAR(g.kT / (g.mass / 2), 1.0, 1e-12);
  // And translational_kT is sum m v^2 / 2 / N, operation for operation.
  Engine<double> engine(gas(50, 0.2, 8));
  engine.run(0.3, ~0ull);
  double ke = 0;
  for (std::uint32_t i = 0; i < 50; ++i) {
    const auto v = engine.velocity(i);
    ke += engine.mass(i) * (v.x * v.x + v.y * v.y) / 2;
  }
  EXPECT_EQ(measure::translational_kT(engine), ke / 50);
  EXPECT_EQ(engine.ledger().kinetic / 50, ke / 50);
}

void collision_rate_mean_free_time_and_the_enskog_relation(const GasRun& g) {
  const measure::PressureResult& m = g.result;
  // Definitions: rate = 2 C / (N t), mean free time = 1 / rate, its error by the delta method.
  EXPECT_NEAR(m.collision_rate.mean * m.mean_free_time, 1.0, 1e-12);
  const double rate = m.collision_rate.mean;
  EXPECT_NEAR(m.mean_free_time_error / m.mean_free_time, m.collision_rate.error / rate, 1e-12);
  EXPECT_NEAR(rate, 2.0 * m.collisions / (200 * m.measured_time), 1e-9 * rate);
  // The mean free time is the mean interval between successive collisions of one disc
  // (measured from each disc's own collision times: ~1e6 intervals, N fewer than 2 C).
  // They differ only by the partial intervals at the window's ends: relative
  // O(N / 2C + 2 tau / t) ~ 1e-4 here.
  EXPECT_NEAR(g.mean_interval / m.mean_free_time, 1.0, 1e-3);
  // Both the virial and the collision rate are the contact density times a flux: in
  // equilibrium (Maxwell velocities independent of positions) each collision brings
  // r.dp = sigma m g_n with <g_n> over collisions sqrt(pi kT / m), so
  //   Z - 1 = omega sigma sqrt(pi m / kT) / 4   (omega the rate per disc, sigma = 2r),
  // exact for equal discs in equilibrium up to O(1/N) microcanonical corrections.
  const double c = 2 * g.radius * std::sqrt(std::numbers::pi * g.mass / g.kT) / 4;
  std::vector<double> from_rate(m.blocks), z_minus_1(m.blocks);
  for (std::size_t b = 0; b < m.blocks; ++b) {
    from_rate[b] = m.rate_blocks[b] * c;
    z_minus_1[b] = m.z_blocks[b] - 1;
  }
  const BlockEstimate d = difference(z_minus_1, from_rate);
  std::printf("  Z - 1 = %.5f (virial), %.5f (from the collision rate): difference %.2g +- %.2g\n",
              m.z.mean - 1, measure::block_mean(from_rate).mean, d.mean, d.error);
  EXPECT_LT(std::fabs(d.mean), 3 * d.error);
}

TEST(Pressure, LowDensityTendsToTheIdealGas) {
  // eta = 0.01: Z - 1 = 2 eta + O(eta^2) (B2 = pi sigma^2 / 2), Henderson 1.0203, and the
  // collision virial finds it (the walls change the contact density only at O(eta r L / A)).
  // The walls see a nearly ideal gas of N centres spread over the accessible
  // (W - 2r)(H - 2r) at pressure P = N kT Z(eta') / A', eta' = eta A / A', pushing on the
  // accessible length W - 2r of each wall: P_wall = P L' / L over the whole perimeter, so
  // Z_wall = Z(eta') A (1 - 2r) / A' = Z(eta') / (1 - 2r) in the unit box.
  const GasRun g = measure_gas(200, 0.01, 4, 2.0, 62.0);
  const measure::PressureResult& m = g.result;
  ASSERT_EQ(m.blocks, 20u);
  EXPECT_LT(std::fabs(m.z.mean - measure::henderson_z(0.01)), 3 * m.z.error);
  EXPECT_LT(m.z.error, 0.005);
  EXPECT_NEAR(m.z.mean, 1.0, 0.03);
  const double accessible = (1 - 2 * g.radius) * (1 - 2 * g.radius);
  const double ideal_walls = measure::henderson_z(0.01 / accessible) / (1 - 2 * g.radius);
  std::printf("  walls: %.4f +- %.4f, ideal gas in the accessible area %.4f\n", m.z_wall.mean, m.z_wall.error,
              ideal_walls);
  EXPECT_LT(std::fabs(m.z_wall.mean - ideal_walls), 3 * m.z_wall.error);
}

TEST(Pressure, Gas1024NextToHenderson) {
  // The benchmark scene (walled, eta = 0.5): printed, not asserted (walls shift both
  // estimates by O(r L / A) ~ 5%; docs/pressure.md).
  auto s = scene::read_scene(std::string(KINETRI_SOURCE_DIR) + "/data/scenes/gas-1024.json");
  ASSERT_TRUE(s) << s.error().format();
  Engine<double> engine(kinetic::engine_config(s.value()));
  const double t0 = 0.5, t1 = 2.5;
  engine.run(t0, ~0ull);
  measure::PressureMeter<double> meter(t0, t1, 20, 1024, 1.0, 1.0);
  engine.set_impact_observer([&](const ImpactRecord<double>& r) { meter.record(r); });
  const auto start = std::chrono::steady_clock::now();
  // The density of centres in the middle square [1/4, 3/4]^2, sampled every 10 ms (the
  // run in stretches has the same events as one run: run() only moves the clock).
  std::vector<double> middle;
  for (int k = 1; k <= 200; ++k) {
    engine.run(t0 + (t1 - t0) * k / 200, ~0ull);
    int inside = 0;
    for (std::uint32_t i = 0; i < engine.size(); ++i) {
      const auto p = engine.position(i);
      inside += p.x >= 0.25 && p.x < 0.75 && p.y >= 0.25 && p.y < 0.75;
    }
    middle.push_back(inside / 0.25);
  }
  ASSERT_TRUE(engine.error().empty()) << engine.error();
  const double kT = measure::translational_kT(engine);
  const measure::PressureResult m = meter.result(engine.now(), kT);
  ASSERT_EQ(m.blocks, 20u);
  const BlockEstimate rho = measure::block_average(middle, 20);
  const double r = engine.radius(0), eta_mid = rho.mean * std::numbers::pi * r * r;
  // The bulk Z in the middle: the pressure (uniform in mechanical equilibrium), the wall
  // force over the length of wall the centres reach, L - 8r (up to the walls' surface
  // tension), over the middle's density.
  const double z_mid = m.z_wall.mean * 4 / (4 - 8 * r) * 1024 / rho.mean;
  const double z_mid_err = z_mid * std::hypot(m.z_wall.error / m.z_wall.mean, rho.error / rho.mean);
  std::printf("  gas-1024, %.3g s after %.3g s (%.3g s wall): Z %.4f +- %.4f (virial), %.4f +- %.4f (walls), "
              "Henderson %.4f; mean free time %.5g +- %.2g s\n"
              "  middle: packing fraction %.4f +- %.4f, P / (rho_middle kT) = %.4f +- %.4f, "
              "Henderson there %.4f\n",
              t1 - t0, t0, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              m.z.mean, m.z.error, m.z_wall.mean, m.z_wall.error, measure::henderson_z(0.5), m.mean_free_time,
              m.mean_free_time_error, eta_mid, rho.error * std::numbers::pi * r * r, z_mid, z_mid_err,
              measure::henderson_z(eta_mid));
  EXPECT_GT(m.z.mean, 1.0);
}

// --- summary.json ----------------------------------------------------------------------

TEST(Pressure, RunWritesThePressureBlock) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("kinetri-pressure-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string src = std::string("'") + KINETRI_SOURCE_DIR;
  auto r = testing::run_kinetri("run " + src + "/data/scenes/gas-1024.json' --until 0.3 --equilibrate 0.1 " +
                                "--quiet --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(testing::read_all(out / "summary.json"));
  ASSERT_TRUE(j.contains("pressure")) << j.dump(2);
  const auto& p = j["pressure"];
  for (const char* f : {"Z", "Z_error", "Z_wall", "Z_wall_error", "kT", "collision_rate_per_disc",
                        "collision_rate_error", "mean_free_time", "mean_free_time_error", "measured_time",
                        "henderson_Z", "packing_fraction"})
    EXPECT_TRUE(p.contains(f) && p[f].is_number()) << f << " in " << p.dump(2);
  EXPECT_EQ(p["blocks"], 20);
  EXPECT_EQ(p["equilibrate"], 0.1);
  EXPECT_NEAR(p["measured_time"].get<double>(), 0.2, 1e-12);
  EXPECT_EQ(p["method"], "collision_virial");
  EXPECT_NEAR(p["packing_fraction"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(p["mean_free_time"].get<double>() * p["collision_rate_per_disc"].get<double>(), 1.0, 1e-12);
  // rms speed 1 m/s: kT = m / 2 = KE / N, and KE is energy.kinetic.
  EXPECT_NEAR(p["kT"].get<double>() * 1024 / j["energy"]["kinetic"].get<double>(), 1.0, 1e-12);
  EXPECT_GT(p["Z"].get<double>(), 3.5);
  EXPECT_LT(p["Z"].get<double>(), 5.0);

  // Under gravity Z means nothing: the block says why and holds no estimate.
  fs::remove_all(out);
  r = testing::run_kinetri("run " + src + "/data/scenes/default.json' --until 0.01 --quiet --out '" +
                           out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto g = nlohmann::json::parse(testing::read_all(out / "summary.json"));
  EXPECT_NE(g["pressure"]["not_applicable"].get<std::string>().find("gravity"), std::string::npos)
      << g["pressure"];
  EXPECT_FALSE(g["pressure"].contains("Z"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace kinetri
