// The batched flip certificates (kinetic/flip_batch.hpp: four edges in the lanes of AVX2
// vectors; flip_batch_avx512.cpp: eight in AVX-512's) against the scalar code the engine
// runs otherwise, bit for bit: the coefficients against flip_coefficients (signs of zeros
// included), the bounds against no_root_before of the negated certificate. The engine's
// event sequence depends on every bit of both.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "kinetri/kinetic/flip_batch.hpp"
#include "support/adversarial_doubles.hpp"

namespace kinetri::kinetic {
namespace {

#ifdef KINETRI_POWER_AVX2

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

/// The scalar bound of the certificate -d, as schedule_edge computes it.
double scalar_bound(const double d[5]) {
  const double dd[5] = {d[0], d[1], d[2], d[3], d[4]};
  return no_root_before(polynomial::Polynomial<double>::negated(dd));
}

/// The branches no_root_before takes for -d: 0 not valid or not finite, 1 no negative term
/// (infinity), 2 the cube root computed, 3 + s: s doublings (s = 0..6).
int scalar_path(const double d[5]) {
  const double c0 = -d[0];
  if (!(c0 > 0) || !std::isfinite(c0)) return 0;
  double neg[5] = {0, 0, 0, 0, 0};
  int m = 0;
  for (int k = 1; k <= 4; ++k)
    if (d[k] > 0) {
      if (!std::isfinite(d[k])) return 0;
      neg[k] = d[k];
      ++m;
    }
  if (m == 0) return 1;
  double bound = std::numeric_limits<double>::infinity();
  for (int k : {1, 2, 4})
    if (neg[k] != 0) {
      const double x = c0 / (4.0 * m * neg[k]);
      bound = std::min(bound, (k == 1 ? x : k == 2 ? std::sqrt(x) : std::sqrt(std::sqrt(x))) * (1 - 0x1p-40));
    }
  bool cube = false;
  if (neg[3] != 0) {
    const double x = c0 / (4.0 * m * neg[3]);
    if (!(x > 1.0001 * (bound * bound * bound))) {
      cube = true;
      bound = std::min(bound, std::cbrt(x) * (1 - 0x1p-40));
    }
  }
  return test::bound_path(c0, neg, bound, cube);
}

TEST(FlipBatch, BoundsAreNoRootBeforeBitForBit) {
  if (!detail::have_avx2()) GTEST_SKIP() << "this CPU has no AVX2: the engine runs the scalar path";
  test::AdversarialDoubles gen(21);
  test::PathCounts paths = test::no_root_before_paths();
  const int trials = 400000;
  for (int trial = 0; trial < trials; ++trial) {
    // Coefficients over many orders of magnitude (and at the ends of the range, where
    // 4 m |c_k| overflows or x underflows), mixed signs, zeros of both signs, infinities
    // and NaNs; mostly valid certificates (d0 < 0: in 7 trials of 8, d0 is negative unless
    // special).
    double d[5][4];
    for (int l = 0; l < 4; ++l)
      for (int k = 0; k < 5; ++k) d[k][l] = gen.mixed({.sign = k == 0 && trial % 8 != 0 ? -1 : 0});
    // Lane copies and related lanes: the batch must not mix its lanes.
    if (trial % 5 == 0)
      for (int k = 0; k < 5; ++k) d[k][3] = d[k][0];
    double got[4];
    detail::no_root_before_x4(d, got);
    for (int l = 0; l < 4; ++l) {
      const double one[5] = {d[0][l], d[1][l], d[2][l], d[3][l], d[4][l]};
      const double want = scalar_bound(one);
      ASSERT_EQ(bits(got[l]), bits(want)) << "trial " << trial << ", lane " << l << ": " << got[l] << " vs "
                                          << want << " (d = " << one[0] << ", " << one[1] << ", " << one[2] << ", "
                                          << one[3] << ", " << one[4] << ")";
      paths.count(scalar_path(one));
    }
  }
  // Every branch was taken often: invalid, no negative term, the cube root, 0 to 3
  // doublings (more are rare: the bound is limited by q, not by the cap).
  paths.print("no_root_before paths");
  paths.expect_taken_more_than(100, 0, 7);
}

TEST(FlipBatch, CoefficientsAndBoundsAreTheScalarOnesBitForBit) {
  if (!detail::have_avx2()) GTEST_SKIP() << "this CPU has no AVX2: the engine runs the scalar path";
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> expo(-30, 30), pick(0, 7), count(1, 23), which(0, 5);
  int zeros = 0, tentative = 0, exact = 0, edges = 0, contacts = 0, contacts_now = 0;
  for (int trial = 0; trial < 30000; ++trial) {
    // A pool of discs at mixed scales with the degeneracies certificates meet (equal
    // velocities, coincident centres, a disc repeated in an edge: the zero polynomial), and
    // batches of 1-23 edges drawn from it (the engine's are ~18; the last group is partial).
    MovingDisc<double> pool[6];
    for (auto& m : pool) {
      const double scale = std::ldexp(1.0, expo(rng));
      m = {{unit(rng) * scale, unit(rng) * scale}, {unit(rng) * scale, unit(rng)}, std::fabs(unit(rng)) * scale};
      if (pick(rng) == 0) m.v = {0, 0};
      if (pick(rng) == 0) m.p = {0, 0};
      if (pick(rng) == 0) m.v.y = -m.v.y;
      // Now and then a value whose products overflow (infinities, then NaNs, in every step).
      if (trial % 16 == 0 && pick(rng) == 0) m.p.x = std::ldexp(unit(rng), 600);
    }
    if (pick(rng) == 0) pool[1].v = pool[0].v;
    if (pick(rng) == 0) pool[2].p.y = pool[3].p.y;
    const int n = count(rng);
    std::vector<const MovingDisc<double>*> discs(4 * static_cast<std::size_t>(n));
    for (auto& p : discs) p = &pool[which(rng)];
    std::vector<double> out(detail::flip_batch_size(static_cast<std::size_t>(n)));
    detail::flip_bounds_avx2(discs.data(), static_cast<std::size_t>(n), out.data());
    for (int e = 0; e < n; ++e) {
      const MovingDisc<double>* const* q = &discs[4 * static_cast<std::size_t>(e)];
      double r[detail::kFlipBatchFields];
      for (std::size_t f = 0; f < detail::kFlipBatchFields; ++f)
        r[f] = out[detail::flip_batch_index(static_cast<std::size_t>(e), f)];
      double want[5];
      polynomial::power_coefficients(*q[0], *q[1], *q[2], *q[3],
                                     [](const MovingDisc<double>& m) { return disc_view(m); }, want);
      for (int k = 0; k < 5; ++k) {
        ASSERT_EQ(bits(r[k]), bits(want[k])) << "trial " << trial << ", edge " << e << ", coefficient " << k << ": "
                                             << r[k] << " vs " << want[k];
        zeros += want[k] == 0;
      }
      const double w = scalar_bound(want);
      ASSERT_EQ(bits(r[5]), bits(w)) << "trial " << trial << ", edge " << e << ": " << r[5] << " vs " << w;
      const std::optional<double> tc = contact_time(q[0]->p, q[0]->v, q[0]->r, q[1]->p, q[1]->v, q[1]->r);
      ASSERT_EQ(r[7] != 0, tc.has_value()) << "trial " << trial << ", edge " << e;
      if (tc) {
        ASSERT_EQ(bits(r[6]), bits(*tc)) << "trial " << trial << ", edge " << e << ": " << r[6] << " vs " << *tc;
        ++(*tc == 0 ? contacts_now : contacts);
      }
      ++edges;
      if (w > 0) ++tentative;
      else ++exact;
    }
  }
  std::printf("%d edges: %d bounded, %d without a bound (exact solve), %d zero coefficients, %d contacts (%d now)\n",
              edges, tentative, exact, zeros, contacts, contacts_now);
  EXPECT_GT(zeros, edges / 10);
  EXPECT_GT(tentative, edges / 10);
  EXPECT_GT(exact, edges / 10);
  EXPECT_GT(contacts, edges / 20);
  EXPECT_GT(contacts_now, 100);
}

TEST(FlipBatch, FromRecordsIsTheKernelOnTheStatesMotionGivesBitForBit) {
  // The engine's plane path hands the kernel the discs' records (motion and radius) and the
  // clock: each lane computes the state Motion::position_at / velocity_at give. The result
  // must be the one of the kernel on those states (tested against the scalar code above),
  // for every input: mixed scales, t_ref after now (negative dt), gravity of either sign or
  // none, special values (signed zeros, subnormals, the largest doubles, infinities, NaN) in
  // every field, and the clock itself special.
  if (!detail::have_avx2()) GTEST_SKIP() << "this CPU has no AVX2: the engine runs the scalar path";
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> expo(-30, 30), pick(0, 7), count(1, 23), which(0, 5), field(0, 5);
  std::uniform_int_distribution<std::size_t> special(0, test::kSpecialDoubles.size() - 1);
  int specials = 0, compared = 0, nans = 0, nonzero_dt = 0, with_gravity = 0;
  for (int trial = 0; trial < 30000; ++trial) {
    FreeDisc<double> pool[6];
    const double scale = std::ldexp(1.0, expo(rng));
    const double now = pick(rng) == 0 ? test::kSpecialDoubles[special(rng)] : unit(rng) * 4 * scale;
    const Vec2<double> g = pick(rng) < 3 ? Vec2<double>{0, 0} : Vec2<double>{unit(rng) * scale, unit(rng) * 10};
    for (auto& d : pool) {
      d.motion = {unit(rng) * scale, unit(rng) * scale, unit(rng) * scale, unit(rng), now - unit(rng) * scale};
      d.r = std::fabs(unit(rng)) * scale;
      if (pick(rng) == 0) d.motion.t_ref = now;
      if (trial % 4 == 0 && pick(rng) == 0) {
        const double v = test::kSpecialDoubles[special(rng)];
        double* f[6] = {&d.motion.x, &d.motion.y, &d.motion.vx, &d.motion.vy, &d.motion.t_ref, &d.r};
        *f[field(rng)] = v;
        ++specials;
      }
    }
    const int n = count(rng);
    std::vector<const FreeDisc<double>*> recs(4 * static_cast<std::size_t>(n));
    for (auto& p : recs) p = &pool[which(rng)];
    MovingDisc<double> states[6];
    for (int k = 0; k < 6; ++k) {
      states[k] = {pool[k].motion.position_at(now, g), pool[k].motion.velocity_at(now, g), pool[k].r};
      nonzero_dt += now - pool[k].motion.t_ref != 0;
    }
    with_gravity += g.x != 0;
    std::vector<const MovingDisc<double>*> discs(recs.size());
    for (std::size_t k = 0; k < recs.size(); ++k) discs[k] = &states[recs[k] - pool];
    std::vector<double> got(detail::flip_batch_size(static_cast<std::size_t>(n)));
    std::vector<double> want(got.size());
    detail::flip_bounds_avx2(recs.data(), static_cast<std::size_t>(n), now, g, got.data());
    detail::flip_bounds_avx2(discs.data(), static_cast<std::size_t>(n), want.data());
    for (int e = 0; e < n; ++e)
      for (std::size_t f = 0; f < detail::kFlipBatchFields; ++f) {
        const std::size_t i = detail::flip_batch_index(static_cast<std::size_t>(e), f);
        if (f == 6 && want[detail::flip_batch_index(static_cast<std::size_t>(e), 7)] == 0) continue;  // no contact: garbage
        // A NaN compares as a NaN: which operand's NaN an addition returns (the sign of the
        // result) follows the operands' order, which the compiler may swap in the scalar
        // Motion code (x + vx dt is commutative); no decision reads a NaN's sign.
        if (std::isnan(want[i])) {
          ASSERT_TRUE(std::isnan(got[i])) << "trial " << trial << ", edge " << e << ", field " << f << ": " << got[i];
          ++nans;
        } else {
          ASSERT_EQ(bits(got[i]), bits(want[i])) << "trial " << trial << ", edge " << e << ", field " << f << ": "
                                                 << got[i] << " vs " << want[i];
        }
        ++compared;
      }
  }
  std::printf("%d fields compared (%d NaN), %d special values planted, %d states with dt != 0, %d trials with gravity\n",
              compared, nans, specials, nonzero_dt, with_gravity);
  EXPECT_GT(specials, 1000);
  EXPECT_GT(nonzero_dt, 100000);
  EXPECT_GT(with_gravity, 10000);
}

// --- The eight-lane kernel (flip_batch_avx512.cpp), which the engine runs where the CPU has
// AVX-512: the same comparisons against the scalar code, with every batch size 1..20 (the
// eight-lane groups, the padded ones of five to seven edges, and the AVX2 tail of one to four).

TEST(FlipBatch, Avx512BoundsAreNoRootBeforeBitForBit) {
  if (!detail::have_avx512())
    GTEST_SKIP() << "this CPU has no AVX-512 F/DQ/VL: the engine runs the AVX2 kernel, not tested here";
  test::AdversarialDoubles gen(24);
  test::PathCounts paths = test::no_root_before_paths();
  for (int trial = 0; trial < 200000; ++trial) {
    double d[5][8];
    for (int l = 0; l < 8; ++l)
      for (int k = 0; k < 5; ++k) d[k][l] = gen.mixed({.sign = k == 0 && trial % 8 != 0 ? -1 : 0});
    if (trial % 5 == 0)
      for (int k = 0; k < 5; ++k) d[k][7] = d[k][0];
    double got[8];
    detail::no_root_before_x8(d, got);
    for (int l = 0; l < 8; ++l) {
      const double one[5] = {d[0][l], d[1][l], d[2][l], d[3][l], d[4][l]};
      const double want = scalar_bound(one);
      ASSERT_EQ(bits(got[l]), bits(want)) << "trial " << trial << ", lane " << l << ": " << got[l] << " vs "
                                          << want << " (d = " << one[0] << ", " << one[1] << ", " << one[2] << ", "
                                          << one[3] << ", " << one[4] << ")";
      paths.count(scalar_path(one));
    }
  }
  paths.print("no_root_before paths (eight lanes)");
  paths.expect_taken_more_than(100, 0, 7);
}

/// Whether got is want: bit for bit, a NaN as any NaN (FromRecords' rule, see there).
::testing::AssertionResult same_double(double got, double want, bool nan_as_nan) {
  if (nan_as_nan && std::isnan(want)) {
    if (std::isnan(got)) return ::testing::AssertionSuccess();
  } else if (bits(got) == bits(want)) {
    return ::testing::AssertionSuccess();
  }
  char hex[64];
  std::snprintf(hex, sizeof hex, " (bits %016llx vs %016llx)", static_cast<unsigned long long>(bits(got)),
                static_cast<unsigned long long>(bits(want)));
  return ::testing::AssertionFailure() << got << " vs " << want << hex;
}

/// The scalar results of one edge (discs q[0..3]) as the engine's schedule_edge computes them.
struct ScalarEdge {
  double d[5];
  double bound;
  std::optional<double> contact;
};
ScalarEdge scalar_edge(const MovingDisc<double>* const* q) {
  ScalarEdge s;
  polynomial::power_coefficients(*q[0], *q[1], *q[2], *q[3],
                                 [](const MovingDisc<double>& m) { return disc_view(m); }, s.d);
  s.bound = scalar_bound(s.d);
  s.contact = contact_time(q[0]->p, q[0]->v, q[0]->r, q[1]->p, q[1]->v, q[1]->r);
  return s;
}

/// Compares the kernel's fields of n edges (out, flip_batch_index's layout) with the scalar
/// results; the doubles after flip_batch_size(n) must be untouched (sentinels). Counts NaNs.
void expect_scalar_results(const std::vector<double>& out, std::size_t n, const MovingDisc<double>* const* discs,
                           bool nan_as_nan, const char* what, int trial, int& nans) {
  const std::size_t size = detail::flip_batch_size(n);
  for (std::size_t k = size; k < out.size(); ++k)
    ASSERT_EQ(bits(out[k]), bits(-1234.5)) << what << ", n = " << n << ": wrote past its batch, at " << k;
  for (std::size_t e = 0; e < n; ++e) {
    const ScalarEdge s = scalar_edge(discs + 4 * e);
    double r[detail::kFlipBatchFields];
    for (std::size_t f = 0; f < detail::kFlipBatchFields; ++f) r[f] = out[detail::flip_batch_index(e, f)];
    for (int k = 0; k < 5; ++k) {
      ASSERT_TRUE(same_double(r[k], s.d[k], nan_as_nan))
          << what << ", n = " << n << ", trial " << trial << ", edge " << e << ", coefficient " << k;
      nans += std::isnan(s.d[k]);
    }
    ASSERT_TRUE(same_double(r[5], s.bound, nan_as_nan)) << what << ", n = " << n << ", trial " << trial << ", edge " << e << ", bound";
    ASSERT_EQ(r[7] != 0, s.contact.has_value()) << what << ", n = " << n << ", trial " << trial << ", edge " << e;
    ASSERT_TRUE(r[7] == 0 || r[7] == 1) << what << ", n = " << n << ", trial " << trial << ", edge " << e << ": " << r[7];
    if (s.contact) {
      ASSERT_TRUE(same_double(r[6], *s.contact, nan_as_nan))
          << what << ", n = " << n << ", trial " << trial << ", edge " << e << ", contact time";
    }
  }
}

TEST(FlipBatch, Avx512KernelIsTheScalarCodeBitForBitForEveryBatchSize) {
  // The two entry points (the discs' states, as on the torus; the discs' records and the
  // clock, as on the plane) against the scalar code, for n = 1..20 edges a batch and three
  // splits into eight-lane and AVX2 groups. States:
  // CoefficientsAndBounds' pools (mixed scales, degeneracies, overflows), compared bit for
  // bit. Records: FromRecords' pools (special values in every field, the clock special,
  // gravity or none), their states by Motion, then the scalar code on them, NaN as NaN.
  if (!detail::have_avx512())
    GTEST_SKIP() << "this CPU has no AVX-512 F/DQ/VL: the engine runs the AVX2 kernel, not tested here";
  std::mt19937_64 rng(25);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> expo(-30, 30), pick(0, 7), which(0, 5), field(0, 5);
  std::uniform_int_distribution<std::size_t> special(0, test::kSpecialDoubles.size() - 1);
  int edges = 0, nans = 0, specials = 0, contacts = 0, bounded = 0, exact = 0;
  for (std::size_t n = 1; n <= 20; ++n) {
    for (int trial = 0; trial < 2500; ++trial) {
      // States.
      MovingDisc<double> pool[6];
      for (auto& m : pool) {
        const double scale = std::ldexp(1.0, expo(rng));
        m = {{unit(rng) * scale, unit(rng) * scale}, {unit(rng) * scale, unit(rng)}, std::fabs(unit(rng)) * scale};
        if (pick(rng) == 0) m.v = {0, 0};
        if (pick(rng) == 0) m.p = {0, 0};
        if (pick(rng) == 0) m.v.y = -m.v.y;
        if (trial % 16 == 0 && pick(rng) == 0) m.p.x = std::ldexp(unit(rng), 600);
      }
      if (pick(rng) == 0) pool[1].v = pool[0].v;
      if (pick(rng) == 0) pool[2].p.y = pool[3].p.y;
      std::vector<const MovingDisc<double>*> discs(4 * n);
      for (auto& p : discs) p = &pool[which(rng)];
      // The engine's split (eight lanes from five edges left), and all eight-lane groups or
      // eight-lane groups only when full (the alternatives bench_flip_batch measures).
      const std::size_t eight_from = std::array<std::size_t, 3>{detail::kEightLanesFrom, 1, 8}[trial % 3];
      std::vector<double> out(detail::flip_batch_size(n) + 8, -1234.5);
      detail::flip_bounds_avx512(discs.data(), n, out.data(), eight_from);
      expect_scalar_results(out, n, discs.data(), false, "states", trial, nans);
      if (::testing::Test::HasFatalFailure()) return;
      for (std::size_t e = 0; e < n; ++e) {
        const double b = out[detail::flip_batch_index(e, 5)];
        ++(b > 0 ? bounded : exact);
        contacts += out[detail::flip_batch_index(e, 7)] != 0;
      }
      edges += static_cast<int>(n);

      // Records.
      FreeDisc<double> recs[6];
      const double scale = std::ldexp(1.0, expo(rng));
      const double now = pick(rng) == 0 ? test::kSpecialDoubles[special(rng)] : unit(rng) * 4 * scale;
      const Vec2<double> g = pick(rng) < 3 ? Vec2<double>{0, 0} : Vec2<double>{unit(rng) * scale, unit(rng) * 10};
      for (auto& d : recs) {
        d.motion = {unit(rng) * scale, unit(rng) * scale, unit(rng) * scale, unit(rng), now - unit(rng) * scale};
        d.r = std::fabs(unit(rng)) * scale;
        if (pick(rng) == 0) d.motion.t_ref = now;
        if (trial % 4 == 0 && pick(rng) == 0) {
          double* f[6] = {&d.motion.x, &d.motion.y, &d.motion.vx, &d.motion.vy, &d.motion.t_ref, &d.r};
          *f[field(rng)] = test::kSpecialDoubles[special(rng)];
          ++specials;
        }
      }
      std::vector<const FreeDisc<double>*> rp(4 * n);
      for (auto& p : rp) p = &recs[which(rng)];
      MovingDisc<double> states[6];
      for (int k = 0; k < 6; ++k) states[k] = {recs[k].motion.position_at(now, g), recs[k].motion.velocity_at(now, g), recs[k].r};
      std::vector<const MovingDisc<double>*> sp(rp.size());
      for (std::size_t k = 0; k < rp.size(); ++k) sp[k] = &states[rp[k] - recs];
      std::fill(out.begin(), out.end(), -1234.5);
      detail::flip_bounds_avx512(rp.data(), n, now, g, out.data(), eight_from);
      expect_scalar_results(out, n, sp.data(), true, "records", trial, nans);
      if (::testing::Test::HasFatalFailure()) return;
      edges += static_cast<int>(n);
    }
  }
  std::printf("%d edges (n = 1..20): %d bounded, %d exact, %d contacts, %d NaN coefficients, %d special values planted\n",
              edges, bounded, exact, contacts, nans, specials);
  EXPECT_GT(bounded, edges / 20);
  EXPECT_GT(exact, edges / 20);
  EXPECT_GT(contacts, edges / 40);
  EXPECT_GT(nans, 100);
  EXPECT_GT(specials, 5000);
}

#endif  // (without KINETRI_POWER_AVX2 there is no kernel: the engine runs the scalar path)

}  // namespace
}  // namespace kinetri::kinetic
