// Kept bit-reproducible: contraction of a*b+c into an FMA would change results between
// machines that have FMA and those that do not.
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

#include "kinetri/scene/portable_random.hpp"

#include <cmath>

namespace kinetri::scene {

double portable_log(double x) {
  // x = m 2^e with m in [sqrt(1/2), sqrt(2)); log m = 2 atanh(z), z = (m-1)/(m+1), |z| < 0.172.
  int e = 0;
  double m = std::frexp(x, &e);  // exact: m in [0.5, 1)
  if (m < 0.70710678118654752440) {
    m *= 2;
    --e;
  }
  const double z = (m - 1) / (m + 1), z2 = z * z;
  // atanh series: z (1 + z2/3 + z2^2/5 + ...); z2 < 0.0295, 14 terms reach 1e-21.
  double s = 0;
  for (int k = 27; k >= 1; k -= 2) s = s * z2 + 1.0 / k;
  const double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
  return (e * ln2_hi + 2 * z * s) + e * ln2_lo;
}

namespace {
// Taylor series on |x| <= pi/4 (16 or so terms: far below one ulp).
double sin_kernel(double x) {
  const double x2 = x * x;
  double s = 0, term = x;
  for (int k = 1; k <= 25; k += 2) {
    s += term;
    term = -term * x2 / ((k + 1) * (k + 2));
  }
  return s;
}
double cos_kernel(double x) {
  const double x2 = x * x;
  double s = 0, term = 1;
  for (int k = 0; k <= 24; k += 2) {
    s += term;
    term = -term * x2 / ((k + 1) * (k + 2));
  }
  return s;
}
// x = q pi/2 + y, |y| <= pi/4, with pi/2 split in three parts (Cody-Waite).
double reduce(double x, long long& q) {
  const double two_over_pi = 0.63661977236758134308;
  const double p1 = 1.57079632673412561417e+00, p2 = 6.07710050630396597660e-11,
               p3 = 2.02226624879595063154e-21;
  const double fq = std::nearbyint(x * two_over_pi);
  q = static_cast<long long>(fq);
  return ((x - fq * p1) - fq * p2) - fq * p3;
}
}  // namespace

double portable_sin(double x) {
  long long q = 0;
  const double y = reduce(x, q);
  switch (((q % 4) + 4) % 4) {
    case 0: return sin_kernel(y);
    case 1: return cos_kernel(y);
    case 2: return -sin_kernel(y);
    default: return -cos_kernel(y);
  }
}

double portable_cos(double x) {
  long long q = 0;
  const double y = reduce(x, q);
  switch (((q % 4) + 4) % 4) {
    case 0: return cos_kernel(y);
    case 1: return -sin_kernel(y);
    case 2: return -cos_kernel(y);
    default: return sin_kernel(y);
  }
}

std::uint64_t Rng::below(std::uint64_t n) {
  // Reject the incomplete top block so that every residue is equally likely.
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  for (;;) {
    const std::uint64_t b = g_();
    if (b < limit) return b % n;
  }
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double u1 = uniform_pos(), u2 = uniform();
  const double rho = std::sqrt(-2 * portable_log(u1));  // sqrt is correctly rounded (IEEE)
  const double angle = 6.28318530717958647692 * u2;
  spare_ = rho * portable_sin(angle);
  has_spare_ = true;
  return rho * portable_cos(angle);
}

void Rng::unit_vector(double& ux, double& uy) {
  for (;;) {
    const double a = 2 * uniform() - 1, b = 2 * uniform() - 1, s = a * a + b * b;
    if (s > 0x1p-20 && s <= 1) {
      const double n = std::sqrt(s);
      ux = a / n;
      uy = b / n;
      return;
    }
  }
}

void Rng::in_disc(double rho, double& dx, double& dy) {
  for (;;) {
    const double a = 2 * uniform() - 1, b = 2 * uniform() - 1;
    if (a * a + b * b <= 1) {
      dx = rho * a;
      dy = rho * b;
      return;
    }
  }
}

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace kinetri::scene
