// Adversarial doubles for the bit-for-bit tests (a fast kernel against the scalar code it
// replaces, where one bit of difference changes the engine's event sequence): values over
// many orders of magnitude and at the ends of the range, zeros of both signs, subnormals,
// the largest doubles, infinities and NaNs, drawn from a seeded std::mt19937_64; and a
// count of the code paths the inputs took, so that a test shows its inputs reached every
// branch of the code it compares.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace kinetri::test {

/// The values special() draws from: zeros of both signs, the infinities, a NaN, the least
/// subnormal, the least normal of both signs, the largest double of both signs, and the
/// top of the exponent range where 2^-e of a frexp exponent e is subnormal or overflows.
inline constexpr std::array<double, 13> kSpecialDoubles = {0.0,
                                                           -0.0,
                                                           std::numeric_limits<double>::infinity(),
                                                           -std::numeric_limits<double>::infinity(),
                                                           std::numeric_limits<double>::quiet_NaN(),
                                                           std::numeric_limits<double>::denorm_min(),
                                                           std::numeric_limits<double>::min(),
                                                           -std::numeric_limits<double>::min(),
                                                           std::numeric_limits<double>::max(),
                                                           -std::numeric_limits<double>::max(),
                                                           0x1p1022,
                                                           0x1p1023,
                                                           0x1.fffffffffffffp1021};

/// What mixed() draws: the weights (out of their sum) of special(), +0, -0, a value at a
/// moderate scale (binary exponent in [narrow_lo, narrow_hi]) and one at a scale over most
/// of the range ([wide_lo, wide_hi]), of either sign or, with sign = +1 or -1, of that sign
/// (the zeros too; the specials keep theirs). The defaults are the batch tests' mix.
struct Mix {
  int special = 1, zero = 1, negative_zero = 1, narrow = 12, wide = 1;
  int narrow_lo = -40, narrow_hi = 40;
  int wide_lo = -1000, wide_hi = 1000;
  int sign = 0;
};

/// Draws adversarial doubles from a std::mt19937_64 seeded with `seed` (one sequence per
/// seed, the same on every platform: every draw takes its random numbers in a fixed order).
class AdversarialDoubles {
 public:
  explicit AdversarialDoubles(std::uint64_t seed) : rng_(seed) {}

  /// A whole number uniform in [0, n), n > 0.
  int below(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

  /// One of kSpecialDoubles, each equally often.
  double special() {
    return kSpecialDoubles[static_cast<std::size_t>(below(static_cast<int>(kSpecialDoubles.size())))];
  }

  /// m 2^e with m uniform in [0.5, 1) and e uniform in [exp_lo, exp_hi]: positive, binary
  /// exponent e. Exponents beyond the double range give subnormals and zeros (below
  /// -1021) or infinities (above 1024).
  double wide(int exp_lo, int exp_hi) {
    const double m = mantissa_(rng_);
    const int e = std::uniform_int_distribution<int>(exp_lo, exp_hi)(rng_);
    return std::ldexp(m, e);
  }

  /// wide(exp_lo, exp_hi) of either sign, each equally often.
  double signed_wide(int exp_lo, int exp_hi) {
    const bool negative = below(2) == 0;
    const double x = wide(exp_lo, exp_hi);
    return negative ? -x : x;
  }

  /// One value drawn as `mix` says.
  double mixed(const Mix& mix = {}) {
    int k = below(mix.special + mix.zero + mix.negative_zero + mix.narrow + mix.wide);
    if ((k -= mix.special) < 0) return special();
    double x = 0;
    if ((k -= mix.zero) < 0) {
      x = 0.0;
    } else if ((k -= mix.negative_zero) < 0) {
      x = -0.0;
    } else if ((k -= mix.narrow) < 0) {
      x = signed_wide(mix.narrow_lo, mix.narrow_hi);
    } else {
      x = signed_wide(mix.wide_lo, mix.wide_hi);
    }
    return mix.sign > 0 ? std::fabs(x) : mix.sign < 0 ? -std::fabs(x) : x;
  }

  /// The generator itself, for a test's other draws.
  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> mantissa_{0.5, 1.0};
};

/// How often each code path of a compared function was taken: a test counts the path of
/// every input, prints the counts and expects every path it names to have been taken.
class PathCounts {
 public:
  explicit PathCounts(std::vector<std::string> names) : names_(std::move(names)), counts_(names_.size(), 0) {}

  void count(int path) { ++counts_.at(static_cast<std::size_t>(path)); }
  int operator[](int path) const { return counts_.at(static_cast<std::size_t>(path)); }
  int total() const {
    int n = 0;
    for (const int c : counts_) n += c;
    return n;
  }

  /// Prints "title: name count, name count, ...".
  void print(const char* title) const {
    std::printf("%s:", title);
    for (std::size_t p = 0; p < names_.size(); ++p)
      std::printf("%s %s %d", p ? "," : "", names_[p].c_str(), counts_[p]);
    std::printf("\n");
  }

  /// Expects each of the paths [first, last) to have been taken more than `least` times.
  void expect_taken_more_than(int least, int first, int last) const {
    for (int p = first; p < last; ++p)
      EXPECT_GT((*this)[p], least) << "path " << p << " (" << names_.at(static_cast<std::size_t>(p)) << ")";
  }

 private:
  std::vector<std::string> names_;
  std::vector<int> counts_;
};

/// The paths of the bounds below a certificate's first root (polynomial's no_root_before,
/// certified::positive_until): 0 invalid (no bound), 1 no negative term (infinity), 2 the
/// cube root computed, 3 + s: s doublings (s = 0..6).
inline PathCounts no_root_before_paths() {
  return PathCounts({"invalid", "none negative", "cube root", "0 doublings", "1 doubling", "2 doublings",
                     "3 doublings", "4 doublings", "5 doublings", "6 doublings"});
}

/// The path (as no_root_before_paths() numbers them) of a valid bound with negative terms
/// neg[1..4] of c0 (both bounds end alike): 2 when the cube root was computed (`cube`), else
/// 3 + the number of doublings of `bound` while q(2 bound) > c0 / 4, at most six, where
/// q(t) = c0 - t (neg1 + t (neg2 + t (neg3 + t neg4))).
inline int bound_path(double c0, const double neg[5], double bound, bool cube) {
  if (cube) return 2;
  const auto q = [&](double t) { return c0 - t * (neg[1] + t * (neg[2] + t * (neg[3] + t * neg[4]))); };
  int steps = 0;
  while (steps < 6 && q(2 * bound) > c0 / 4) {
    bound *= 2;
    ++steps;
  }
  return 3 + steps;
}

}  // namespace kinetri::test
