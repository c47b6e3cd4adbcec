// Exact geometric checks on doubles for scene validation and generators: containment in
// a box and disc-disc overlap, decided as comparisons of real numbers (a double filter
// with a proven margin, GMP rationals when the filter cannot decide). Touching is allowed.
#pragma once

#include <cstdint>
#include <vector>

#include "kinetri/scene/scene.hpp"

namespace kinetri::scene {

/// x0 <= x - r and x + r <= x1 and y0 <= y - r and y + r <= y1, exactly.
bool inside_rect(double x, double y, double r, double x0, double y0, double x1, double y1);

/// (ra + rb)^2 > (xa - xb)^2 + (ya - yb)^2, exactly: the open discs intersect.
bool discs_overlap(double xa, double ya, double ra, double xb, double yb, double rb);

/// Whether disc a overlaps the image of disc b shifted by (sx, sy), exactly (rationals:
/// xb + sx may round in double).
bool discs_overlap_shifted(double xa, double ya, double ra, double xb, double yb, double rb, double sx, double sy);

/// Counts how often the exact fallback ran (this thread), for tests.
std::uint64_t exact_check_fallbacks();

/// A uniform grid over a rectangle; each disc is entered in every cell its bounding box
/// touches, so a query only has to look at the cells of its own bounding box. The cell
/// count stays below about 4 n + 64 whatever the sizes and aspect ratio.
class DiscGrid {
 public:
  DiscGrid(double width, double height, double typical_radius, std::size_t expected_count);
  void insert(std::uint32_t id, double x, double y, double r);
  /// Calls f(id) once per stored disc whose cell range meets the box around (x, y, r).
  template <class F>
  void for_each_near(double x, double y, double r, F&& f) {
    ++stamp_;
    const auto [i0, i1, j0, j1] = range(x, y, r);
    for (std::int64_t j = j0; j <= j1; ++j)
      for (std::int64_t i = i0; i <= i1; ++i)
        for (std::uint32_t id : cells_[static_cast<std::size_t>(j * nx_ + i)]) {
          if (id >= seen_.size()) seen_.resize(id + 1, 0);
          if (seen_[id] == stamp_) continue;
          seen_[id] = stamp_;
          f(id);
        }
  }

 private:
  struct Range { std::int64_t i0, i1, j0, j1; };
  Range range(double x, double y, double r) const;
  double cell_ = 1;
  std::int64_t nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::uint32_t>> cells_;
  std::vector<std::uint64_t> seen_;
  std::uint64_t stamp_ = 0;
};

}  // namespace kinetri::scene
