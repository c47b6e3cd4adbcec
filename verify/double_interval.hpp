// Rigorous interval arithmetic in double, for the first pass of the moving-wall search
// (verify/wall_roots_certified.cpp). No rounding-mode changes: every operation is computed
// rounded to nearest (IEEE 754: + - * / sqrt within half an ulp of the exact result, also
// for subnormals and for results that underflow to 0) and each end then moved one ulp
// outward, so the result encloses the exact one. sin and cos are not taken from libm (not
// correctly rounded, and glibc documents measured, not proven, error bounds): they are
// Taylor polynomials evaluated in this same arithmetic after an interval reduction by
// pi / 2, plus the Lagrange remainder as an interval, so their enclosures are proved by
// construction. A NaN end (an inf - inf or 0 * inf after an overflow) becomes the whole
// line: a sign is then undecided, never wrong.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <gmp.h>

namespace kinetri::verify::dint {

/// The next double above x (x finite or -inf; +inf stays), and below.
inline double up(double x) {
  if (!(x < std::numeric_limits<double>::infinity())) return x;  // +inf or NaN
  if (x == 0) return std::numeric_limits<double>::denorm_min();
  const auto b = std::bit_cast<std::uint64_t>(x);
  return std::bit_cast<double>(x > 0 ? b + 1 : b - 1);
}
inline double down(double x) { return -up(-x); }

struct DI {
  double lo = 0, hi = 0;
};

inline DI entire() {
  return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
}
/// [down(lo), up(hi)], the whole line when an end is NaN.
inline DI out(double lo, double hi) {
  if (!(lo <= hi)) return entire();
  return {down(lo), up(hi)};
}
inline DI point(double x) { return {x, x}; }
inline DI hull(double a, double b) { return {a, b}; }
inline DI join(const DI& a, const DI& b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }
inline int sign(const DI& x) { return x.lo > 0 ? 1 : x.hi < 0 ? -1 : 0; }
inline double mid(const DI& x) { return 0.5 * x.lo + 0.5 * x.hi; }

inline DI operator+(const DI& a, const DI& b) { return out(a.lo + b.lo, a.hi + b.hi); }
inline DI operator-(const DI& a, const DI& b) { return out(a.lo - b.hi, a.hi - b.lo); }
inline DI operator-(const DI& a) { return {-a.hi, -a.lo}; }
inline DI operator*(const DI& a, const DI& b) {
  if (a.lo >= 0 && b.lo >= 0) return out(a.lo * b.lo, a.hi * b.hi);
  const double p1 = a.lo * b.lo, p2 = a.lo * b.hi, p3 = a.hi * b.lo, p4 = a.hi * b.hi;
  if (std::isnan(p1) || std::isnan(p2) || std::isnan(p3) || std::isnan(p4)) return entire();
  return out(std::min(std::min(p1, p2), std::min(p3, p4)), std::max(std::max(p1, p2), std::max(p3, p4)));
}
/// a / b; the whole line when b may be 0.
inline DI operator/(const DI& a, const DI& b) {
  if (!(b.lo > 0 || b.hi < 0)) return entire();
  const double p1 = a.lo / b.lo, p2 = a.lo / b.hi, p3 = a.hi / b.lo, p4 = a.hi / b.hi;
  if (std::isnan(p1) || std::isnan(p2) || std::isnan(p3) || std::isnan(p4)) return entire();
  return out(std::min(std::min(p1, p2), std::min(p3, p4)), std::max(std::max(p1, p2), std::max(p3, p4)));
}
inline DI sqr(const DI& a) {
  if (a.lo >= 0) return out(a.lo * a.lo, a.hi * a.hi);
  if (a.hi <= 0) return out(a.hi * a.hi, a.lo * a.lo);
  const double m = std::max(-a.lo, a.hi);
  return {0, up(m * m)};
}
/// sqrt of the nonnegative part (the callers' arguments are sums of squares).
inline DI sqrt(const DI& a) {
  const double lo = a.lo > 0 ? std::sqrt(a.lo) : 0;
  const double l = down(lo);
  return {l < 0 ? 0 : l, up(std::sqrt(std::max(a.hi, 0.0)))};
}
/// a intersected with b; empty (lo > hi) is the caller's to test.
inline DI intersect(const DI& a, const DI& b) { return {std::max(a.lo, b.lo), std::min(a.hi, b.hi)}; }
inline bool empty(const DI& a) { return a.lo > a.hi; }

/// An enclosure of the rational q: GMP's mpq_get_d truncates toward 0 (within an ulp), so
/// one ulp either side encloses q.
inline DI enclose(const mpq_t q) {
  const double d = mpq_get_d(q);
  return {down(d), up(d)};
}

/// pi lies in [kPiLo, up(kPiLo)]: the double nearest pi is below it (3.14159265358979311...
/// against 3.14159265358979323...); a test checks this against MPFR.
inline constexpr double kPiLo = 3.141592653589793;
inline DI pi() { return {kPiLo, up(kPiLo)}; }

struct SinCos {
  DI sn, cs;
};

namespace detail {
/// Taylor coefficients (-1)^j / (2j+1)! and (-1)^j / (2j)!, j = 0 .. 10, as enclosures
/// (n! is exact in double for n <= 22).
struct Coefficients {
  DI s[11], c[12];
  Coefficients() {
    double f = 1;  // n!
    for (int n = 0; n <= 22; ++n) {
      if (n > 0) f *= n;
      const DI v = DI{1, 1} / DI{f, f};
      const DI sv = (n / 2) % 2 ? -v : v;
      if (n % 2) s[n / 2] = sv;
      else c[n / 2] = sv;
    }
  }
};
inline const Coefficients& coefficients() {
  static const Coefficients k;
  return k;
}
}  // namespace detail

/// sin and cos of a narrow interval x (an enclosure of one point, or a few ulps wide):
/// k = round(x / (pi / 2)), r = x - k [pi / 2] in intervals, |r| <= 1 checked, then
/// sin r = sum_{j <= 10} (-1)^j r^(2j+1) / (2j+1)! + [-4e-23, 4e-23] and cos r =
/// sum_{j <= 11} (-1)^j r^(2j) / (2j)! + [-2e-24, 2e-24]: the Lagrange remainders of the
/// Taylor polynomials of degree 22 and 23 (the next terms' coefficients are 0) are at most
/// |r|^23 / 23! < 3.9e-23 and |r|^24 / 24! < 1.7e-24 for |r| <= 1. The quadrant k mod 4
/// maps them to sin x and cos x. Beyond |x| = 2^30 (or a wide x) the answer is [-1, 1] for both:
/// enclosures, only useless ones.
inline SinCos sin_cos(const DI& x) {
  const DI whole{-1, 1};
  const double m = mid(x);
  if (!(std::fabs(m) < 1073741824.0) || x.hi - x.lo > 0.25) return {whole, whole};
  const double k = std::nearbyint(m * (2 / kPiLo));
  const DI half_pi{kPiLo / 2, up(kPiLo) / 2};  // exact halvings
  const DI r = x - DI{k, k} * half_pi;
  if (r.lo < -1 || r.hi > 1) return {whole, whole};
  const DI z = sqr(r);
  const detail::Coefficients& co = detail::coefficients();
  DI ps = co.s[10], pc = co.c[11];
  for (int j = 9; j >= 0; --j) ps = ps * z + co.s[j];
  for (int j = 10; j >= 0; --j) pc = pc * z + co.c[j];
  DI sr = ps * r + DI{-4e-23, 4e-23};
  DI cr = pc + DI{-2e-24, 2e-24};
  sr = intersect(sr, whole);
  cr = intersect(cr, whole);
  const long q = static_cast<long>(std::fmod(k, 4.0) + 4) % 4;
  switch (q) {
    case 0: return {sr, cr};
    case 1: return {cr, -sr};
    case 2: return {-sr, -cr};
    default: return {-cr, sr};
  }
}

}  // namespace kinetri::verify::dint
