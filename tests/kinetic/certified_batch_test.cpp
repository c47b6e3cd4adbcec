// Certified mode's batched filter (kinetic/certified_batch.hpp: four interior edges in the
// lanes of AVX2 vectors) against the scalar functions schedule_edge_certified calls
// otherwise, bit for bit: the power balls' coefficients and bounds against
// certified::power_ball, the tentative bounds against certified::no_root_before
// (positive_until), the contact enclosures against certified::contact. Certified event
// times are the lower ends of these enclosures, so the event hashes depend on every bit.
// NaNs (from overflowing inputs: inf - inf) are compared as NaNs: every decision compares
// them, and a comparison with any NaN is false.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "kinetri/kinetic/certified.hpp"
#include "kinetri/kinetic/certified_batch.hpp"
#include "support/adversarial_doubles.hpp"

namespace kinetri::kinetic {
namespace {

#ifdef KINETRI_POWER_AVX2

using certified::Ball;
using certified::CertDisc;
using certified::Failure;
using certified::Outcome;

bool same(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b) || (std::isnan(a) && std::isnan(b));
}

/// The branches positive_until takes: 0 invalid (returns 0 early), 1 no negative term
/// (infinity), 2 the cube root computed, 3 + s: s doublings (s = 0..6).
int positive_until_path(const Ball& p) {
  const double c0 = (p.c[0] - p.e[0]) * (1 - 0x1p-52);
  if (!(c0 > polynomial::certified::kTiny) || !std::isfinite(c0)) return 0;
  double neg[5] = {0, 0, 0, 0, 0};
  int m = 0;
  for (int k = 1; k <= p.n; ++k) {
    const double v = p.e[k] - p.c[k];
    if (!(v <= 0)) {
      neg[k] = v * (1 + 0x1p-51);
      if (!std::isfinite(neg[k])) return 0;
      ++m;
    }
  }
  if (m == 0) return 1;
  double bound = std::numeric_limits<double>::infinity();
  const double quarter = c0 / (4.0 * m);
  if (neg[1] > 0) bound = std::min(bound, quarter / neg[1]);
  if (neg[2] > 0) bound = std::min(bound, std::sqrt(quarter / neg[2]));
  if (neg[4] > 0) bound = std::min(bound, std::sqrt(std::sqrt(quarter / neg[4])));
  bool cube = false;
  if (neg[3] > 0) {
    const double x = quarter / neg[3];
    const double c = bound * bound * bound;
    if (!(c >= 0x1p-1000 && x > 1.0001 * c)) {
      cube = true;
      bound = std::min(bound, std::cbrt(x));
    }
  }
  bound *= 1 - 0x1p-40;
  return test::bound_path(c0, neg, bound, cube);
}

TEST(CertifiedBatch, PositiveUntilIsTheScalarOneBitForBit) {
  if (!detail::have_avx2()) GTEST_SKIP() << "this CPU has no AVX2: the engine runs the scalar path";
  test::AdversarialDoubles gen(51);
  test::PathCounts paths = test::no_root_before_paths();
  for (int trial = 0; trial < 400000; ++trial) {
    // Coefficients and bounds over many orders of magnitude (and at the ends of the range:
    // overflowing v (1 + 2^-51), subnormal cubes, x below 2^-1000), zeros of both signs,
    // infinities and NaNs; mostly valid balls (c0 - e0 > 0: in 7 trials of 8, c0 is positive
    // unless special) with bounds zero, below |c| or not, or special.
    double c[5][4], e[5][4];
    for (int l = 0; l < 4; ++l)
      for (int k = 0; k < 5; ++k) {
        const double x = gen.mixed({.sign = k == 0 && trial % 8 != 0 ? 1 : 0});
        c[k][l] = x;
        const int te = gen.below(16);
        e[k][l] = te < 4 ? 0.0 : te == 15 ? gen.special() : std::fabs(x) * gen.wide(-50, -10);
      }
    if (trial % 5 == 0)
      for (int k = 0; k < 5; ++k) {
        c[k][3] = c[k][0];
        e[k][3] = e[k][0];
      }
    double got[4];
    detail::positive_until_x4(c, e, got);
    for (int l = 0; l < 4; ++l) {
      Ball b;
      b.n = 4;
      for (int k = 0; k < 5; ++k) {
        b.c[k] = c[k][l];
        b.e[k] = e[k][l];
      }
      const double want = certified::no_root_before(b);
      ASSERT_TRUE(same(got[l], want)) << "trial " << trial << ", lane " << l << ": " << got[l] << " vs " << want;
      paths.count(positive_until_path(b));
    }
  }
  paths.print("positive_until paths");
  paths.expect_taken_more_than(100, 0, 7);
}

TEST(CertifiedBatch, BallsBoundsAndContactsAreTheScalarOnesBitForBit) {
  if (!detail::have_avx2()) GTEST_SKIP() << "this CPU has no AVX2: the engine runs the scalar path";
  std::mt19937_64 rng(52);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> expo(-30, 30), pick(0, 7), count(1, 23), which(0, 5), scene(0, 3);
  int edges = 0, tentative = 0, no_bound = 0, unbounded = 0;
  std::array<int, 5> contacts{};  // none, root, root now, uncertain, left to the scalar function
  for (int trial = 0; trial < 30000; ++trial) {
    // A pool of discs: mixed scales, or a cluster of touching and approaching discs (the
    // engine's contacts), with the degeneracies certificates meet (equal velocities,
    // co-moving motions, coincident centres, a disc repeated in an edge), states with and
    // without gravity and elapsed time (error bounds zero or not), now and then overflowing
    // or subnormal values; batches of 1-23 edges drawn from it (the last group partial).
    const int sc = scene(rng);
    const double scale = std::ldexp(1.0, sc == 0 ? expo(rng) : 0);
    std::array<Motion<double>, 6> motion;
    std::array<double, 6> radius;
    for (std::size_t i = 0; i < 6; ++i) {
      Motion<double>& m = motion[i];
      if (sc == 0) {
        m = {unit(rng) * scale, unit(rng) * scale, unit(rng) * scale, unit(rng), unit(rng) * 4};
        radius[i] = std::fabs(unit(rng)) * scale;
      } else {
        // Discs of radius 1 about 2 apart, moving toward the centre: contacts, touches.
        const double a = 1.0471975511965976 * static_cast<double>(i);
        const double gap = sc == 1 ? 2 + std::ldexp(std::fabs(unit(rng)), -expo(rng) / 2 - 20) : 2 + unit(rng);
        m = {gap * std::cos(a) + unit(rng) * 1e-3, gap * std::sin(a), -std::cos(a) * (1 + unit(rng)),
             -std::sin(a) + unit(rng) * 0.1, unit(rng)};
        radius[i] = 1 + std::ldexp(unit(rng), -30);
        if (sc == 3) {
          m.x += 1e6;
          m.y -= 1e3;
        }
      }
      if (pick(rng) == 0) m.vx = m.vy = 0;
      if (pick(rng) == 0) m.x = m.y = 0;
      if (trial % 16 == 0 && pick(rng) == 0) m.x = std::ldexp(unit(rng), 600);
      if (trial % 16 == 1 && pick(rng) == 0) m.vy = std::ldexp(unit(rng), -1060);
    }
    if (pick(rng) == 0) {  // co-moving: the same velocity and reference time
      motion[1].vx = motion[0].vx;
      motion[1].vy = motion[0].vy;
      motion[1].t_ref = motion[0].t_ref;
    }
    if (pick(rng) == 0) motion[2].y = motion[3].y;
    const Vec2<double> g = pick(rng) < 3 ? Vec2<double>{0, 0} : Vec2<double>{unit(rng) * 0.1, -9.81};
    const double now = pick(rng) == 0 ? motion[0].t_ref : unit(rng) * 4 + 4;
    std::array<CertDisc, 6> pool;
    for (std::size_t i = 0; i < 6; ++i) pool[i] = certified::cert_disc(motion[i], radius[i], now, g);
    if (trial % 32 == 3) pool[4].e.dp = std::ldexp(1.0, 1000);  // bounds that overflow
    const int n = count(rng);
    std::vector<const CertDisc*> discs(4 * static_cast<std::size_t>(n));
    for (auto& p : discs) p = &pool[static_cast<std::size_t>(which(rng))];
    std::vector<double> out(detail::certified_batch_size(static_cast<std::size_t>(n)), -7.0);
    detail::certified_bounds_avx2(discs.data(), static_cast<std::size_t>(n), out.data());
    for (int e = 0; e < n; ++e) {
      const CertDisc* const* q = &discs[4 * static_cast<std::size_t>(e)];
      const double* r = &out[detail::certified_batch_index(static_cast<std::size_t>(e), 0)];
      const Ball got = detail::certified_batch_ball(r);
      const Ball want = certified::power_ball(*q[0], *q[1], *q[2], *q[3]);
      ASSERT_EQ(got.n, want.n);
      for (int k = 0; k < 5; ++k) {
        ASSERT_TRUE(same(got.c[k], want.c[k])) << "trial " << trial << ", edge " << e << ", c" << k << ": "
                                               << got.c[k] << " vs " << want.c[k];
        ASSERT_TRUE(same(got.e[k], want.e[k])) << "trial " << trial << ", edge " << e << ", e" << k << ": "
                                               << got.e[k] << " vs " << want.e[k];
      }
      const double bound = certified::no_root_before(want);
      ASSERT_TRUE(same(r[4 * 10], bound)) << "trial " << trial << ", edge " << e << ": " << r[40] << " vs " << bound;
      ++(bound == 0 ? no_bound : bound == std::numeric_limits<double>::infinity() ? unbounded : tentative);
      const Failure f = certified::contact(*q[0], *q[1]);
      const double code = r[4 * 11];
      if (code == detail::kContactScalar) {
        ++contacts[4];
      } else {
        const Outcome o = code == detail::kContactNone   ? Outcome::none
                          : code == detail::kContactRoot ? Outcome::root
                                                         : Outcome::uncertain;
        ASSERT_EQ(code == detail::kContactNone || code == detail::kContactRoot || code == detail::kContactUncertain,
                  true)
            << code;
        ASSERT_EQ(static_cast<int>(o), static_cast<int>(f.outcome)) << "trial " << trial << ", edge " << e;
        ASSERT_TRUE(same(r[4 * 12], f.lo)) << "trial " << trial << ", edge " << e << ": " << r[48] << " vs " << f.lo;
        ASSERT_TRUE(same(r[4 * 13], f.hi)) << "trial " << trial << ", edge " << e << ": " << r[52] << " vs " << f.hi;
        ++contacts[o == Outcome::none ? 0 : o == Outcome::uncertain ? 3 : f.hi == 0 ? 2 : 1];
      }
      ++edges;
    }
  }
  std::printf("%d edges: bounds %d tentative, %d zero, %d infinite; contacts %d none, %d roots, %d now, "
              "%d uncertain, %d left to certified::contact\n",
              edges, tentative, no_bound, unbounded, contacts[0], contacts[1], contacts[2], contacts[3], contacts[4]);
  // (Random quadrilaterals are mostly not legal, so most balls are not valid now: no bound.)
  EXPECT_GT(tentative, edges / 20);
  EXPECT_GT(no_bound, edges / 20);
  EXPECT_GT(unbounded, 100);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_GT(contacts[k], 100) << "contact outcome " << k;
  // The batch decides most contacts itself (else it would not be worth having).
  EXPECT_GT(contacts[0] + contacts[1] + contacts[2] + contacts[3], 2 * contacts[4]);
}

#endif  // (without KINETRI_POWER_AVX2 there is no kernel: the engine runs the scalar path)

}  // namespace
}  // namespace kinetri::kinetic
