// Disc sets for the triangulation tests: random non-overlapping polydisperse discs (with
// exactly touching pairs from scaled 3-4-5 triples, exact in double), integer grids
// (cocircular quads), rings of cocircular discs, and overlapping sets with redundancy.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "kinetri/geometry/predicates.hpp"
#include "kinetri/number/types.hpp"
#include "kinetri/triangulation/regular_triangulation.hpp"

namespace kinetri::test {

using Disc = geometry::Disc<double>;

/// Strict overlap, decided exactly near contact so exact touches are kept.
inline bool overlaps(const Disc& a, const Disc& b) {
  const double dx = a.x - b.x, dy = a.y - b.y, s = a.r + b.r;
  const double d2 = dx * dx + dy * dy, s2 = s * s;
  if (std::fabs(d2 - s2) > 1e-9 * s2) return d2 < s2;
  using number::Rational;
  const Rational rx = Rational(a.x) - Rational(b.x), ry = Rational(a.y) - Rational(b.y);
  const Rational rs = Rational(a.r) + Rational(b.r);
  return rx * rx + ry * ry < rs * rs;
}

/// n non-overlapping discs, radii log-uniform over [rmin, ratio * rmin], big ones first;
/// a share `touch` of them is placed exactly touching an earlier disc.
inline std::vector<Disc> random_nonoverlapping(std::size_t n, double ratio, double touch,
                                               std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> radii(n);
  const double rmin = 1.0 / 1024;  // dyadic
  for (auto& r : radii) r = std::ldexp(std::round(std::ldexp(rmin * std::pow(ratio, u(rng)), 30)), -30);
  std::sort(radii.rbegin(), radii.rend());
  double area = 0;
  for (double r : radii) area += 3.2 * r * r;
  const double side = std::sqrt(area * 3) + 4 * radii[0];
  std::vector<Disc> out;
  std::vector<std::size_t> sizes;
  for (std::size_t i = 0; i < n; ++i) {
    for (int attempt = 0; attempt < 400; ++attempt) {
      Disc d{0, 0, radii[i]};
      if (!out.empty() && u(rng) < touch) {
        // Touching partner: offset (3s, 4s) * signs with 5s = r1 + r2, both dyadic, so the
        // distance equals the sum of radii exactly. Adjust r2 to make 5s dyadic.
        const Disc& a = out[rng() % out.size()];
        const int k = static_cast<int>(std::floor(std::log2((a.r + d.r) / 5))) ;
        const double s = std::ldexp(1.0, k);
        d.r = 5 * s - a.r;
        if (d.r <= 0) continue;
        const double ox = 3 * s, oy = 4 * s;
        const int m = static_cast<int>(rng() % 8);
        const double dx = (m & 4) ? oy : ox, dy = (m & 4) ? ox : oy;
        d.x = a.x + ((m & 1) ? -dx : dx);
        d.y = a.y + ((m & 2) ? -dy : dy);
      } else {
        d.x = std::ldexp(std::round(std::ldexp(u(rng) * side, 30)), -30);
        d.y = std::ldexp(std::round(std::ldexp(u(rng) * side, 30)), -30);
      }
      bool free = true;
      for (const Disc& o : out)
        if (overlaps(d, o)) { free = false; break; }
      if (free) { out.push_back(d); break; }
    }
  }
  return out;
}

/// nx * ny discs of radius r on the integer grid: every unit square is cocircular.
inline std::vector<Disc> grid(int nx, int ny, double r) {
  std::vector<Disc> out;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) out.push_back({double(i), double(j), r});
  return out;
}

/// The 12 (or, for scale 25, 20) integer points on a circle of radius 5 (25), equal
/// radii, optionally a centre disc: every four of them are co-power-circular.
inline std::vector<Disc> ring(double scale, double r, bool centre, double cx = 0, double cy = 0) {
  std::vector<std::pair<int, int>> base = scale == 25
      ? std::vector<std::pair<int, int>>{{25, 0}, {24, 7}, {20, 15}, {15, 20}, {7, 24}}
      : std::vector<std::pair<int, int>>{{5, 0}, {4, 3}, {3, 4}};
  std::vector<Disc> out;
  for (auto [a, b] : base) {
    out.push_back({cx + a, cy + b, r});
    out.push_back({cx - b, cy + a, r});
    out.push_back({cx - a, cy - b, r});
    out.push_back({cx + b, cy - a, r});
  }
  if (centre) out.push_back({cx, cy, r});
  return out;
}

/// Overlapping discs with random weights: many are redundant. With `small_ints` the
/// centres and radii are small integers, so ties (zero power tests, equal centres,
/// equal weighted points) are frequent.
inline std::vector<Disc> random_weighted(std::size_t n, bool small_ints, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Disc> out(n);
  for (auto& d : out) {
    if (small_ints) {
      d = {double(rng() % 8), double(rng() % 8), double(rng() % 4)};
    } else {
      d = {u(rng), u(rng), 0.1 * u(rng)};
    }
  }
  return out;
}

/// Finite edges (i < j), sorted.
inline std::vector<std::pair<std::uint32_t, std::uint32_t>> edges_of(const triangulation::Tds& tds) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> e;
  tds.for_each_edge([&](triangulation::HalfEdge h) {
    auto a = tds.origin(h), b = tds.target(h);
    if (a == triangulation::kInfinite || b == triangulation::kInfinite) return;
    e.emplace_back(std::min(a, b), std::max(a, b));
  });
  std::sort(e.begin(), e.end());
  return e;
}

/// Pairs of discs that touch exactly (distance == r1 + r2 in rational arithmetic).
inline std::vector<std::pair<std::uint32_t, std::uint32_t>> touching_pairs(const std::vector<Disc>& d) {
  using number::Rational;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i = 0; i < d.size(); ++i)
    for (std::uint32_t j = i + 1; j < d.size(); ++j) {
      const double dx = d[i].x - d[j].x, dy = d[i].y - d[j].y, s = d[i].r + d[j].r;
      if (std::fabs(dx * dx + dy * dy - s * s) > 1e-9 * s * s) continue;  // cheap prefilter
      const Rational rx = Rational(d[i].x) - Rational(d[j].x), ry = Rational(d[i].y) - Rational(d[j].y);
      const Rational rs = Rational(d[i].r) + Rational(d[j].r);
      if (rx * rx + ry * ry == rs * rs) out.emplace_back(i, j);
    }
  return out;
}

}  // namespace kinetri::test
