// The certified filter (polynomial/certified_roots.hpp, kinetic/certified.hpp) against
// exact answers from CGAL: whenever the filter answers (not `uncertain`), the answer holds
// for the exact polynomial inside the ball; the engine's certificate balls contain the
// exact certificate of the exact state; and the filter answers often enough to matter
// (rates printed; asserted only where a low rate would be a real regression).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "certified/recount.hpp"
#include "kinetri/kinetic/certified.hpp"
#include "kinetri/polynomial/certified_roots.hpp"

namespace kinetri::certified_test {
namespace {

namespace pc = polynomial::certified;
using pc::Ball;
using pc::Outcome;

RPoly from_roots(const Rational& lead, const std::vector<Rational>& roots) {
  RPoly p = RPoly::constant(lead);
  for (const Rational& r : roots) p = p * RPoly::linear(-r, Rational(1));
  return p;
}

/// A ball around the exact p: each coefficient perturbed by up to eta |p_k| (+ a tiny
/// absolute part), then rounded to double; e_k covers the actual distance.
Ball ball_around(const RPoly& p, double eta, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  Ball b;
  b.n = 4;
  for (int k = 0; k <= 4; ++k) {
    const double exact = p[k].convert_to<double>();
    const double bound = eta * std::fabs(exact) + 1e-300;
    b.c[k] = exact + U(rng) * bound;
    // The distance to the exact coefficient, rounded up, times a safety factor that the
    // filter must tolerate.
    const double d = std::fabs((Rational(b.c[k]) - p[k]).convert_to<double>());
    b.e[k] = std::max(bound, d) * (1 + 0x1p-20);
  }
  return b;
}

bool no_root_in(const RPoly& p, const Rational& a, const std::optional<Rational>& b) {
  for (const auto& [r, m] : roots_of(p)) {
    (void)m;
    if (cmp(r, point(a)) >= 0 && (!b || cmp(r, point(*b)) <= 0)) return false;
  }
  return true;
}

/// Roots drawn like certificates': separated ones, a cluster, a touch, a root within
/// rounding of 0 (an edge just flipped), at time scale s.
RPoly certificate_like(std::mt19937_64& rng, int shape) {
  std::uniform_real_distribution<double> U(0, 1);
  const double s = std::ldexp(1.0, static_cast<int>(rng() % 20) - 10);
  const Rational lead(rng() % 2 ? 1.0 + U(rng) : -1.0 - U(rng));
  switch (shape) {
    case 0:  // separated
      return from_roots(lead, {Rational(s * (0.1 + U(rng))), Rational(s * (1.2 + U(rng))), Rational(-s * U(rng)),
                               Rational(s * (2.5 + U(rng)))});
    case 1: {  // a cluster 1e-9 wide
      const double c = s * (0.2 + U(rng));
      return from_roots(lead, {Rational(c), Rational(c * (1 + 1e-9)), Rational(-s), Rational(3 * s)});
    }
    case 2: {  // a touch (double root) and a complex pair
      const double c = s * (0.2 + U(rng));
      return from_roots(lead, {Rational(c), Rational(c)}) * RPoly{Rational(s * s), Rational(0), Rational(1)};
    }
    default: {  // just flipped: a simple root 1e-13 s after 0 (negative at 0, rising)
      const double c = s * 1e-13 * (1 + U(rng));
      return from_roots(Rational(1.0 + U(rng)), {Rational(c), Rational(-s * U(rng)), Rational(s * (1 + U(rng)))}) *
             RPoly::linear(Rational(-s * 3), Rational(-1));
    }
  }
}

TEST(CertifiedFilter, AnswersHoldForTheExactPolynomial) {
  std::mt19937_64 rng(21);
  int answered[4] = {0, 0, 0, 0}, asked[4] = {0, 0, 0, 0};
  for (int trial = 0; trial < 4000; ++trial) {
    const int shape = trial % 4;
    const RPoly p = certificate_like(rng, shape);
    const double eta = trial % 8 < 6 ? 1e-15 : 1e-9;
    const Ball b = ball_around(p, eta, rng);
    const Sign exact0 = number::sign_of(p[0]);
    // Signs at points.
    for (double x : {0.0, 1e-12, 0.3, 1.0, 7.0}) {
      const Sign s = pc::sign_at(b, x);
      if (s != Sign::zero) { ASSERT_EQ(s, number::sign_of(p(Rational(x)))) << trial << " x " << x; }
    }
    // first_failure (answers only for p(0) > 0 certain).
    const pc::Failure f = pc::first_failure(b);
    if (f.outcome != Outcome::uncertain) {
      ASSERT_EQ(exact0, Sign::positive) << trial;
      const std::optional<Algebraic> F = failure(p, Rational(0), false);
      if (f.outcome == Outcome::none) {
        ASSERT_FALSE(F.has_value()) << trial;
      } else {
        ASSERT_TRUE(F.has_value()) << trial;
        ASSERT_LT(cmp(point(Rational(f.lo)), *F), 0) << trial;
        ASSERT_LT(cmp(*F, point(Rational(f.hi))), 0) << trial;
      }
    }
    // After turning valid, with p(0) < 0 certain, or known (shape 3: exactly negative).
    for (const bool known : {false, true}) {
      if (known && exact0 != Sign::negative) continue;
      const pc::Failure g = pc::failure_after_turning_valid(b, known);
      if (shape == 3 && eta < 1e-12) {
        ++asked[known ? 3 : 2];
        answered[known ? 3 : 2] += g.outcome != Outcome::uncertain;
      }
      if (g.outcome == Outcome::uncertain) continue;
      ASSERT_EQ(exact0, Sign::negative) << trial;
      const std::optional<Algebraic> F = failure(p, Rational(0), true);
      if (g.outcome == Outcome::none) {
        ASSERT_FALSE(F.has_value()) << trial;
      } else {
        ASSERT_TRUE(F.has_value()) << trial;
        ASSERT_LT(cmp(point(Rational(g.lo)), *F), 0) << trial;
        ASSERT_LT(cmp(*F, point(Rational(g.hi))), 0) << trial;
      }
      double turned = 0;
      const double until = pc::positive_after_turn_until(b, known, turned);
      if (until > 0) {
        // One odd root in (0, turned), positive on [turned, until].
        int odd = 0;
        for (const auto& [r, m] : roots_of(p))
          if (cmp(r, point(Rational(0))) > 0 && cmp(r, point(Rational(until))) <= 0) {
            ASSERT_LT(cmp(r, point(Rational(turned))), 0) << trial;
            odd += m % 2;
          }
        ASSERT_EQ(odd, 1) << trial;
      }
    }
    if (shape == 0 && eta < 1e-12) {
      ++asked[0];
      answered[0] += f.outcome != Outcome::uncertain || exact0 != Sign::positive;
    }
    // Positivity.
    const double until = pc::positive_until(b);
    if (until > 0) {
      ASSERT_EQ(exact0, Sign::positive) << trial;
      ASSERT_TRUE(no_root_in(p, Rational(0), std::isfinite(until) ? std::optional<Rational>(Rational(until))
                                                                   : std::optional<Rational>()))
          << trial;
    }
    for (const auto& [a, c] : {std::pair{0.0, 0.05}, std::pair{0.01, 0.9}, std::pair{1.0, 4.0}}) {
      if (pc::positive_on(b, a, c)) {
        ASSERT_EQ(number::sign_of(p(Rational(a))), Sign::positive) << trial;
        ASSERT_TRUE(no_root_in(p, Rational(a), Rational(c))) << trial;
      }
      if (pc::positive_from(b, a)) {
        ASSERT_EQ(number::sign_of(p(Rational(a))), Sign::positive) << trial;
        ASSERT_TRUE(no_root_in(p, Rational(a), std::nullopt)) << trial;
      }
    }
  }
  std::cout << "[filter] first_failure answered " << answered[0] << "/" << asked[0]
            << " (separated roots, eta 1e-15); after turning valid, just flipped: " << answered[2] << "/" << asked[2]
            << " (sign at 0 from the ball), " << answered[3] << "/" << asked[3] << " (known negative)\n";
  EXPECT_GT(answered[0], asked[0] * 9 / 10);
  EXPECT_GT(answered[3], asked[3] * 9 / 10);
}

// ---- the engine's certificate balls ----

using kinetic::Motion;
using kinetic::Vec2;
using kinetic::certified::CertDisc;

struct State {
  std::vector<Motion<double>> motion;
  std::vector<double> r;
  double now;
  Vec2<double> g;
};

/// Four or more discs with random states: reference times before now (long flights
/// included), optional gravity, coordinates around an offset, speeds of a scale.
State random_state(std::mt19937_64& rng, int n, double offset, double speed, bool gravity, bool exact_grid) {
  std::uniform_real_distribution<double> U(-1, 1);
  State s;
  s.now = std::fabs(U(rng)) * 10;
  s.g = gravity ? Vec2<double>{0.3 * U(rng), -9.81} : Vec2<double>{0, 0};
  for (int i = 0; i < n; ++i) {
    const double tr = exact_grid ? s.now : s.now - std::fabs(U(rng)) * (rng() % 4 == 0 ? 3.0 : 0.01);
    const double x = exact_grid ? offset + 0.125 * (i % 2) : offset + 0.1 * U(rng);
    const double y = exact_grid ? 0.125 * (i / 2) : 0.1 * U(rng);
    s.motion.push_back({x, y, speed * U(rng), speed * U(rng), tr});
    s.r.push_back(exact_grid ? 0x1p-5 : 0.01 + 0.02 * std::fabs(U(rng)));
  }
  return s;
}

polynomial::MovingDisc<Rational> exact_at_now(const State& s, int i) {
  return kinetic::certified::exact_moving(s.motion[static_cast<std::size_t>(i)], s.r[static_cast<std::size_t>(i)],
                                          Rational(s.now), Rational(s.g.x), Rational(s.g.y));
}
CertDisc cert_at_now(const State& s, int i) {
  return kinetic::certified::cert_disc(s.motion[static_cast<std::size_t>(i)], s.r[static_cast<std::size_t>(i)], s.now,
                                       s.g);
}

/// collision_time's semantics from 0 for exact discs at now, by CGAL.
std::optional<Algebraic> contact_exact(const polynomial::MovingDisc<Rational>& a,
                                       const polynomial::MovingDisc<Rational>& b) {
  const Rational dx = a.x - b.x, dy = a.y - b.y, dvx = a.vx - b.vx, dvy = a.vy - b.vy, sigma = a.r + b.r;
  const Rational bb = dx * dvx + dy * dvy, c = dx * dx + dy * dy - sigma * sigma, aa = dvx * dvx + dvy * dvy;
  if (bb >= 0) return std::nullopt;
  if (c <= 0) return point(Rational(0));
  if (bb * bb - aa * c < 0) return std::nullopt;
  return roots_of(RPoly{c, 2 * bb, aa}).front().first;
}

void expect_contains(const Ball& b, const RPoly& exact, const char* what, int trial) {
  for (int k = 0; k <= b.n; ++k) {
    const Rational d = abs(Rational(b.c[k]) - exact[k]);
    ASSERT_LE(d, Rational(b.e[k])) << what << " trial " << trial << " coefficient " << k;
  }
  for (int k = b.n + 1; k <= 4; ++k) ASSERT_EQ(exact[k], 0) << what;
}

TEST(CertifiedBalls, EngineCertificatesContainTheExactOnes) {
  std::mt19937_64 rng(22);
  double worst_ratio = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double offset = trial % 5 == 0 ? 1e6 : trial % 5 == 1 ? 1e-3 : 0.5;
    const double speed = trial % 7 == 0 ? 1e-9 : trial % 7 == 1 ? 1e3 : 1.0;
    const State s = random_state(rng, 4, offset, speed, trial % 2 == 0, trial % 11 == 0);
    const CertDisc c[4] = {cert_at_now(s, 0), cert_at_now(s, 1), cert_at_now(s, 2), cert_at_now(s, 3)};
    const polynomial::MovingDisc<Rational> x[4] = {exact_at_now(s, 0), exact_at_now(s, 1), exact_at_now(s, 2),
                                                    exact_at_now(s, 3)};
    // The double state is within its bound of the exact state.
    for (int i = 0; i < 4; ++i) {
      ASSERT_LE(abs(Rational(c[i].m.p.x) - x[i].x), Rational(c[i].e.dp)) << trial;
      ASSERT_LE(abs(Rational(c[i].m.p.y) - x[i].y), Rational(c[i].e.dp)) << trial;
      ASSERT_LE(abs(Rational(c[i].m.v.x) - x[i].vx), Rational(c[i].e.dvx)) << trial;
      ASSERT_LE(abs(Rational(c[i].m.v.y) - x[i].vy), Rational(c[i].e.dvy)) << trial;
    }
    const Ball power = kinetic::certified::power_ball(c[0], c[1], c[2], c[3]);
    expect_contains(power, -polynomial::power_polynomial(x[0], x[1], x[2], x[3]), "power", trial);
    const Ball orient = kinetic::certified::orient_ball(c[0], c[1], c[2]);
    expect_contains(orient, polynomial::orient_polynomial(x[0], x[1], x[2]), "orient", trial);
    for (int k = 0; k < 5; ++k)
      if (power.c[k] != 0) worst_ratio = std::max(worst_ratio, power.e[k] / std::fabs(power.c[k]));
    // Contact and walls: certified answers are the exact ones.
    const pc::Failure f = kinetic::certified::contact(c[0], c[1]);
    if (f.outcome != Outcome::uncertain) {
      const std::optional<polynomial::ExactTime> t = kinetic::certified::exact_contact(x[0], x[1], Rational(0));
      ASSERT_EQ(t.has_value(), f.outcome == Outcome::root) << trial;
      if (t) {
        const std::optional<Algebraic> cg = contact_exact(x[0], x[1]);
        ASSERT_TRUE(cg.has_value());
        if (f.lo == 0 && f.hi == 0) {
          ASSERT_EQ(cmp(*cg, point(Rational(0))), 0) << trial;
        } else {
          ASSERT_LT(cmp(point(Rational(f.lo)), *cg), 0) << trial;
          ASSERT_LT(cmp(*cg, point(Rational(f.hi))), 0) << trial;
        }
      }
    }
    for (std::uint32_t k = 0; k < 4; ++k) {
      const double side = offset + 1.0;
      const pc::Failure w = kinetic::certified::static_wall(c[0], k, side, side, s.g);
      if (w.outcome == Outcome::uncertain) continue;
      const std::optional<polynomial::ExactTime> t =
          kinetic::certified::exact_static_wall(x[0], k, side, side, Rational(s.g.x), Rational(s.g.y), Rational(0));
      ASSERT_EQ(t.has_value(), w.outcome == Outcome::root) << trial << " wall " << k;
      if (t && w.lo == w.hi) { ASSERT_EQ(polynomial::compare(*t, Rational(w.lo)), 0) << trial; }
      if (t && w.lo != w.hi) {
        ASSERT_GT(polynomial::compare(*t, Rational(w.lo)), 0) << trial;
        ASSERT_LT(polynomial::compare(*t, Rational(w.hi)), 0) << trial;
      }
    }
  }
  std::cout << "[balls] largest e_k / |c_k| of a power certificate: " << worst_ratio << "\n";
}

// contact's enclosures from the corners of the coefficients' box (docs/certified.md, section
// 12) hold the exact contact time (CGAL), on approaches from a gap of an ulp to a few radii,
// head-on and oblique (grazes included), with and without gravity, long flights included.
TEST(CertifiedBalls, ContactEnclosuresHoldTheExactTime) {
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> U(-1, 1);
  int asked = 0, decided = 0, roots = 0, misses = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double offset = trial % 5 == 0 ? 1e6 : trial % 5 == 1 ? 1e-3 : 0.5;
    const double speed = trial % 7 == 0 ? 1e-9 : trial % 7 == 1 ? 1e3 : 1.0;
    State s = random_state(rng, 2, offset, speed, trial % 2 == 0, false);
    // Disc 1 placed at a gap of 2^-k radii from disc 0 at now (reference time now, so the
    // state is exact there; every third trial keeps a long flight instead), moving toward
    // it with an offset across the line of centres (a graze when near 1).
    Motion<double>& a = s.motion[0];
    Motion<double>& b = s.motion[1];
    const double gap = std::ldexp(1.0, -static_cast<int>(rng() % 50));
    const double sigma = s.r[0] + s.r[1];
    const Vec2<double> pa = a.position_at(s.now, s.g), va = a.velocity_at(s.now, s.g);
    const double across = trial % 4 == 0 ? 0.999999 : U(rng) * 0.9;
    b.x = pa.x + sigma * (1 + gap);
    b.y = pa.y + sigma * across * (trial % 3 == 0 ? 1.0 : 0.5);
    b.vx = va.x - speed * (0.5 + std::fabs(U(rng)));
    b.vy = va.y + speed * 1e-3 * U(rng);
    b.t_ref = s.now;
    if (trial % 3 == 0) {
      // About the same state at now, reached after a flight of 0.01 (rounded: dt != 0).
      const double dt = 0.01;
      b.t_ref = s.now - dt;
      b.vx -= s.g.x * dt;
      b.vy -= s.g.y * dt;
      b.x -= b.vx * dt + s.g.x * dt * dt / 2;
      b.y -= b.vy * dt + s.g.y * dt * dt / 2;
    }
    const CertDisc c[2] = {cert_at_now(s, 0), cert_at_now(s, 1)};
    const polynomial::MovingDisc<Rational> x[2] = {exact_at_now(s, 0), exact_at_now(s, 1)};
    const pc::Failure f = kinetic::certified::contact(c[0], c[1]);
    ++asked;
    if (f.outcome == Outcome::uncertain) continue;
    ++decided;
    const std::optional<Algebraic> cg = contact_exact(x[0], x[1]);
    ASSERT_EQ(cg.has_value(), f.outcome == Outcome::root) << trial;
    if (!cg) {
      ++misses;
      continue;
    }
    if (f.lo == 0 && f.hi == 0) {
      ASSERT_EQ(cmp(*cg, point(Rational(0))), 0) << trial;
      continue;
    }
    ++roots;
    ASSERT_LT(cmp(point(Rational(f.lo)), *cg), 0) << trial;
    ASSERT_LT(cmp(*cg, point(Rational(f.hi))), 0) << trial;
  }
  std::cout << "[balls] contacts decided " << decided << "/" << asked << " (" << roots << " enclosed, " << misses
            << " misses)\n";
  EXPECT_GT(decided, asked * 9 / 10);
  EXPECT_GT(roots, asked / 2);
}

// Hull certificates of discs whose velocities along an axis are equal and exact (vx = 0
// after a drop from rest, no horizontal gravity): exactly linear, and orient_ball_still says
// so; its answers are the exact ones (CGAL), and it decides where orient_ball cannot.
TEST(CertifiedBalls, StillAxisHullCertificatesAreLinear) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> U(-1, 1);
  int decided = 0, rescued = 0, roots = 0;
  const int trials = 3000;
  for (int trial = 0; trial < trials; ++trial) {
    const bool gravity = trial % 2 == 0;
    State s = random_state(rng, 3, trial % 3 == 0 ? 0.5 : 1e-3, trial % 5 == 0 ? 1e-6 : 1.0, gravity, false);
    // Along x (gravity is (0.3 U, -9.81) in random_state: make it vertical) or along y
    // without gravity: one common velocity.
    const bool along_x = gravity || trial % 4 == 1;
    if (gravity) s.g.x = 0;
    const double common = trial % 3 == 0 ? 0.0 : U(rng);
    for (Motion<double>& m : s.motion) (along_x ? m.vx : m.vy) = common;
    if (trial % 7 == 0) {
      // Nearly collinear along the other axis, as discs on a floor: the degree-2 bound
      // is then often uncertain.
      for (Motion<double>& m : s.motion) (along_x ? m.y : m.x) = 0.25 + 1e-12 * U(rng);
    }
    const CertDisc c[3] = {cert_at_now(s, 0), cert_at_now(s, 1), cert_at_now(s, 2)};
    const polynomial::MovingDisc<Rational> x[3] = {exact_at_now(s, 0), exact_at_now(s, 1),
                                                    exact_at_now(s, 2)};
    const RPoly exact = polynomial::orient_polynomial(x[0], x[1], x[2]);
    ASSERT_LE(exact.degree(), 1) << trial;
    const std::optional<Ball> still = kinetic::certified::orient_ball_still(c[0], c[1], c[2]);
    const Ball full = kinetic::certified::orient_ball(c[0], c[1], c[2]);
    if (full.n <= 1) {
      ASSERT_FALSE(still.has_value()) << trial;  // already lowered (co-moving discs)
      continue;
    }
    ASSERT_TRUE(still.has_value()) << trial;
    ASSERT_EQ(still->n, 1) << trial;
    expect_contains(*still, exact, "still orient", trial);
    const pc::Failure f = pc::first_failure(*still);
    if (f.outcome == Outcome::uncertain) continue;
    ++decided;
    rescued += pc::first_failure(full).outcome == Outcome::uncertain;
    ASSERT_EQ(number::sign_of(exact[0]), Sign::positive) << trial;
    const std::optional<Algebraic> F = failure(exact, Rational(0), false);
    ASSERT_EQ(F.has_value(), f.outcome == Outcome::root) << trial;
    if (F) {
      ++roots;
      ASSERT_LT(cmp(point(Rational(f.lo)), *F), 0) << trial;
      ASSERT_LT(cmp(*F, point(Rational(f.hi))), 0) << trial;
    }
  }
  // Different velocities along both axes: nothing to lower.
  State s = random_state(rng, 3, 0.5, 1.0, false, false);
  s.motion[0].vx = 0.5;
  s.motion[1].vx = 0.25;
  s.motion[1].vy = 0.125;
  s.motion[2].vy = 0.375;
  EXPECT_FALSE(
      kinetic::certified::orient_ball_still(cert_at_now(s, 0), cert_at_now(s, 1), cert_at_now(s, 2)));
  std::cout << "[still hulls] decided " << decided << "/" << trials << " (" << roots << " with a root), "
            << rescued << " of them uncertain on the degree-2 ball\n";
  EXPECT_GT(decided, trials / 2);
  EXPECT_GT(rescued, 0);
}

}  // namespace
}  // namespace kinetri::certified_test
