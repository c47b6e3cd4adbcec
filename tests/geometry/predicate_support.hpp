// Test support for the predicates: independent exact references (plain 3x3 and 4x4
// determinants by cofactors, no translation to a base point, so they share no code with
// predicates.hpp) and random disc generators at chosen scales.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <random>

#include "kinetri/geometry/filtered_predicates.hpp"
#include "kinetri/geometry/predicates.hpp"

namespace kinetri::geometry::test_support {

using number::Rational;
using D = Disc<double>;

inline Rational det3(const Rational& a, const Rational& b, const Rational& c,  //
                     const Rational& d, const Rational& e, const Rational& f,  //
                     const Rational& g, const Rational& h, const Rational& i) {
  return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
}

/// det [[ax, ay, 1], [bx, by, 1], [cx, cy, 1]], exactly.
inline Rational reference_orient(double ax, double ay, double bx, double by, double cx, double cy) {
  const Rational one(1);
  return det3(Rational(ax), Rational(ay), one, Rational(bx), Rational(by), one, Rational(cx),
              Rational(cy), one);
}

/// det of the 4x4 matrix with rows (x, y, x^2 + y^2 - r^2, 1), by cofactors along the
/// column of ones, exactly.
inline Rational reference_power(const D& p, const D& q, const D& r, const D& s) {
  struct Row { Rational x, y, z; };
  auto row = [](const D& d) {
    const Rational x(d.x), y(d.y), rr(d.r);
    return Row{x, y, x * x + y * y - rr * rr};
  };
  const std::array<Row, 4> m{row(p), row(q), row(r), row(s)};
  auto minor = [&](int skip) {
    std::array<const Row*, 3> k{};
    for (int i = 0, j = 0; i < 4; ++i)
      if (i != skip) k[j++] = &m[i];
    return det3(k[0]->x, k[0]->y, k[0]->z, k[1]->x, k[1]->y, k[1]->z, k[2]->x, k[2]->y, k[2]->z);
  };
  // Cofactor signs (-1)^(i+3) for the fourth column, rows i = 0..3.
  return -minor(0) + minor(1) - minor(2) + minor(3);
}

inline Sign sign_of(const Rational& x) { return number::sign_of(x); }

/// The power filter and each of its two stages (chat^2, then alpha * beta * chat): every
/// one of them must satisfy its own bound, so the tests check all three.
inline std::array<SemiStatic, 3> power_filters(const D& p, const D& q, const D& r, const D& s) {
  return {power_test_semi_static(p, q, r, s), power_test_semi_static_chat2(p, q, r, s),
          power_test_semi_static_abc(p, q, r, s)};
}

/// Uniform coordinate in [-scale, scale].
inline double uniform(std::mt19937_64& rng, double scale) {
  return std::uniform_real_distribution<double>(-scale, scale)(rng);
}

/// A random disc: centre in [-scale, scale]^2, radius in [0, 0.05 scale]. A scale <= 0
/// means mixed: each of x, y, r picks its own scale among 1e-6 .. 1e6.
inline D random_disc(std::mt19937_64& rng, double scale) {
  auto pick = [&]() {
    if (scale > 0) return scale;
    static constexpr double kScales[] = {1e-6, 1e-3, 1.0, 1e3, 1e6};
    return kScales[std::uniform_int_distribution<int>(0, 4)(rng)];
  };
  const double x = uniform(rng, pick()), y = uniform(rng, pick());
  const double r = std::fabs(uniform(rng, 0.05 * pick()));
  return {x, y, r};
}

}  // namespace kinetri::geometry::test_support
