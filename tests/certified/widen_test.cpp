// The widened tentative bound (polynomial::certified::widen_positive_until and
// positive_until_tight: positivity on [0, b0 2^m] from the Bernstein coefficients of the
// ball's lower corner) against exact roots (CGAL's algebraic kernel, tests/certified/
// recount.hpp): whenever it widens, the lower corner sum (c_k - e_k) t^k, which is below
// every polynomial of the ball for t >= 0, has no real root in [0, bound] (and is positive
// at 0), so no polynomial of the ball has one. Random balls of certificate-like
// polynomials (narrow and wide error balls, 1e-300 .. 1e300 coefficient scales, time
// scales 2^-40 .. 2^40, a vanishing leading coefficient) and adversarial ones: b0 chosen
// so that a rung lands just before or just after a simple root, a double root, a cluster
// or a near-double complex pair, for the lower corner itself.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "certified/recount.hpp"
#include "kinetri/polynomial/certified_roots.hpp"

namespace kinetri::certified_test {
namespace {

namespace pc = polynomial::certified;
using pc::Ball;

RPoly from_roots(const Rational& lead, const std::vector<Rational>& roots) {
  RPoly p = RPoly::constant(lead);
  for (const Rational& r : roots) p = p * RPoly::linear(-r, Rational(1));
  return p;
}

/// The ball's lower corner, exactly.
RPoly lower_corner(const Ball& b) {
  RPoly p;
  for (int k = 0; k <= b.n; ++k) p.set(k, Rational(b.c[k]) - Rational(b.e[k]));
  return p;
}

/// No real root of p in [0, t] and p(0) > 0 (t finite).
bool positive_on_closed(const RPoly& p, double t) {
  if (number::sign_of(p[0]) != Sign::positive) return false;
  for (const auto& [r, m] : roots_of(p)) {
    (void)m;
    if (cmp(r, point(Rational(0))) >= 0 && cmp(r, point(Rational(t))) <= 0) return false;
  }
  return true;
}

/// The least nonnegative real root of p (as a double, rounded), or infinity.
double least_root(const RPoly& p) {
  for (const auto& [r, m] : roots_of(p)) {
    (void)m;
    if (cmp(r, point(Rational(0))) >= 0) return CGAL::to_double(r);
  }
  return std::numeric_limits<double>::infinity();
}

/// A ball around exact p (each coefficient perturbed by up to eta |p_k|, then rounded; e_k
/// covers the distance), at coefficient scale 2^cs.
Ball ball_around(const RPoly& p, double eta, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  Ball b;
  b.n = 4;
  for (int k = 0; k <= 4; ++k) {
    const double exact = p[k].convert_to<double>();
    const double bound = eta * std::fabs(exact);
    b.c[k] = exact + U(rng) * bound;
    const double d = std::fabs((Rational(b.c[k]) - p[k]).convert_to<double>());
    b.e[k] = std::max(bound, d) * (1 + 0x1p-20);
  }
  return b;
}

/// Certificate-like quartics (positive at 0): separated roots, a cluster, a double root, a
/// near-double complex pair, a leading coefficient that vanishes (degree 3 inside a
/// degree-4 ball), roots at time scale s.
RPoly shape(std::mt19937_64& rng, int which, double s) {
  std::uniform_real_distribution<double> U(0, 1);
  const Rational S(s);
  const Rational lead(rng() % 2 ? 1.0 + U(rng) : -1.0 - U(rng));
  const auto R = [&](double x) { return Rational(s * x); };
  RPoly p;
  switch (which) {
    case 0:
      p = from_roots(lead, {R(0.1 + U(rng)), R(1.2 + U(rng)), R(-U(rng)), R(2.5 + U(rng))});
      break;
    case 1: {
      const double c = 0.2 + U(rng);
      p = from_roots(lead, {R(c), R(c * (1 + 1e-9)), R(-1), R(3)});
      break;
    }
    case 2: {
      const double c = 0.2 + U(rng);
      p = from_roots(lead, {R(c), R(c)}) * RPoly{S * S, Rational(0), Rational(1)};
      break;
    }
    case 3: {  // (t - c)^2 + (eps c)^2 times a positive quadratic: no real root near c
      const double c = 0.2 + U(rng), eps = std::ldexp(1.0, -static_cast<int>(rng() % 40));
      p = RPoly{R(c) * R(c) * Rational(1 + eps * eps), -Rational(2) * R(c), Rational(1)} *
          RPoly{S * S, R(0.5), Rational(1)} * RPoly::constant(lead);
      break;
    }
    default:  // a cubic with a root, in a degree-4 ball (its t^4 coefficient 0 +- e)
      p = from_roots(lead, {R(0.3 + U(rng)), R(-U(rng)), R(2 + U(rng))});
      break;
  }
  if (number::sign_of(p[0]) == Sign::negative) p = p * RPoly::constant(Rational(-1));
  return p;
}

TEST(CertifiedWiden, RandomBallsWidenOnlyWherePositive) {
  std::mt19937_64 rng(61);
  std::uniform_real_distribution<double> U(-1, 1);
  int widened = 0, finite = 0, rung[8] = {};
  double closest = std::numeric_limits<double>::infinity();  // least (first root / bound) over widened balls
  for (int trial = 0; trial < 6000; ++trial) {
    const int which = trial % 5;
    const double s = std::ldexp(1.0, static_cast<int>(rng() % 81) - 40);
    RPoly p = shape(rng, which, s);
    // Coefficient scale 2^-990 .. 2^990 (1e-300 .. 1e300) for a tenth of the trials.
    // (Clamped so that no coefficient exceeds 2^1000: the ball must be finite.)
    if (trial % 10 == 9) {
      int top = -1100;
      for (int k = 0; k <= 4; ++k)
        if (p[k] != 0) top = std::max(top, std::ilogb(std::fabs(p[k].convert_to<double>())));
      const int x = std::min(static_cast<int>(rng() % 1981) - 990, 1000 - top);
      p = p * RPoly::constant(Rational(std::ldexp(1.0, x)));
    }
    const double etas[4] = {1e-15, 1e-9, 1e-5, 1e-2};
    const double eta = etas[trial / 5 % 4];
    Ball b = ball_around(p, eta, rng);
    if (which == 4) b.e[4] = std::ldexp(std::fabs(b.c[1]), -30) + 1e-300;  // vanishing t^4: 0 +- e
    const double b0 = pc::positive_until(b), t = pc::positive_until_tight(b);
    if (!(b0 > 0) || !std::isfinite(b0)) {
      ASSERT_TRUE(t == b0 || (std::isnan(t) && std::isnan(b0))) << trial;
      continue;
    }
    ++finite;
    ASSERT_GE(t, b0) << trial;
    if (t == b0) continue;
    ++widened;
    const int m = std::ilogb(t / b0);
    ASSERT_EQ(t, std::ldexp(b0, m)) << trial;  // a rung, exactly
    ++rung[m];
    const RPoly low = lower_corner(b);
    ASSERT_TRUE(positive_on_closed(low, t)) << "trial " << trial << " bound " << t << " b0 " << b0;
    // And the exact polynomial the ball was drawn around.
    ASSERT_TRUE(positive_on_closed(p, t)) << trial;
    closest = std::min(closest, least_root(low) / t);
  }
  std::cout << "[widen] " << finite << " finite b0, " << widened << " widened (rungs";
  for (int m = 1; m <= pc::kWidenSteps; ++m) std::cout << " 2^" << m << " " << rung[m];
  std::cout << "); least first root / bound of the lower corner " << closest << "\n";
  // The widening must matter: most certificate-like balls with a finite bound widen.
  EXPECT_GT(widened, finite / 2);
}

/// b0 placed so that rung `m` lands at `at`: widen_positive_until proves positivity on
/// [0, b0 2^m'] for any rung it returns, whatever b0 is (the Bernstein test stands alone).
TEST(CertifiedWiden, RungsNextToRootsOfTheLowerCorner) {
  std::mt19937_64 rng(62);
  std::uniform_real_distribution<double> U(0, 1);
  int widened = 0, beyond = 0, asked = 0;
  double closest = std::numeric_limits<double>::infinity();
  for (int trial = 0; trial < 12000; ++trial) {
    const int which = trial % 4;
    const double s = std::ldexp(1.0, static_cast<int>(rng() % 61) - 30);
    RPoly p = shape(rng, which, s);
    const int degree = trial % 7 == 6 ? 1 + static_cast<int>(rng() % 3) : 4;
    if (degree < 4) {  // degree 1..3: a real root in (0.1 s, 1.1 s), the others negative or complex
      std::vector<Rational> roots{Rational(s * (0.1 + U(rng)))};
      for (int k = 1; k < degree; ++k) roots.push_back(Rational(-s * U(rng)));
      p = from_roots(Rational(1.0 + U(rng)), roots);
      if (number::sign_of(p[0]) == Sign::negative) p = p * RPoly::constant(Rational(-1));
    }
    const double eta = trial % 3 == 0 ? 0.0 : trial % 3 == 1 ? 1e-12 : 1e-4;
    Ball b = ball_around(p, eta, rng);
    b.n = degree;
    const RPoly low = lower_corner(b);
    const double root = least_root(low);  // the first root of the corner (the nearest approach for shape 3)
    const double target = std::isfinite(root) ? root : s * (0.2 + U(rng));
    // A rung just before or after the root: relative offsets 2^-50 .. 2^-2, either side.
    const double off = std::ldexp(1.0, -2 - static_cast<int>(rng() % 49)) * (rng() % 2 ? 1 : -1);
    const int r = 1 + static_cast<int>(rng() % static_cast<unsigned>(pc::kWidenSteps));
    const double b0 = std::ldexp(target * (1 + off), -r);
    ++asked;
    const double t = pc::widen_positive_until(b, b0);
    if (t == b0) continue;
    ++widened;
    ASSERT_TRUE(positive_on_closed(low, t)) << "trial " << trial << " root " << root << " bound " << t << " off " << off;
    beyond += std::isfinite(root) && t > root * (1 - 1e-3);
    closest = std::min(closest, root / t);
  }
  std::cout << "[widen] rungs at roots: " << widened << "/" << asked << " widened; least root / bound " << closest
            << "; bounds within 0.1% below a root " << beyond << "\n";
  EXPECT_GT(widened, asked / 4);
}

/// Quartics given by their Bernstein coefficients on [0, H], H = b0 2^r: one coefficient
/// negative enough (or nearly) for a root in [0, H], the others positive, so the test of
/// every weight C(j, k) / C(4, k) decides (a wrong weight would pass a rung with a root).
TEST(CertifiedWiden, EveryBernsteinWeightDecides) {
  std::mt19937_64 rng(63);
  std::uniform_real_distribution<double> U(0, 1);
  const int binom[5] = {1, 4, 6, 4, 1};
  int widened = 0, with_root = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    const int j0 = 1 + static_cast<int>(rng() % 4);
    Rational b[5];
    for (int j = 0; j <= 4; ++j) b[j] = Rational(0.5 + 1.5 * U(rng));
    b[j0] = Rational(-4 * U(rng));
    const double b0 = std::ldexp(0.3 + U(rng), static_cast<int>(rng() % 41) - 20);
    const int r = 1 + static_cast<int>(rng() % static_cast<unsigned>(pc::kWidenSteps));
    const Rational H = Rational(std::ldexp(b0, r));
    // s^k coefficient of sum_j b_j C(4, j) s^j (1 - s)^(4 - j), then t = H s.
    RPoly p;
    Rational Hk(1);
    for (int k = 0; k <= 4; ++k) {
      Rational a(0);
      for (int j = 0; j <= k; ++j) {
        int c = 1;  // C(4 - j, k - j)
        for (int i = 0; i < k - j; ++i) c = c * (4 - j - i) / (i + 1);
        a += b[j] * Rational(binom[j] * c * ((k - j) % 2 ? -1 : 1));
      }
      p.set(k, a / Hk);
      Hk *= H;
    }
    const Ball ball = ball_around(p, 0.0, rng);
    const RPoly low = lower_corner(ball);
    const bool root = !positive_on_closed(low, std::ldexp(b0, r));
    with_root += root;
    const double t = pc::widen_positive_until(ball, b0);
    if (t == b0) continue;
    ++widened;
    ASSERT_TRUE(positive_on_closed(low, t)) << "trial " << trial << " j " << j0 << " b " << b[j0].convert_to<double>();
  }
  std::cout << "[widen] Bernstein-given quartics: " << with_root << "/6000 with a root in [0, H], " << widened
            << " widened\n";
  EXPECT_GT(widened, 1000);
  EXPECT_GT(with_root, 1000);
}

/// Special inputs: NaN or infinite coefficients and bounds, b0 outside the range, degree 0
/// to 4, overflowing rungs. Never a wider bound than the exact corner allows.
TEST(CertifiedWiden, SpecialInputsNeverWidenWrongly) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  Ball b;
  b.n = 4;
  b.c[0] = 1;
  b.c[1] = -1;
  b.c[2] = 1;
  b.c[3] = 0.1;
  b.c[4] = 0.1;
  const double b0 = pc::positive_until(b);
  ASSERT_GT(b0, 0);
  const double t = pc::widen_positive_until(b, b0);
  EXPECT_GT(t, b0);
  EXPECT_TRUE(positive_on_closed(lower_corner(b), t));
  for (const double bad : {inf, -inf, nan}) {
    for (int k = 0; k <= 4; ++k) {
      Ball q = b;
      q.c[k] = bad;
      EXPECT_EQ(pc::widen_positive_until(q, b0), b0) << k << " " << bad;
      q = b;
      q.e[k] = bad;
      EXPECT_EQ(pc::widen_positive_until(q, b0), b0) << k << " " << bad;
    }
  }
  EXPECT_EQ(pc::widen_positive_until(b, 0x1p-201), 0x1p-201);
  EXPECT_EQ(pc::widen_positive_until(b, 0x1p181), 0x1p181);
  // Huge coefficients: a rung whose corner overflows does not pass.
  Ball h = b;
  for (int k = 0; k <= 4; ++k) h.c[k] = b.c[k] * 0x1p1000;
  const double th = pc::widen_positive_until(h, b0);
  EXPECT_TRUE(th == b0 || positive_on_closed(lower_corner(h), th));
  // Degrees 1..3 (the weights of each degree).
  for (int n = 1; n <= 3; ++n) {
    Ball q;
    q.n = n;
    q.c[0] = 1;
    q.c[1] = -0.5;
    for (int k = 2; k <= n; ++k) q.c[k] = 0.2;
    const double q0 = pc::positive_until(q), tq = pc::widen_positive_until(q, q0);
    EXPECT_TRUE(tq == q0 || positive_on_closed(lower_corner(q), tq)) << n;
  }
}

}  // namespace
}  // namespace kinetri::certified_test
