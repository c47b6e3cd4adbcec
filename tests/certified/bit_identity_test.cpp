// The certified filter's cheaper code paths (docs/certified.md, section 11) compute the
// same doubles as the scalar code they replaced, bit for bit: the engine's event times are
// the lower ends of these enclosures and its recheck times these bounds, so one bit of
// difference moves the clock and changes the run (certified event hashes are recorded in
// the docs before and after). Each test keeps a copy of the replaced formula (as it was at
// commit ab2f84b) and compares on random and adversarial inputs; soundness against exact
// arithmetic is certified_roots_test.cpp's.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <random>

#include "kinetri/kinetic/certificates.hpp"
#include "kinetri/kinetic/certified.hpp"
#include "kinetri/polynomial/certified_roots.hpp"
#include "kinetri/polynomial/roots.hpp"

namespace kinetri::certified_test {
namespace {

namespace pc = polynomial::certified;
using kinetic::Motion;
using kinetic::MovingDisc;
using kinetic::Vec2;
using kinetic::certified::CertDisc;
using pc::Ball;
using pc::kTiny;
using pc::kUp;
constexpr double u = pc::kUnit;

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// ---- the replaced formulas ----

double dv_of(const kinetic::certified::DiscError& e) { return std::max(e.dvx, e.dvy); }

void power_majorant(double P, double V, double W, double m[5]) {
  const double a = P * P, b = P * V, c = V * V;
  m[0] = a * (2 * a + W);
  m[1] = 2 * b * (4 * a + W);
  m[2] = c * (12 * a + W);
  m[3] = 8 * b * c;
  m[4] = 2 * c * c;
}

Ball scalar_power_ball(const CertDisc& cp, const CertDisc& cq, const CertDisc& cr, const CertDisc& cs) {
  const MovingDisc<double>& s = cs.m;
  Ball out;
  out.n = 4;
  double d[5];
  kinetic::flip_coefficients(cp.m, cq.m, cr.m, cs.m, d);
  for (int k = 0; k <= 4; ++k) out.c[k] = -d[k];
  double P = 0, V = 0, W = 0;
  for (const MovingDisc<double>* x : {&cp.m, &cq.m, &cr.m}) {
    P = std::max(P, std::max(std::fabs(x->p.x - s.p.x), std::fabs(x->p.y - s.p.y)));
    V = std::max(V, std::max(std::fabs(x->v.x - s.v.x), std::fabs(x->v.y - s.v.y)));
    W = std::max(W, std::fabs((x->r - s.r) * (x->r + s.r)));
  }
  const double dp = std::max(std::max(cp.e.dp, cq.e.dp), cr.e.dp) + cs.e.dp;
  const double dv = std::max(std::max(dv_of(cp.e), dv_of(cq.e)), dv_of(cr.e)) + dv_of(cs.e);
  const double P1 = kUp * (P * (1 + 2 * u) + dp), V1 = kUp * (V * (1 + 2 * u) + dv), W1 = kUp * W * (1 + 8 * u);
  double m0[5], m1[5];
  power_majorant(P, V, W, m0);
  power_majorant(P1, V1, W1, m1);
  constexpr double k1 = 6 * kUp * (1 + 64 * u), k0 = 6 * kUp;
  for (int k = 0; k <= 4; ++k) out.e[k] = k1 * m1[k] - k0 * m0[k];
  return out;
}

double scalar_positive_until(const Ball& p) {
  const double c0 = (p.c[0] - p.e[0]) * (1 - 0x1p-52);
  if (!(c0 > kTiny) || !std::isfinite(c0)) return 0;
  double neg[5] = {0, 0, 0, 0, 0};
  int m = 0;
  for (int k = 1; k <= p.n; ++k) {
    const double v = p.e[k] - p.c[k];
    // The one intended change: a NaN (e.g. an infinite coefficient with an infinite bound)
    // counts as unbounded below, so the answer is 0; it was ignored (`v > 0`).
    if (!(v <= 0)) {
      neg[k] = v * (1 + 0x1p-51);
      if (!std::isfinite(neg[k])) return 0;
      ++m;
    }
  }
  if (m == 0) return std::numeric_limits<double>::infinity();
  const auto q = [&](double t) { return c0 - t * (neg[1] + t * (neg[2] + t * (neg[3] + t * neg[4]))); };
  double bound = std::numeric_limits<double>::infinity();
  const double quarter = c0 / (4.0 * m);
  if (neg[1] > 0) bound = std::min(bound, quarter / neg[1]);
  if (neg[2] > 0) bound = std::min(bound, std::sqrt(quarter / neg[2]));
  if (neg[3] > 0) bound = std::min(bound, std::cbrt(quarter / neg[3]));
  if (neg[4] > 0) bound = std::min(bound, std::sqrt(std::sqrt(quarter / neg[4])));
  bound *= 1 - 0x1p-40;
  for (int step = 0; step < 6 && q(2 * bound) > c0 / 4; ++step) bound *= 2;
  return std::isfinite(bound) ? bound : 0;
}

/// positive_until with the cube root skipped when x > factor cube (and, with `guard`, the
/// cube normal): the rule positive_until uses is (1.0001, true); the wrong rule (1.0, true)
/// must give other answers on the test's inputs, or they could not tell a wrong skip from
/// a right one.
double skipping_positive_until(const Ball& p, double factor, bool guard) {
  const double c0 = (p.c[0] - p.e[0]) * (1 - 0x1p-52);
  if (!(c0 > kTiny) || !std::isfinite(c0)) return 0;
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
  if (m == 0) return std::numeric_limits<double>::infinity();
  const auto q = [&](double t) { return c0 - t * (neg[1] + t * (neg[2] + t * (neg[3] + t * neg[4]))); };
  double bound = std::numeric_limits<double>::infinity();
  const double quarter = c0 / (4.0 * m);
  if (neg[1] > 0) bound = std::min(bound, quarter / neg[1]);
  if (neg[2] > 0) bound = std::min(bound, std::sqrt(quarter / neg[2]));
  if (neg[4] > 0) bound = std::min(bound, std::sqrt(std::sqrt(quarter / neg[4])));
  if (neg[3] > 0) {
    const double x = quarter / neg[3], cube = bound * bound * bound;
    if (!((!guard || cube >= 0x1p-1000) && x > factor * cube)) bound = std::min(bound, std::cbrt(x));
  }
  bound *= 1 - 0x1p-40;
  for (int step = 0; step < 6 && q(2 * bound) > c0 / 4; ++step) bound *= 2;
  return std::isfinite(bound) ? bound : 0;
}

Ball scalar_normalized(const Ball& p) {
  Ball q = p;
  while (q.n > 0 && q.c[q.n] == 0 && q.e[q.n] == 0) --q.n;
  double m = 0;
  for (int k = 0; k <= q.n; ++k) m = std::max({m, std::fabs(q.c[k]), q.e[k]});
  if (!(m > 0) || !std::isfinite(m)) return q;
  const int ex = std::ilogb(m) + 1;
  if (ex < -1021 || ex > 1022) return q;
  const double factor = std::bit_cast<double>(static_cast<std::uint64_t>(1023 - ex) << 52);
  for (int k = 0; k <= q.n; ++k) {
    const double c = q.c[k] * factor, e = q.e[k] * factor;
    const bool tiny = (q.c[k] != 0 && std::fabs(c) < 0x1p-1000) || (q.e[k] != 0 && e < kTiny);
    q.c[k] = c;
    q.e[k] = tiny ? std::max(e, kTiny) : e;
  }
  return q;
}

pc::Failure scalar_contact(const CertDisc& ca, const CertDisc& cb) {
  using pc::Outcome;
  if (kinetic::certified::comoving(ca, cb)) return {Outcome::none};
  const MovingDisc<double>&a = ca.m, &b = cb.m;
  const kinetic::certified::DiscError &ea = ca.e, &eb = cb.e;
  const double dx = a.p.x - b.p.x, dy = a.p.y - b.p.y, dvx = a.v.x - b.v.x, dvy = a.v.y - b.v.y;
  const double sigma = a.r + b.r;
  const double P = std::max(std::fabs(dx), std::fabs(dy)), V = std::max(std::fabs(dvx), std::fabs(dvy));
  const double dP = kUp * (ea.dp + eb.dp + u * P), dV = kUp * (dv_of(ea) + dv_of(eb) + u * V);
  const double bb = dx * dvx + dy * dvy;
  const double eb_ = kUp * (6 * u * P * V + 2 * (dP * V + P * dV + dP * dV));
  if (bb >= eb_ && (eb_ > kTiny || (V == 0 && dV == 0))) return {Outcome::none};
  if (!(-bb > eb_ + kTiny)) return {};
  const double c = dx * dx + dy * dy - sigma * sigma;
  const double ec = kUp * (8 * u * P * P + 7 * u * sigma * sigma + 2 * dP * (2 * P + dP));
  if (c <= -(ec + kTiny)) return {Outcome::root, 0, 0};
  if (!(c > ec + kTiny)) return {};
  const double aa = dvx * dvx + dvy * dvy;
  const double ea_ = kUp * (6 * u * V * V + 2 * dV * (2 * V + dV));
  const double disc = bb * bb - aa * c;
  const double ed = kUp * ((2 * std::fabs(bb) + eb_) * eb_ + ea_ * std::fabs(c) + (std::fabs(aa) + ea_) * ec +
                           3 * u * (bb * bb + std::fabs(aa * c)));
  if (disc < -(ed + kTiny)) return {Outcome::none};
  if (!(disc > ed + kTiny)) return {};
  const double t = c / (-bb + std::sqrt(disc));
  const double b2 = 2 * bb, eb2 = 2 * eb_, abb = std::fabs(b2), aaa = std::fabs(aa), ac = std::fabs(c);
  const auto value = [&](double x) { return c + x * (b2 + x * aa); };
  const auto bound = [&](double x) {
    return kUp * (ec + x * (eb2 + x * ea_) + 5 * u * (ac + x * (abb + x * aaa))) + kTiny;
  };
  const double slope = std::fabs(b2 + 2 * aa * t);
  double delta = std::max(t * 0x1p-50, slope > 0 ? 2 * bound(t) / slope : 0.0);
  for (int attempt = 0; attempt < 4; ++attempt, delta *= 16) {
    const double lo = t - delta, hi = t + delta;
    if (!(lo > 0) || !std::isfinite(hi)) return {};
    if (value(lo) > bound(lo) && -value(hi) > bound(hi)) return {Outcome::root, lo, hi};
  }
  return {};
}

// ---- inputs ----

/// Discs like the engine's: reference times before now (long flights under gravity
/// included), coordinates around an offset at a scale, speeds of a scale, some co-moving,
/// some at rest, some with equal radii (W = 0), some exactly on a grid.
struct Discs {
  std::vector<Motion<double>> motion;
  std::vector<double> r;
  std::vector<CertDisc> cert;
};

Discs random_discs(std::mt19937_64& rng, int n, int trial) {
  std::uniform_real_distribution<double> U(-1, 1);
  const double offsets[] = {0.5, 1e-3, 1e6, 37.0, 1e-200};
  const double speeds[] = {1.0, 1e-9, 1e3, 0.0, 1e150};
  const double offset = offsets[trial % 5], speed = speeds[(trial / 5) % 5];
  const double scale = offset == 1e-200 ? 1e-200 : 0.1;
  const double now = std::fabs(U(rng)) * 10;
  const Vec2<double> g = trial % 3 == 0 ? Vec2<double>{0, 0} : Vec2<double>{0.3 * U(rng) * (trial % 2), -9.81};
  Discs d;
  d.motion.resize(static_cast<std::size_t>(n));
  d.r.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Motion<double>& m = d.motion[static_cast<std::size_t>(i)];
    const bool grid = trial % 11 == 0;
    m.t_ref = grid ? now : now - std::fabs(U(rng)) * (rng() % 4 == 0 ? 3.0 : 0.01);
    m.x = grid ? offset + 0.125 * (i % 2) : offset + scale * U(rng);
    m.y = grid ? 0.125 * (i / 2) : scale * U(rng);
    m.vx = speed * U(rng);
    m.vy = speed * U(rng);
    if (trial % 7 == 1 && i > 0) {
      m.vx = d.motion[0].vx;  // co-moving with disc 0
      m.vy = d.motion[0].vy;
      m.t_ref = d.motion[0].t_ref;
    }
    d.r[static_cast<std::size_t>(i)] = trial % 13 == 0 ? 0.015 : 0.01 + 0.02 * std::fabs(U(rng));
  }
  for (int i = 0; i < n; ++i)
    d.cert.push_back(kinetic::certified::cert_disc(d.motion[static_cast<std::size_t>(i)],
                                                   d.r[static_cast<std::size_t>(i)], now, g));
  return d;
}

TEST(CertifiedBitIdentity, PowerBallBoundsAreTheScalarOnes) {
  std::mt19937_64 rng(31);
  for (int trial = 0; trial < 20000; ++trial) {
    const Discs d = random_discs(rng, 4, trial);
    // Every order of the four discs (the reference row changes which magnitudes count).
    int perm[4] = {0, 1, 2, 3};
    for (int rot = 0; rot < 4; ++rot) {
      std::rotate(perm, perm + 1, perm + 4);
      const CertDisc &p = d.cert[perm[0]], &q = d.cert[perm[1]], &r = d.cert[perm[2]], &s = d.cert[perm[3]];
      const Ball fast = kinetic::certified::power_ball(p, q, r, s), ref = scalar_power_ball(p, q, r, s);
      ASSERT_EQ(fast.n, ref.n);
      for (int k = 0; k <= 4; ++k) {
        ASSERT_TRUE(same_bits(fast.c[k], ref.c[k])) << trial << " c" << k << " " << fast.c[k] << " " << ref.c[k];
        ASSERT_TRUE(same_bits(fast.e[k], ref.e[k])) << trial << " e" << k << " " << fast.e[k] << " " << ref.e[k];
      }
    }
  }
}

TEST(CertifiedBitIdentity, OrientBallCentresAreTheGenericOnes) {
  // orient_ball's centre against orient_certificate over Polynomial<double> (trimmed
  // degrees included: co-moving discs, equal velocities along an axis, exact zeros).
  std::mt19937_64 rng(36);
  int lowered = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Discs d = random_discs(rng, 3, trial);
    if (trial % 4 == 2) {
      for (CertDisc& c : d.cert) c.m.v.x = d.cert[0].m.v.x;  // equal along x: X rows constant
    }
    if (trial % 8 == 3) d.cert[2].m.p = d.cert[0].m.p;  // a zero row position
    for (int rot = 0; rot < 3; ++rot) {
      const CertDisc &a = d.cert[rot], &b = d.cert[(rot + 1) % 3], &c = d.cert[(rot + 2) % 3];
      const Ball fast = kinetic::certified::orient_ball(a, b, c);
      if (fast.n < 2) {
        ++lowered;  // co-moving: reordered rows, compared by certified_roots_test's containment
        continue;
      }
      const polynomial::Polynomial<double> ref = kinetic::orient_certificate(a.m, b.m, c.m);
      for (int k = 0; k <= 2; ++k) ASSERT_TRUE(same_bits(fast.c[k], ref[k])) << trial << " c" << k;
    }
  }
  std::cout << "[bit identity] orient balls: " << lowered << " lowered (co-moving)\n";
}

TEST(CertifiedBitIdentity, ContactAgreesWithTheSignEnclosures) {
  // contact's enclosures now come from the corners of the coefficients' box (a different
  // rigorous bound: docs/certified.md, section 12), so they are not the scalar copy's bits;
  // both are certified, so where both decide they decide the same, and two root
  // enclosures of the same exact time overlap. Soundness against CGAL:
  // CertifiedBalls.ContactEnclosuresHoldTheExactTime.
  std::mt19937_64 rng(32);
  int roots = 0, both = 0, narrower = 0, comoving = 0;
  for (int trial = 0; trial < 40000; ++trial) {
    Discs d = random_discs(rng, 2, trial);
    if (trial % 3 == 0) {
      // Approaching from a gap of a few ulps to a few radii: enclosures near contact.
      CertDisc& b = d.cert[1];
      const double gap = std::ldexp(1.0, -static_cast<int>(rng() % 50));
      b.m.p.x = d.cert[0].m.p.x + (d.cert[0].m.r + b.m.r) * (1 + gap);
      b.m.p.y = d.cert[0].m.p.y;
      b.m.v.x = d.cert[0].m.v.x - 1.0;
      // Its motion gets that velocity too (no gravity on these trials: the velocity at now is
      // the motion's), so that a disc co-moving with disc 0 by its motion (trial % 7 == 1)
      // stops claiming it: a co-moving pair with different velocities is no state the engine
      // makes (cert_disc gives co-moving discs the same doubles), and contact tests co-moving
      // discs only where the relative velocity is 0 (docs/certified.md, section 13).
      d.motion[1].vx = b.m.v.x;
    }
    const pc::Failure fast = kinetic::certified::contact(d.cert[0], d.cert[1]);
    const pc::Failure ref = scalar_contact(d.cert[0], d.cert[1]);
    roots += fast.outcome == pc::Outcome::root && fast.hi > 0;
    // Co-moving discs never meet, whichever test decides it (the receding one or the
    // co-moving one).
    if (kinetic::certified::comoving(d.cert[0], d.cert[1])) {
      ++comoving;
      ASSERT_EQ(fast.outcome, pc::Outcome::none) << trial;
    }
    if (fast.outcome == pc::Outcome::uncertain || ref.outcome == pc::Outcome::uncertain) continue;
    ASSERT_EQ(fast.outcome, ref.outcome) << trial;
    if (fast.outcome != pc::Outcome::root) continue;
    ASSERT_EQ(fast.hi == 0, ref.hi == 0) << trial;  // "now" is the same test
    if (fast.hi == 0) continue;
    ++both;
    ASSERT_LT(std::max(fast.lo, ref.lo), std::min(fast.hi, ref.hi)) << trial;
    narrower += fast.hi - fast.lo <= ref.hi - ref.lo;
  }
  std::cout << "[bit identity] contact enclosures: " << roots << " roots, " << both << " decided by both, "
            << narrower << " no wider than the sign enclosure, " << comoving << " co-moving pairs\n";
  EXPECT_GT(roots, 5000);
  EXPECT_GT(comoving, 1000);
  EXPECT_GT(narrower, both * 9 / 10);
}

TEST(CertifiedBitIdentity, CertDiscIsTheScalarOne) {
  // cert_disc in two lanes against Motion's position_at / velocity_at and disc_error.
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> U(-1, 1);
  const double scales[] = {1.0, 1e-3, 1e6, 1e-200, 1e150};
  int moved = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double sp = scales[trial % 5], sv = scales[(trial / 5) % 5];
    const Motion<double> m{sp * U(rng), sp * U(rng), sv * U(rng), sv * U(rng), 3 * U(rng)};
    const double t = trial % 9 == 0 ? m.t_ref : m.t_ref + std::fabs(U(rng)) * (trial % 4 == 0 ? 50.0 : 0.01);
    const Vec2<double> g = trial % 3 == 0 ? Vec2<double>{0, 0}
                           : trial % 3 == 1 ? Vec2<double>{0, -9.81}
                                            : Vec2<double>{0.3 * U(rng), -9.81 * U(rng)};
    const double r = 0.01 + 0.02 * std::fabs(U(rng));
    const CertDisc c = kinetic::certified::cert_disc(m, r, t, g);
    const Vec2<double> p = m.position_at(t, g), v = m.velocity_at(t, g);
    const kinetic::certified::DiscError e = kinetic::certified::disc_error(m, t, g);
    ASSERT_TRUE(same_bits(c.m.p.x, p.x) && same_bits(c.m.p.y, p.y)) << trial;
    ASSERT_TRUE(same_bits(c.m.v.x, v.x) && same_bits(c.m.v.y, v.y)) << trial;
    ASSERT_TRUE(same_bits(c.m.r, r) && c.motion == &m) << trial;
    ASSERT_TRUE(same_bits(c.e.dp, e.dp) && same_bits(c.e.dvx, e.dvx) && same_bits(c.e.dvy, e.dvy)) << trial;
    moved += e.dp > 0;
  }
  EXPECT_GT(moved, 15000);
}

TEST(CertifiedBitIdentity, IlogbAndPowersOfTwoAreLibms) {
  std::mt19937_64 rng(38);
  for (int trial = 0; trial < 200000; ++trial) {
    // Random bit patterns: normal and subnormal doubles of both signs (zero excluded).
    std::uint64_t bits = rng();
    if (trial % 4 == 0) bits &= 0x800fffffffffffffULL;  // subnormal
    const double x = std::bit_cast<double>(bits);
    if (x == 0 || !std::isfinite(x)) continue;
    ASSERT_EQ(pc::ilogb_of(x), std::ilogb(x)) << x;
  }
  for (const double x : {0x1p-1074, -0x1p-1074, 0x1p-1022, 0x0.fffffffffffffp-1022, 1.0, 0x1.fffffffffffffp1023,
                         std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()})
    ASSERT_EQ(pc::ilogb_of(x), std::ilogb(x)) << x;
  for (int e = -1022; e <= 1022; ++e) ASSERT_TRUE(same_bits(pc::power_of_two(e), std::ldexp(1.0, e))) << e;
}

/// A ball whose cube term's root x_3^(1/3) (x_3 = quarter / neg_3) lies around the least
/// of the other terms' roots b: x_3 = b^3 f with f within 3e-4 of 1 (the skip's threshold
/// 1.0001 and the tie itself), at time scales from 2^-600 (subnormal cubes) to 2^300.
Ball cubic_ball(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  Ball b;
  b.n = 4;
  // log2 of the time scale; a quarter of the trials where the cube is subnormal (2^-1074
  // .. 2^-1061: relative rounding errors above the skip's 1e-4 margin).
  const int scale = rng() % 4 == 0 ? -350 - static_cast<int>(rng() % 12) : static_cast<int>(rng() % 900) - 600;
  // c0 down to 2^-950 (near kTiny): with a tiny time scale the cube then underflows while
  // neg_3 stays finite.
  b.c[0] = std::ldexp(1 + U(rng), rng() % 2 ? 0 : -static_cast<int>(rng() % 950));
  b.e[0] = b.c[0] * 1e-12;
  const int present = static_cast<int>(rng() % 8);  // terms 1, 2, 4 with a negative part
  int m = 1;                                          // and term 3
  for (int k : {1, 2, 4}) {
    const double mag = std::ldexp(b.c[0] * (0.05 + U(rng)), -k * scale);
    const bool neg = (present >> (k == 4 ? 2 : k - 1)) & 1;
    b.c[k] = neg ? -mag : mag;
    b.e[k] = mag * 1e-9;
    m += neg;
  }
  // The least root of the others as positive_until computes it (infinity when none).
  const double c0 = (b.c[0] - b.e[0]) * (1 - 0x1p-52), quarter = c0 / (4.0 * m);
  double least = std::numeric_limits<double>::infinity();
  const auto neg = [&](int k) { return (b.e[k] - b.c[k]) * (1 + 0x1p-51); };
  if (b.c[1] < 0) least = std::min(least, quarter / neg(1));
  if (b.c[2] < 0) least = std::min(least, std::sqrt(quarter / neg(2)));
  if (b.c[4] < 0) least = std::min(least, std::sqrt(std::sqrt(quarter / neg(4))));
  if (!std::isfinite(least)) least = std::ldexp(1.0, scale);
  // f near the threshold 1.0001, or within a few ulps of the tie (where the rounding of
  // the cube decides).
  const double f = rng() % 2 ? 1 + (U(rng) - 0.5) * 6e-4 : 1 + (static_cast<int>(rng() % 9) - 4) * 0x1p-52;
  const double x3 = least * least * least * f;
  b.c[3] = -(quarter / x3);
  b.e[3] = 0;
  return b;
}

TEST(CertifiedBitIdentity, PositiveUntilSkipsOnlyLargerCubeRoots) {
  std::mt19937_64 rng(33);
  int finite = 0, tie_rule = 0, no_guard = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    const Ball b = cubic_ball(rng);
    const double fast = pc::positive_until(b), ref = scalar_positive_until(b);
    ASSERT_TRUE(same_bits(fast, ref)) << trial << " " << fast << " " << ref;
    finite += fast > 0 && std::isfinite(fast);
    tie_rule += !same_bits(skipping_positive_until(b, 1.0, true), ref);
    no_guard += !same_bits(skipping_positive_until(b, 1.0001, false), ref);
  }
  std::cout << "[bit identity] positive_until: " << finite << " finite bounds; a skip at x > cube would differ on "
            << tie_rule << ", one without the normal-cube guard on " << no_guard << "\n";
  EXPECT_GT(finite, 50000);
  EXPECT_GT(tie_rule, 0);
  // Without the guard a subnormal cube still puts x above b^3 (x >= cube + 2^-1074 >
  // b^3), so the skip errs only when libm's cbrt rounds an ulp below b: a margin these
  // inputs do not reach (printed, not asserted).
  (void)no_guard;
  // A NaN coefficient is no bound at all (the replaced code ignored it).
  Ball nan;
  nan.n = 2;
  nan.c[0] = 1;
  nan.c[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pc::positive_until(nan), 0);
}

TEST(CertifiedBitIdentity, NormalizedIsTheScalarOne) {
  std::mt19937_64 rng(34);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 100000; ++trial) {
    Ball b;
    b.n = static_cast<int>(rng() % 5);
    const int ex = static_cast<int>(rng() % 2140) - 1090;  // subnormal to overflowing scales
    for (int k = 0; k <= 4; ++k) {
      if (rng() % 5 == 0) continue;  // exact zeros, also at the top
      b.c[k] = std::ldexp(U(rng), ex + static_cast<int>(rng() % 40) - 20);
      b.e[k] = rng() % 3 == 0 ? 0 : std::fabs(b.c[k]) * std::ldexp(1.0, -static_cast<int>(rng() % 60));
    }
    const Ball fast = pc::normalized(b), ref = scalar_normalized(b);
    ASSERT_EQ(fast.n, ref.n) << trial;
    for (int k = 0; k <= 4; ++k) {
      ASSERT_TRUE(same_bits(fast.c[k], ref.c[k])) << trial << " c" << k;
      ASSERT_TRUE(same_bits(fast.e[k], ref.e[k])) << trial << " e" << k;
    }
  }
}

bool scalar_enclose_crossing(const Ball& p, double r, Sign before, double& lo, double& hi) {
  if (!(r > 0) || !std::isfinite(r)) return false;
  const pc::Value val = pc::evaluate(p, r);
  double slope = p.n * p.c[p.n];
  for (int i = p.n - 1; i >= 1; --i) slope = slope * r + i * p.c[i];
  double delta = r * 0x1p-50;
  if (std::isfinite(slope) && slope != 0) delta = std::max(delta, 2 * val.err / std::fabs(slope));
  if (!std::isfinite(delta)) return false;
  for (int attempt = 0; attempt < 4; ++attempt, delta *= 16) {
    lo = r - delta;
    hi = r + delta;
    if (pc::sign_at(p, lo) == before && pc::sign_at(p, hi) == -before) return true;
  }
  return false;
}

TEST(CertifiedBitIdentity, EncloseCrossingIsTheScalarOne) {
  // Balls around (t - root) times a positive factor, of every degree, with bounds from
  // 1e-16 to 1e-4 relative (some enclosures need widenings, some fail), estimates off by
  // up to 1e-6 relative.
  std::mt19937_64 rng(35);
  std::uniform_real_distribution<double> U(0, 1);
  int found = 0;
  for (int trial = 0; trial < 100000; ++trial) {
    Ball b;
    b.n = 1 + static_cast<int>(rng() % 4);
    const double root = std::ldexp(0.5 + U(rng), static_cast<int>(rng() % 60) - 30);
    double q[5] = {-root, 1, 0, 0, 0};  // (t - root) (1 + k t + ...)
    for (int d = 2; d <= b.n; ++d) {
      const double k = U(rng) / root;
      for (int j = d; j >= 1; --j) q[j] += k * q[j - 1];
    }
    const double eta = std::ldexp(1.0, -static_cast<int>(rng() % 40) - 13);
    for (int k = 0; k <= b.n; ++k) {
      b.c[k] = (trial % 2 ? 1 : -1) * q[k];
      b.e[k] = std::fabs(q[k]) * eta;
    }
    const double r = root * (1 + (U(rng) - 0.5) * 2e-6);
    const Sign before = trial % 2 ? Sign::negative : Sign::positive;
    double lo = 0, hi = 0, rlo = 0, rhi = 0;
    const bool fast = pc::enclose_crossing(b, r, before, lo, hi);
    const bool ref = scalar_enclose_crossing(b, r, before, rlo, rhi);
    ASSERT_EQ(fast, ref) << trial;
    ASSERT_TRUE(same_bits(lo, rlo) && same_bits(hi, rhi)) << trial;
    found += fast;
  }
  std::cout << "[bit identity] enclose_crossing: " << found << " of 100000 enclosed\n";
  EXPECT_GT(found, 10000);
  EXPECT_LT(found, 100000);
}

Ball random_ball(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  Ball b;
  b.n = static_cast<int>(rng() % 5);
  const int ex = static_cast<int>(rng() % 2140) - 1090;  // subnormal to overflowing scales
  for (int k = 0; k <= b.n; ++k) {
    if (rng() % 5 == 0) continue;  // exact zeros, also at the top
    b.c[k] = std::ldexp(U(rng), ex + static_cast<int>(rng() % 40) - 20);
    b.e[k] = rng() % 3 == 0 ? 0 : std::fabs(b.c[k]) * std::ldexp(1.0, -static_cast<int>(rng() % 60));
  }
  return b;
}

void expect_same_ball(const Ball& a, const Ball& b, int trial) {
  ASSERT_EQ(a.n, b.n) << trial;
  for (int k = 0; k <= 4; ++k) {
    ASSERT_TRUE(same_bits(a.c[k], b.c[k])) << trial << " c" << k;
    ASSERT_TRUE(same_bits(a.e[k], b.e[k])) << trial << " e" << k;
  }
}

TEST(CertifiedBitIdentity, NormalizedIsIdempotent) {
  // first_failure and failure_after_turning_valid no longer normalize their normalized ball
  // (or its negation) a second time before positive_from: the second pass must change no bit.
  std::mt19937_64 rng(37);
  for (int trial = 0; trial < 100000; ++trial) {
    const Ball once = pc::normalized(random_ball(rng));
    expect_same_ball(pc::normalized(once), once, trial);
    const Ball neg = pc::negated(once);
    expect_same_ball(pc::normalized(neg), neg, trial);
  }
}

// first_failure as it was at 46bc857: positive_from(p, 0) normalized p again.
bool old_no_root_before_crossing(const Ball& p, double a, double lo, double hi) {
  if (pc::positive_on(p, a, lo)) return true;
  const Ball slope = pc::negated(pc::derivative(p));
  for (const double f : {0x1p-12, 0x1p-6, 0x1p-2}) {
    const double m = lo - (lo - a) * f;
    if (!(a < m && m < lo)) continue;
    if (pc::positive_on(slope, m, hi) && pc::positive_on(p, a, m)) return true;
  }
  return false;
}

pc::Failure old_first_failure(const Ball& in) {
  const Ball p = pc::normalized(in);
  if (!(p.c[0] > p.e[0] + kTiny)) return {};
  if (p.n == 0) return {pc::Outcome::none};
  const polynomial::Polynomial<double> q{p.c[0], p.c[1], p.c[2], p.c[3], p.c[4]};
  const std::optional<double> r = polynomial::first_failure(q, 0.0, std::optional<double>());
  if (!r) return pc::positive_from(p, 0) ? pc::Failure{pc::Outcome::none} : pc::Failure{};
  pc::Failure f{pc::Outcome::root};
  if (!pc::enclose_crossing(p, *r, Sign::positive, f.lo, f.hi) || !(f.lo > 0)) return {};
  if (p.n > 2 && !old_no_root_before_crossing(p, 0, f.lo, f.hi)) return {};
  return f;
}

TEST(CertifiedBitIdentity, FirstFailureIsTheOldOne) {
  // Certificates c0 + (t - r1) (t - r2) ... shaped (a positive value at 0, roots or none
  // ahead), scaled from 2^-600 to 2^600, bounds from 2^-52 to 2^-8 relative, every degree.
  std::mt19937_64 rng(38);
  std::uniform_real_distribution<double> U(0, 1);
  int roots = 0, nones = 0, uncertain = 0;
  for (int trial = 0; trial < 100000; ++trial) {
    Ball b;
    b.n = 1 + static_cast<int>(rng() % 4);
    double q[5] = {1, 0, 0, 0, 0};
    for (int d = 1; d <= b.n; ++d) {
      const double root = (rng() % 4 == 0 ? -1 : 1) * std::ldexp(0.5 + U(rng), static_cast<int>(rng() % 20) - 10);
      for (int j = d; j >= 1; --j) q[j] = q[j - 1] - root * q[j];
      q[0] *= -root;
    }
    const double scale = std::ldexp(1.0, static_cast<int>(rng() % 1200) - 600);
    const double sign0 = q[0] > 0 ? 1 : -1;
    const double eta = std::ldexp(1.0, -8 - static_cast<int>(rng() % 45));
    for (int k = 0; k <= b.n; ++k) {
      b.c[k] = sign0 * q[k] * scale;
      b.e[k] = rng() % 4 == 0 ? 0 : std::fabs(b.c[k]) * eta;
    }
    if (rng() % 3 == 0) b.c[0] += std::fabs(b.c[0]) * U(rng);  // lifted: fewer or no roots
    const pc::Failure fast = pc::first_failure(b), ref = old_first_failure(b);
    ASSERT_EQ(fast.outcome, ref.outcome) << trial;
    ASSERT_TRUE(same_bits(fast.lo, ref.lo) && same_bits(fast.hi, ref.hi)) << trial;
    roots += fast.outcome == pc::Outcome::root;
    nones += fast.outcome == pc::Outcome::none;
    uncertain += fast.outcome == pc::Outcome::uncertain;
  }
  std::cout << "[bit identity] first_failure: " << roots << " roots, " << nones << " none, " << uncertain
            << " uncertain of 100000\n";
  EXPECT_GT(roots, 10000);
  EXPECT_GT(nones, 5000);  // about 9,700 with these inputs: the no-root path is exercised
}

}  // namespace
}  // namespace kinetri::certified_test
