// The predicates against independent exact references: sign conventions on hand-made
// cases, random inputs at every scale, exactly cocircular grids and rings (weighted too),
// and the semi-static error bounds themselves (|double - exact| <= bound).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "geometry/predicate_support.hpp"

namespace kinetri::geometry {
namespace {

using namespace test_support;

/// Everything we know how to compute for one quadruple must agree: the filter, the exact
/// fallback, the generic predicate on Rational, and the independent 4x4 determinant.
void expect_power_agrees(const D& p, const D& q, const D& r, const D& s) {
  const Rational ref = reference_power(p, q, r, s);
  const Sign want = sign_of(ref);
  const Disc<Rational> P{Rational(p.x), Rational(p.y), Rational(p.r)};
  const Disc<Rational> Q{Rational(q.x), Rational(q.y), Rational(q.r)};
  const Disc<Rational> R{Rational(r.x), Rational(r.y), Rational(r.r)};
  const Disc<Rational> S{Rational(s.x), Rational(s.y), Rational(s.r)};
  const Rational generic = power_determinant(P, Q, R, S);
  ASSERT_EQ(generic, ref) << "relative-to-s determinant differs from the 4x4 one";
  EXPECT_EQ(power_test_exact(p, q, r, s), want);
  EXPECT_EQ(power_test_filtered(p, q, r, s), want);
  // The bound is the filter's claim: check it, not only the sign it implies (for the
  // filter and for each of its two stages).
  const double plain = power_determinant(p, q, r, s);
  for (const SemiStatic& f : power_filters(p, q, r, s)) {
    EXPECT_TRUE(f.value == plain || (std::isnan(f.value) && std::isnan(plain)))
        << "filter must evaluate power_determinant<double>: " << f.value << " vs " << plain;
    if (std::isnan(f.value)) {
      EXPECT_FALSE(f.decided);
    }
    if (std::isfinite(f.bound) && std::isfinite(f.value)) {
      EXPECT_LE(abs(Rational(f.value) - ref), Rational(f.bound));
    }
    if (f.decided) {
      EXPECT_EQ(number::sign_of(f.value), want);
    }
  }
}

void expect_orient_agrees(const D& a, const D& b, const D& c) {
  const Rational ref = reference_orient(a.x, a.y, b.x, b.y, c.x, c.y);
  const Sign want = sign_of(ref);
  EXPECT_EQ(orient2d_exact(a.x, a.y, b.x, b.y, c.x, c.y), want);
  EXPECT_EQ(orient2d_filtered(a, b, c), want);
  const SemiStatic f = orient2d_semi_static(a.x, a.y, b.x, b.y, c.x, c.y);
  if (std::isfinite(f.bound) && std::isfinite(f.value)) {
    EXPECT_LE(abs(Rational(f.value) - ref), Rational(f.bound));
  }
}

TEST(Predicates, SignConventions) {
  const D a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  EXPECT_EQ(orient2d_filtered(a, b, c), Sign::positive);
  EXPECT_EQ(orient2d_filtered(b, a, c), Sign::negative);
  EXPECT_EQ(orient2d_filtered(a, b, D{2, 0, 0}), Sign::zero);
  // Unit circle, counterclockwise p, q, r.
  const D p{1, 0, 0}, q{0, 1, 0}, r{-1, 0, 0};
  EXPECT_EQ(power_test_filtered(p, q, r, D{0, 0, 0}), Sign::positive);   // inside
  EXPECT_EQ(power_test_filtered(p, q, r, D{0, -1, 0}), Sign::zero);      // on the circle
  EXPECT_EQ(power_test_filtered(p, q, r, D{0, -2, 0}), Sign::negative);  // outside
  // Weights: a disc outside the circle conflicts once its weight exceeds its power.
  // pow((0,-2), unit circle) = 3, so r^2 = 3 is the tie.
  EXPECT_EQ(power_test_filtered(p, q, r, D{0, -2, 1.5}), Sign::negative);  // 2.25 < 3
  EXPECT_EQ(power_test_filtered(p, q, r, D{0, -2, 2}), Sign::positive);    // 4 > 3
  // Heavier p, q, r shrink the conflict region: a centre inside may become legal.
  const D hp{1, 0, 0.9}, hq{0, 1, 0.9}, hr{-1, 0, 0.9};
  EXPECT_EQ(power_test_filtered(hp, hq, hr, D{0, 0.5, 0}), Sign::negative);
  EXPECT_EQ(power_test_filtered(hp, hq, hr, D{0, 0, 0}), Sign::positive);  // power -0.19 < 0
  // The collinear test: t between p and q conflicts, t beyond q does not.
  EXPECT_EQ(power_test_collinear_filtered(D{0, 0, 0}, D{2, 0, 0}, D{1, 0, 0}), Sign::positive);
  EXPECT_EQ(power_test_collinear_filtered(D{0, 0, 0}, D{2, 0, 0}, D{3, 0, 0}), Sign::negative);
  EXPECT_EQ(power_test_collinear_filtered(D{0, 0, 0}, D{0, 2, 0}, D{0, 3, 0}), Sign::negative);
  // rho^2 = 9 about (3, 0); |(8, 0) - (3, 0)|^2 - 4^2 = 9: a tie.
  EXPECT_EQ(power_test_collinear_filtered(D{0, 0, 0}, D{6, 0, 0}, D{8, 0, 4}), Sign::zero);
}

TEST(Predicates, RandomAtEveryScale) {
  std::mt19937_64 rng(20260101);
  for (double scale : {1e-6, 1e-3, 1.0, 1e3, 1e6, 0.0 /* mixed */}) {
    SCOPED_TRACE(scale);
    for (int i = 0; i < 1500; ++i) {
      const D p = random_disc(rng, scale), q = random_disc(rng, scale), r = random_disc(rng, scale),
              s = random_disc(rng, scale);
      expect_power_agrees(p, q, r, s);
      expect_orient_agrees(p, q, r);
    }
  }
}

TEST(Predicates, CheapBoundRangeEdges) {
  // chat = max x^2 + y^2 + |w| near the ends of the cheap stage's range [2^-450, 2^500]
  // (coordinates about 2^-226 and 2^249 apart), both sides of each end, nearly
  // cocircular quadruples included: both stages and the filter keep their bounds.
  std::mt19937_64 rng(2024);
  int cheap_decided = 0;
  for (int e : {-232, -228, -226, -225, -224, -220, 244, 247, 248, 249, 250, 252}) {
    const double scale = std::ldexp(1.0, e);
    for (int i = 0; i < 300; ++i) {
      const D p = random_disc(rng, scale), q = random_disc(rng, scale), r = random_disc(rng, scale);
      const D s = random_disc(rng, scale);
      expect_power_agrees(p, q, r, s);
      cheap_decided += power_test_semi_static_chat2(p, q, r, s).decided;
      // A unit square scaled, s moved by one ulp: |det| is tiny against the bounds.
      const D a{0, 0, 0}, b{scale, 0, 0}, c{scale, scale, 0};
      D d{0, scale, 0};
      d.x = std::nextafter(d.x, i % 2 ? 1.0 : -1.0);
      expect_power_agrees(a, b, c, d);
    }
  }
  EXPECT_GT(cheap_decided, 0);  // the range is not empty at these scales
}

TEST(Predicates, RandomAroundFarOrigin) {
  // Small configurations far from the origin: the subtractions cancel, the rest rounds.
  std::mt19937_64 rng(7);
  for (double offset : {1e3, 1e6, 1e9, 1e12}) {
    SCOPED_TRACE(offset);
    for (int i = 0; i < 1000; ++i) {
      auto disc = [&] {
        D d = random_disc(rng, 1.0);
        d.x += offset;
        d.y -= offset;
        return d;
      };
      const D p = disc(), q = disc(), r = disc(), s = disc();
      expect_power_agrees(p, q, r, s);
      expect_orient_agrees(p, q, r);
    }
  }
}

TEST(Predicates, CocircularIntegerGrid) {
  // Every axis-parallel rectangle of grid points is cocircular; equal radii keep it
  // co-power-circular. Scaled by 2^e and shifted, the values stay exact doubles.
  const FilterStats before = filter_stats();
  std::uint64_t zeros = 0, checked = 0;
  for (int e : {-60, -3, 0, 20, 200}) {
    for (double radius : {0.0, 0.25}) {
      for (int x0 = 0; x0 < 4; ++x0)
        for (int y0 = 0; y0 < 4; ++y0)
          for (int w = 1; w <= 3; ++w)
            for (int h = 1; h <= 3; ++h) {
              const double k = std::ldexp(1.0, e), sx = 1024.0, sy = -4096.0;
              auto at = [&](int x, int y) { return D{(sx + x) * k, (sy + y) * k, radius * k}; };
              const D c[4] = {at(x0, y0), at(x0 + w, y0), at(x0 + w, y0 + h), at(x0, y0 + h)};
              int perm[4] = {0, 1, 2, 3};
              do {
                const Sign got = power_test_filtered(c[perm[0]], c[perm[1]], c[perm[2]], c[perm[3]]);
                EXPECT_EQ(got, Sign::zero);
                zeros += got == Sign::zero;
                ++checked;
              } while (std::next_permutation(perm, perm + 4));
              // A collinear triple along an edge, and a proper triangle.
              EXPECT_EQ(orient2d_filtered(c[0], c[1], at(x0 + w + 1, y0)), Sign::zero);
              EXPECT_EQ(orient2d_filtered(c[0], c[1], c[2]), Sign::positive);
              expect_power_agrees(c[0], c[1], c[2], at(x0 + 1, y0 + 1));
            }
    }
  }
  EXPECT_EQ(zeros, checked);
  // An exact zero can never be certified by a forward error bound: all went exact.
  const FilterStats after = filter_stats();
  EXPECT_GE(after.power_exact - before.power_exact, checked);
}

/// Integer discs with x^2 + y^2 - r^2 = 65^2: all orthogonal to the circle of radius 65
/// about the origin, hence co-power-circular (weighted and unweighted alike).
std::vector<D> weighted_ring() {
  std::vector<D> out;
  for (int x = -120; x <= 120; ++x)
    for (int y = -120; y <= 120; ++y) {
      const long long r2 = 1LL * x * x + 1LL * y * y - 65 * 65;
      if (r2 < 0) continue;
      const long long r = std::llround(std::sqrt(static_cast<double>(r2)));
      if (r * r == r2) out.push_back({double(x), double(y), double(r)});
    }
  return out;
}

TEST(Predicates, ExactRingsAreCoPowerCircular) {
  const std::vector<D> ring = weighted_ring();
  ASSERT_GT(ring.size(), 40u);
  std::size_t unweighted = std::count_if(ring.begin(), ring.end(), [](const D& d) { return d.r == 0; });
  EXPECT_GE(unweighted, 12u);  // (16,63), (33,56), (39,52), (25,60), (0,65) and their images
  std::mt19937_64 rng(65);
  std::uniform_int_distribution<std::size_t> pick(0, ring.size() - 1);
  for (int e : {-500, -30, 0, 30, 240}) {
    for (double cx : {0.0, 3.0e5, -7.0}) {
      const double k = std::ldexp(1.0, e);
      auto place = [&](const D& d) { return D{(d.x + cx) * k, (d.y - cx) * k, d.r * k}; };
      for (int i = 0; i < 150; ++i) {
        const D p = place(ring[pick(rng)]), q = place(ring[pick(rng)]), r = place(ring[pick(rng)]),
                s = place(ring[pick(rng)]);
        EXPECT_EQ(power_test_filtered(p, q, r, s), Sign::zero);
        EXPECT_EQ(sign_of(reference_power(p, q, r, s)), Sign::zero);
        // One ulp of radius decides the tie, and the filter must see which way.
        D s2 = s;
        s2.r = std::nextafter(s.r, 1e308);
        expect_power_agrees(p, q, r, s2);
        D p2 = p;
        p2.x = std::nextafter(p.x, -1e308);
        expect_power_agrees(p2, q, r, s);
      }
    }
  }
}

TEST(Predicates, CollinearTestMatchesOneDimensionalPower) {
  // p, q, t on an exact integer line. Reference: the power circle of p and q is centred
  // at c = p + lambda (q - p) with lambda = (L + w_p - w_q) / (2L), L = |q - p|^2, and
  // rho^2 = lambda^2 L - w_p; t conflicts iff |c - t|^2 - w_t < rho^2.
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> small(-6, 6), rad(0, 4);
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const int bx = small(rng), by = small(rng), dx = small(rng), dy = small(rng);
    const int ip = small(rng), iq = small(rng), it = small(rng);
    if ((dx == 0 && dy == 0) || ip == iq) continue;
    const D p{double(bx + ip * dx), double(by + ip * dy), double(rad(rng))};
    const D q{double(bx + iq * dx), double(by + iq * dy), double(rad(rng))};
    const D t{double(bx + it * dx), double(by + it * dy), double(rad(rng))};
    const Rational L = Rational((iq - ip) * dx) * ((iq - ip) * dx) + Rational((iq - ip) * dy) * ((iq - ip) * dy);
    const Rational wp = Rational(p.r) * p.r, wq = Rational(q.r) * q.r, wt = Rational(t.r) * t.r;
    const Rational lambda = (L + wp - wq) / (2 * L);
    const Rational rho2 = lambda * lambda * L - wp;
    const Rational cx = Rational(p.x) + lambda * (Rational(q.x) - Rational(p.x));
    const Rational cy = Rational(p.y) + lambda * (Rational(q.y) - Rational(p.y));
    const Rational pow_t = (cx - Rational(t.x)) * (cx - Rational(t.x)) + (cy - Rational(t.y)) * (cy - Rational(t.y)) - wt - rho2;
    EXPECT_EQ(power_test_collinear_filtered(p, q, t), -sign_of(pow_t))
        << p.x << "," << p.y << " " << q.x << "," << q.y << " " << t.x << "," << t.y;
    ++checked;
  }
  EXPECT_GT(checked, 2000);
}

TEST(Predicates, GenericOnEveryNumberType) {
  // Small integers: every type computes these determinants exactly, so all must agree,
  // and the interval type must be certain.
  number::set_mpfr_bits(128);
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> small(-50, 50), rad(0, 10);
  for (int i = 0; i < 300; ++i) {
    D d[4];
    for (D& x : d) x = {double(small(rng)), double(small(rng)), double(rad(rng))};
    const Sign want = sign_of(reference_power(d[0], d[1], d[2], d[3]));
    auto run = [&]<class T>(T) {
      auto cv = [](const D& x) { return Disc<T>{T(x.x), T(x.y), T(x.r)}; };
      return power_test(cv(d[0]), cv(d[1]), cv(d[2]), cv(d[3]));
    };
    EXPECT_EQ(run(double{}), want);
    EXPECT_EQ(run(static_cast<long double>(0)), want);
    EXPECT_EQ(run(number::Float128{}), want);
    EXPECT_EQ(run(number::Mpfr{}), want);
    EXPECT_EQ(run(number::Rational{}), want);
    EXPECT_EQ(run(number::Interval{}), want);
    EXPECT_EQ(orient2d(number::Interval(d[0].x), number::Interval(d[0].y), number::Interval(d[1].x),
                       number::Interval(d[1].y), number::Interval(d[2].x), number::Interval(d[2].y)),
              sign_of(reference_orient(d[0].x, d[0].y, d[1].x, d[1].y, d[2].x, d[2].y)));
  }
  number::set_mpfr_bits(256);
}

TEST(Predicates, OverflowAndUnderflowFallBack) {
  // Relative coordinates whose fourth powers overflow double, and whose products
  // underflow: the filter must refuse (or be right), the exact path decides.
  const double big = 1e300, tiny = 1e-300, sub = 4.9e-324;
  const D cases[][4] = {
      {{big, 0, 0}, {0, big, 0}, {-big, 0, 0}, {0, 0, 0}},
      {{big, 0, 0}, {0, big, 0}, {-big, 0, 0}, {0, -big, 0}},
      {{1.7e308, 0, 0}, {0, 1.7e308, 0}, {-1.7e308, 0, 0}, {0, -1.7e308, 1e308}},
      {{tiny, 0, 0}, {0, tiny, 0}, {-tiny, 0, 0}, {0, 0, 0}},
      {{sub, 0, 0}, {0, sub, 0}, {-sub, 0, 0}, {0, 0, 0}},
      {{sub, 0, 0}, {0, sub, 0}, {-sub, 0, 0}, {0, -sub, 0}},
      {{3 * sub, sub, 0}, {-sub, 2 * sub, sub}, {0, -sub, 0}, {sub, sub, 2 * sub}},
      {{1, 0, 1e308}, {0, 1, -1e308}, {-1, 0, 1e308}, {0, 0, -1e308}},
  };
  for (const auto& c : cases) {
    expect_power_agrees(c[0], c[1], c[2], c[3]);
    expect_orient_agrees(c[0], c[1], c[2]);
    expect_orient_agrees(c[1], c[2], c[3]);
  }
  EXPECT_EQ(power_test_filtered(cases[0][0], cases[0][1], cases[0][2], cases[0][3]), Sign::positive);
  EXPECT_EQ(power_test_filtered(cases[4][0], cases[4][1], cases[4][2], cases[4][3]), Sign::positive);
  EXPECT_EQ(power_test_filtered(cases[5][0], cases[5][1], cases[5][2], cases[5][3]), Sign::zero);
}

}  // namespace
}  // namespace kinetri::geometry
