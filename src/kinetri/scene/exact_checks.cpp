// The error-free transformations below assume each + and * is rounded on its own: no
// FMA contraction (it would also void the filter's error bound).
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

#include "kinetri/scene/exact_checks.hpp"

#include <algorithm>
#include <cmath>

#include "kinetri/number/types.hpp"

namespace kinetri::scene {
namespace {

thread_local std::uint64_t fallbacks = 0;
using number::Rational;

// a + b <= c exactly. Rounding is monotone and c is a double, so fl(a + b) < c implies
// a + b < c and fl(a + b) > c implies a + b > c; only fl(a + b) == c needs exact help.
bool sum_le(double a, double b, double c) {
  const double s = a + b;
  if (s != c) return s < c;
  ++fallbacks;
  return Rational(a) + Rational(b) <= Rational(c);
}

// a <= b - c exactly (b - c may round).
bool le_diff(double a, double b, double c) { return sum_le(a, c, b); }

}  // namespace

bool inside_rect(double x, double y, double r, double x0, double y0, double x1, double y1) {
  return le_diff(x0, x, r) && sum_le(x, r, x1) && le_diff(y0, y, r) && sum_le(y, r, y1);
}

bool discs_overlap_shifted(double xa, double ya, double ra, double xb, double yb, double rb, double sx,
                           double sy) {
  const Rational dx = Rational(xa) - Rational(xb) - Rational(sx), dy = Rational(ya) - Rational(yb) - Rational(sy);
  const Rational s = Rational(ra) + Rational(rb);
  return s * s > dx * dx + dy * dy;
}

bool discs_overlap(double xa, double ya, double ra, double xb, double yb, double rb) {
  const double dx = xa - xb, dy = ya - yb, s = ra + rb;
  const double lhs = s * s, rhs = dx * dx + dy * dy;
  // Each side carries at most 3 roundings (relative error <= 3u(1+u)^3 < 4u, u = 2^-53);
  // the difference of the rounded sides then has the true sign when it exceeds
  // 4u (lhs + rhs) plus one rounding of the subtraction. 16u is a safe margin. Tiny
  // values (possible underflow) and non-finite intermediates go to the exact path.
  const double diff = lhs - rhs;
  const double margin = 16 * 0x1p-53 * (lhs + rhs);
  if (std::isfinite(diff) && std::isfinite(margin) && lhs + rhs > 0x1p-900) {
    if (diff > margin) return true;
    if (-diff > margin) return false;
  }
  // Exact ties (touching discs on binary coordinates, common in generated scenes) often
  // have every operation exact; error-free transformations prove that cheaply.
  if (std::isfinite(lhs) && std::isfinite(rhs)) {
    auto exact_sum = [](double a, double b, double r) {  // Knuth's TwoSum error is zero
      const double bb = r - a;
      return (a - (r - bb)) + (b - bb) == 0;
    };
    const double dx2 = dx * dx, dy2 = dy * dy;
    if (exact_sum(xa, -xb, dx) && exact_sum(ya, -yb, dy) && exact_sum(ra, rb, s) &&
        std::fma(dx, dx, -dx2) == 0 && std::fma(dy, dy, -dy2) == 0 && std::fma(s, s, -lhs) == 0 &&
        exact_sum(dx2, dy2, rhs) && lhs + rhs > 0x1p-900)
      return lhs > rhs;  // both sides exact, so the comparison is too
  }
  ++fallbacks;
  const Rational ex = Rational(xa) - Rational(xb), ey = Rational(ya) - Rational(yb);
  const Rational es = Rational(ra) + Rational(rb);
  return es * es > ex * ex + ey * ey;
}

std::uint64_t exact_check_fallbacks() { return fallbacks; }

DiscGrid::DiscGrid(double width, double height, double typical_radius, std::size_t expected_count) {
  const double area = width * height;
  const double limit = 4.0 * static_cast<double>(expected_count) + 64.0;
  cell_ = std::max(2 * typical_radius, std::sqrt(area / limit));
  if (!(cell_ > 0) || !std::isfinite(cell_)) cell_ = std::max(width, height);
  for (;;) {
    const double fx = std::max(1.0, std::ceil(width / cell_));
    const double fy = std::max(1.0, std::ceil(height / cell_));
    if (fx * fy <= limit) {
      nx_ = static_cast<std::int64_t>(fx);
      ny_ = static_cast<std::int64_t>(fy);
      break;
    }
    cell_ *= 1.5;  // a thin box: one side has a single row of cells, widen them
  }
  cells_.resize(static_cast<std::size_t>(nx_ * ny_));
}

DiscGrid::Range DiscGrid::range(double x, double y, double r) const {
  auto clampi = [](double v, std::int64_t n) {
    if (!(v > 0)) return std::int64_t{0};
    if (v >= static_cast<double>(n - 1)) return n - 1;
    return static_cast<std::int64_t>(v);
  };
  return {clampi((x - r) / cell_, nx_), clampi((x + r) / cell_, nx_),
          clampi((y - r) / cell_, ny_), clampi((y + r) / cell_, ny_)};
}

void DiscGrid::insert(std::uint32_t id, double x, double y, double r) {
  const auto [i0, i1, j0, j1] = range(x, y, r);
  for (std::int64_t j = j0; j <= j1; ++j)
    for (std::int64_t i = i0; i <= i1; ++i) cells_[static_cast<std::size_t>(j * nx_ + i)].push_back(id);
}

}  // namespace kinetri::scene
