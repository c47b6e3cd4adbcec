// Block averaging: the mean of a time series and the standard error of that mean when
// successive samples are correlated (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461,
// 1989). The series is cut into B consecutive blocks of equal length; when a block is
// much longer than the correlation time the block means are nearly independent, and
// the standard error of the mean is the sample standard deviation of the block means
// over sqrt(B). docs/pressure.md says how the run measurements use it.
#pragma once

#include <cstddef>
#include <limits>
#include <span>

namespace kinetri::measure {

struct BlockEstimate {
  double mean = std::numeric_limits<double>::quiet_NaN();
  /// Standard error of `mean`: s / sqrt(B), s the sample standard deviation (divisor
  /// B - 1) of the block means. NaN with fewer than two blocks.
  double error = std::numeric_limits<double>::quiet_NaN();
  std::size_t blocks = 0;
};

/// The mean of `block_means` (equal-weight blocks) and its standard error.
BlockEstimate block_mean(std::span<const double> block_means);

/// Cuts `samples` into `blocks` consecutive blocks of floor(n / blocks) samples (the
/// remainder at the end is dropped, so every block has the same weight) and estimates
/// the mean from the block means. blocks must be >= 1; fewer samples than blocks give
/// an estimate with no blocks.
BlockEstimate block_average(std::span<const double> samples, std::size_t blocks);

}  // namespace kinetri::measure
