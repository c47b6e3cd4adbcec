// Spatial sorting for incremental insertion: ids ordered along a Hilbert curve over the
// bounding box of the approximate coordinates, so that each point is located by a short
// walk from the previous one. Only the order depends on rounding, never a decision.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "kinetri/triangulation/tds.hpp"

namespace kinetri::triangulation {

/// Index of cell (x, y) on the Hilbert curve filling a 2^bits x 2^bits grid.
inline std::uint64_t hilbert_index(std::uint32_t x, std::uint32_t y, int bits) {
  std::uint64_t d = 0;
  for (std::uint32_t s = std::uint32_t{1} << (bits - 1); s > 0; s >>= 1) {
    const std::uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += std::uint64_t{s} * s * ((3 * rx) ^ ry);
    if (ry == 0) {  // rotate the quadrant so the curve stays continuous
      if (rx == 1) {
        x = s - 1 - (x & (s - 1)) + (x & ~(s - 1));
        y = s - 1 - (y & (s - 1)) + (y & ~(s - 1));
      }
      std::swap(x, y);
    }
  }
  return d;
}

/// All ids 0 .. g.size()-1 in Hilbert order of (g.x(v), g.y(v)); ties keep id order.
template <class Geometry>
std::vector<VertexId> spatial_sort_hilbert(const Geometry& g) {
  const std::size_t n = g.size();
  std::vector<VertexId> out(n);
  if (n == 0) return out;
  double x0 = g.x(0), x1 = x0, y0 = g.y(0), y1 = y0;
  for (VertexId v = 1; v < n; ++v) {
    x0 = std::min(x0, g.x(v)); x1 = std::max(x1, g.x(v));
    y0 = std::min(y0, g.y(v)); y1 = std::max(y1, g.y(v));
  }
  constexpr int kBits = 20;
  const double cells = double(1u << kBits) - 1.0;
  const double span = std::max(x1 - x0, y1 - y0);
  const double scale = span > 0 && std::isfinite(span) ? cells / span : 0.0;
  std::vector<std::pair<std::uint64_t, VertexId>> keys(n);
  for (VertexId v = 0; v < n; ++v) {
    const auto cx = static_cast<std::uint32_t>(std::clamp((g.x(v) - x0) * scale, 0.0, cells));
    const auto cy = static_cast<std::uint32_t>(std::clamp((g.y(v) - y0) * scale, 0.0, cells));
    keys[v] = {hilbert_index(cx, cy, kBits), v};
  }
  std::sort(keys.begin(), keys.end());
  for (std::size_t i = 0; i < n; ++i) out[i] = keys[i].second;
  return out;
}

}  // namespace kinetri::triangulation
