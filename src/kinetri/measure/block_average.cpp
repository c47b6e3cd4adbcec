#include "kinetri/measure/block_average.hpp"

#include <cassert>
#include <cmath>
#include <vector>

namespace kinetri::measure {

BlockEstimate block_mean(std::span<const double> block_means) {
  BlockEstimate out;
  out.blocks = block_means.size();
  if (block_means.empty()) return out;
  double sum = 0;
  for (double v : block_means) sum += v;
  out.mean = sum / static_cast<double>(block_means.size());
  if (block_means.size() < 2) return out;
  // Two passes: the deviations from the mean, not sum(v^2) - n mean^2, which cancels
  // catastrophically when the spread is small against the mean (Z ~ 4 +- 0.01).
  double ss = 0;
  for (double v : block_means) ss += (v - out.mean) * (v - out.mean);
  const double b = static_cast<double>(block_means.size());
  out.error = std::sqrt(ss / (b - 1) / b);
  return out;
}

BlockEstimate block_average(std::span<const double> samples, std::size_t blocks) {
  assert(blocks >= 1);
  const std::size_t per = samples.size() / blocks;
  if (per == 0) return {};
  std::vector<double> means(blocks, 0.0);
  for (std::size_t b = 0; b < blocks; ++b) {
    double s = 0;
    for (std::size_t k = 0; k < per; ++k) s += samples[b * per + k];
    means[b] = s / static_cast<double>(per);
  }
  return block_mean(means);
}

}  // namespace kinetri::measure
