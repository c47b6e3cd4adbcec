// Random numbers and the few elementary functions the generators need, written so that a
// scene comes out bit-identical on every IEEE-754 machine and compiler: bits from
// std::mt19937_64 (its output is fixed by the standard), our own uniform and normal
// variates (std::*_distribution is implementation-defined), and log/sin/cos from + - * /
// only (libm results may differ in the last bit). The .cpp turns off FMA contraction.
#pragma once

#include <cstdint>
#include <random>

namespace kinetri::scene {

/// Natural logarithm for finite x > 0 (about 1 ulp), from arithmetic only.
double portable_log(double x);
/// sin and cos of x for |x| <= 1e6 (about 1 ulp near the reduced range), arithmetic only.
double portable_sin(double x);
double portable_cos(double x);

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  std::uint64_t bits() { return g_(); }
  /// Uniform on [0, 1): the top 53 bits scaled, exact.
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1p-53; }
  /// Uniform on (0, 1]: never 0, for logarithms.
  double uniform_pos() { return static_cast<double>((g_() >> 11) + 1) * 0x1p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Uniform integer in [0, n), n > 0, unbiased (rejection on the top of the range).
  std::uint64_t below(std::uint64_t n);
  /// A standard normal pair by Box-Muller (the cached second value is used next).
  double normal();
  /// A uniformly distributed unit vector, by rejection in the unit disc (no trigonometry).
  void unit_vector(double& ux, double& uy);
  /// A uniform point of the disc of radius rho around 0, by rejection.
  void in_disc(double rho, double& dx, double& dy);

 private:
  std::mt19937_64 g_;
  bool has_spare_ = false;
  double spare_ = 0;
};

/// SplitMix64 finaliser: derives independent seeds from (seed, index).
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t index);

}  // namespace kinetri::scene
