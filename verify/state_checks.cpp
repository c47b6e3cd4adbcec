#include "verify/state_checks.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "kinetri/kinetic/exact_geometry.hpp"
#include "verify/cgal_oracle.hpp"
#include "verify/wall_roots_certified.hpp"

namespace kinetri::verify {

using triangulation::HalfEdge;
using triangulation::kInfinite;

namespace {
std::uint64_t key(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}
}  // namespace

OracleComparison compare_with_cgal(const triangulation::Tds& tds, const std::vector<RationalDisc>& discs) {
  OracleComparison out;
  const OracleTriangulation cgal = cgal_regular_triangulation(std::span<const RationalDisc>(discs));
  out.hidden = cgal.hidden;
  std::unordered_set<std::uint64_t> theirs;
  theirs.reserve(cgal.edges.size() * 2);
  for (const auto& [a, b] : cgal.edges) theirs.insert(key(a, b));
  const kinetic::ExactGeometry geometry(discs);
  tds.for_each_edge([&](HalfEdge h) {
    const auto u = tds.origin(h), w = tds.target(h);
    if (u == kInfinite || w == kInfinite) return;
    if (theirs.count(key(u, w))) return;
    const auto a = tds.apex(h), b = tds.apex(tds.twin(h));
    if (a != kInfinite && b != kInfinite && geometry.power(u, w, a, b) == Sign::zero) {
      ++out.degenerate_differences;
      return;
    }
    out.mismatched.emplace_back(std::min(u, w), std::max(u, w));
  });
  return out;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> exact_overlaps(const std::vector<RationalDisc>& d,
                                                                    double width, double height,
                                                                    const bool static_wall[4]) {
  using R = number::Rational;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  const std::size_t n = d.size();
  std::vector<double> x(n), y(n), r(n);
  double r_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = d[i].x.convert_to<double>();
    y[i] = d[i].y.convert_to<double>();
    r[i] = d[i].r.convert_to<double>();
    r_max = std::max(r_max, r[i]);
  }
  std::vector<std::uint32_t> order(n);
  for (std::uint32_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return x[a] < x[b]; });
  // Candidates by doubles with a relative margin far above their rounding, decided exactly.
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t i = order[s];
    for (std::size_t t = s + 1; t < n; ++t) {
      const std::uint32_t j = order[t];
      if (x[j] - x[i] > (r[i] + r_max) * (1 + 1e-9) + 1e-300) break;
      const double dx = x[i] - x[j], dy = y[i] - y[j], sigma = (r[i] + r[j]) * (1 + 1e-9);
      if (dx * dx + dy * dy > sigma * sigma * (1 + 1e-9)) continue;
      const R ex = d[i].x - d[j].x, ey = d[i].y - d[j].y, es = d[i].r + d[j].r;
      if (ex * ex + ey * ey < es * es) out.emplace_back(std::min(i, j), std::max(i, j));
    }
  }
  const R w(width), h(height);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (static_wall[0] && d[i].x - d[i].r < 0) out.emplace_back(i, kWall + 0);
    if (static_wall[1] && d[i].x + d[i].r > w) out.emplace_back(i, kWall + 1);
    if (static_wall[2] && d[i].y - d[i].r < 0) out.emplace_back(i, kWall + 2);
    if (static_wall[3] && d[i].y + d[i].r > h) out.emplace_back(i, kWall + 3);
  }
  return out;
}

number::Rational moving_wall_overlap_tolerance(const MovingWallMotion& w, const number::Rational& size,
                                               const number::Rational& t, const number::Rational& u) {
  using R = number::Rational;
  const R theta = boost::multiprecision::abs(R(w.omega * t + w.phase));
  return 64 * u * (4 * size + w.amplitude * (16 + 2 * theta));
}

MovingWallOverlaps moving_wall_overlaps(const std::vector<RationalDisc>& d, const number::Rational& t,
                                        const number::Rational& width, const number::Rational& height,
                                        const MovingWallMotion walls[4], const number::Rational& u,
                                        unsigned bits) {
  using R = number::Rational;
  MovingWallOverlaps out;
  for (std::uint32_t k = 0; k < 4; ++k) {
    const MovingWallMotion& w = walls[k];
    if (!w.moving) continue;
    // One enclosure of the wall's displacement for every disc; +displacement closes the
    // left and bottom gaps and opens the right and top ones.
    const auto [off_lo, off_hi] = certified_wall_offset(w.amplitude, w.omega, w.phase, t, bits);
    const R tol = moving_wall_overlap_tolerance(w, k < 2 ? width : height, t, u);
    const R reach = boost::multiprecision::abs(w.amplitude) + tol;
    for (std::uint32_t i = 0; i < d.size(); ++i) {
      const R c0 = k == 0 ? R(d[i].x - d[i].r)
                   : k == 1 ? R(width - d[i].r - d[i].x)
                   : k == 2 ? R(d[i].y - d[i].r)
                            : R(height - d[i].r - d[i].y);
      ++out.checked;
      if (c0 > reach) continue;  // beyond the wall's reach (|displacement| <= A): exactly clear
      const R lo = k % 2 == 0 ? R(c0 - off_hi) : R(c0 + off_lo);
      const R hi = k % 2 == 0 ? R(c0 - off_lo) : R(c0 + off_hi);
      if (hi < 0) out.max_depth = std::max(out.max_depth, R(-hi).convert_to<double>());
      if (hi < -tol)
        out.overlaps.emplace_back(i, kWall + k);
      else if (!(lo > -tol))
        out.undecided.emplace_back(i, kWall + k);
    }
  }
  return out;
}

}  // namespace kinetri::verify
