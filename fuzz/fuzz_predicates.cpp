// Fuzz target: the filtered double predicates (semi-static filter, exact fallback)
// against exact rational evaluation, on arbitrary finite doubles: raw bit patterns
// (subnormals, 1e308), small integers times 2^e (exact ties), cocircular points nudged by
// a few ulps, and values sharing a base (cancellation). Checks: filtered sign == exact
// sign; a decided filter is right and a finite bound bounds the error; the relative 3x3
// power determinant equals an independent 4x4 cofactor expansion; sign symmetries.
#include <array>

#include "fuzz/fuzz_support.hpp"
#include "kinetri/geometry/filtered_predicates.hpp"
#include "verify/exact_roots.hpp"

namespace kinetri::fuzz {
namespace {

using geometry::Disc;
using number::Rational;

Rational exact(double x) { return verify::to_rational(x); }
Disc<Rational> exact(const Disc<double>& d) { return {exact(d.x), exact(d.y), exact(d.r)}; }
int sgn(const Rational& x) { return x > 0 ? 1 : x < 0 ? -1 : 0; }
int sgn(Sign s) { return static_cast<int>(s); }

std::string show(const std::array<Disc<double>, 4>& d) {
  std::string s;
  for (const auto& c : d) s += "(" + hex(c.x) + ", " + hex(c.y) + ", " + hex(c.r) + ") ";
  return s;
}

double pow2(int e) { return std::ldexp(1.0, e); }

/// Four discs decoded from the bytes in one of four families.
std::array<Disc<double>, 4> decode(Bytes& in) {
  std::array<Disc<double>, 4> d{};
  const int mode = in.u8() % 4;
  if (mode == 0) {  // raw bit patterns
    for (auto& c : d) c = {in.finite_double(), in.finite_double(), in.finite_double()};
  } else if (mode == 1) {  // small integers times a common power of two: exact ties
    const int e = in.range(-1074, 1000);
    for (auto& c : d)
      c = {static_cast<std::int8_t>(in.u8()) * pow2(e), static_cast<std::int8_t>(in.u8()) * pow2(e),
           (in.u8() % 16) * pow2(e)};
  } else if (mode == 2) {  // rational points of the circle x^2 + y^2 = 65^2, weighted
    static constexpr int kPts[][2] = {{65, 0}, {63, 16}, {60, 25}, {56, 33}, {52, 39}, {39, 52},
                                      {33, 56}, {25, 60}, {16, 63}, {0, 65}};
    const int e = in.range(-1000, 900);
    // One read per statement: the decoding must not depend on the compiler's evaluation order.
    const int mx = static_cast<std::int8_t>(in.u8());
    const double ox = mx * pow2(e + in.range(0, 60));
    const int my = static_cast<std::int8_t>(in.u8());
    const double oy = my * pow2(e + in.range(0, 60));
    const int w = in.u8() % 4;  // a common radius keeps them co-power-circular
    for (auto& c : d) {
      const auto& p = kPts[in.u8() % 10];
      const int q = in.u8() % 4;
      const double x = (q & 1 ? -p[0] : p[0]) * pow2(e), y = (q & 2 ? -p[1] : p[1]) * pow2(e);
      c = {ox + x, oy + y, w * pow2(e)};
    }
    // Nudge one value of one disc by a few ulps.
    const int which = in.u8() % 12, k = in.range(-3, 3);
    double& v = which % 3 == 0 ? d[which / 3].x : which % 3 == 1 ? d[which / 3].y : d[which / 3].r;
    for (int i = 0; i < std::abs(k); ++i) v = std::nextafter(v, k > 0 ? HUGE_VAL : -HUGE_VAL);
  } else {  // a shared base plus small offsets, or copies of other values
    const double base = in.finite_double();
    const int e = in.range(-1074, 1000);
    std::array<double*, 12> slot{};
    for (int i = 0; i < 4; ++i) slot[3 * i] = &d[i].x, slot[3 * i + 1] = &d[i].y, slot[3 * i + 2] = &d[i].r;
    for (int i = 0; i < 12; ++i) {
      const std::uint8_t b = in.u8();
      if (b < 32 && i > 0) *slot[i] = *slot[b % i];
      else *slot[i] = base + static_cast<std::int8_t>(in.u8()) * pow2(e);
      if (!std::isfinite(*slot[i])) *slot[i] = base;
    }
  }
  return d;
}

Rational det3(const Rational m[3][3]) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

/// The 4x4 determinant with rows (x, y, x^2 + y^2 - r^2, 1), by cofactors along the last
/// column: an evaluation that shares nothing with power_determinant's relative form.
Rational power_det4(const std::array<Disc<Rational>, 4>& e) {
  Rational rows[4][3];
  for (int i = 0; i < 4; ++i) rows[i][0] = e[i].x, rows[i][1] = e[i].y, rows[i][2] = e[i].x * e[i].x + e[i].y * e[i].y - e[i].r * e[i].r;
  Rational det = 0;
  for (int skip = 0; skip < 4; ++skip) {
    Rational m[3][3];
    for (int i = 0, k = 0; i < 4; ++i) {
      if (i == skip) continue;
      for (int j = 0; j < 3; ++j) m[k][j] = rows[i][j];
      ++k;
    }
    // Cofactor of entry (skip, 3): sign (-1)^(skip + 3).
    det += (skip % 2 == 1 ? det3(m) : Rational(-det3(m)));
  }
  return det;
}

void check_orient(const Disc<double>& a, const Disc<double>& b, const Disc<double>& c, const std::string& ctx) {
  const Rational ex = (exact(b.x) - exact(a.x)) * (exact(c.y) - exact(a.y)) -
                      (exact(b.y) - exact(a.y)) * (exact(c.x) - exact(a.x));
  const int want = sgn(ex);
  KINETRI_FUZZ_CHECK(sgn(geometry::orient2d_filtered(a, b, c)) == want, "orient2d_filtered " << ctx);
  KINETRI_FUZZ_CHECK(sgn(geometry::orient2d_exact(a.x, a.y, b.x, b.y, c.x, c.y)) == want, "orient2d_exact " << ctx);
  // The semi-static filter works relative to c: (a - c) x (b - c), the same determinant.
  const geometry::SemiStatic s = geometry::orient2d_semi_static(a.x, a.y, b.x, b.y, c.x, c.y);
  if (s.decided) KINETRI_FUZZ_CHECK((s.value > 0 ? 1 : -1) == want, "orient2d filter decided wrongly " << ctx);
  if (std::isfinite(s.bound)) {
    Rational err = exact(s.value) - ex;
    if (err < 0) err = -err;
    KINETRI_FUZZ_CHECK(err <= exact(s.bound), "orient2d error above its bound " << ctx);
  }
}

}  // namespace

int kinetri_fuzz_predicates(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::array<Disc<double>, 4> d = decode(in);
  const std::string ctx = show(d);
  const std::array<Disc<Rational>, 4> e = {exact(d[0]), exact(d[1]), exact(d[2]), exact(d[3])};

  check_orient(d[0], d[1], d[2], ctx);
  check_orient(d[1], d[0], d[2], ctx);

  const Rational value = geometry::power_determinant(e[0], e[1], e[2], e[3]);
  KINETRI_FUZZ_CHECK(value == power_det4(e), "relative 3x3 != 4x4 cofactor determinant " << ctx);
  const int want = sgn(value);
  KINETRI_FUZZ_CHECK(sgn(geometry::power_test_filtered(d[0], d[1], d[2], d[3])) == want, "power_test_filtered " << ctx);
  KINETRI_FUZZ_CHECK(sgn(geometry::power_test_exact(d[0], d[1], d[2], d[3])) == want, "power_test_exact " << ctx);
  // One transposition (p, q) and one involving s (q, s) negate it.
  KINETRI_FUZZ_CHECK(sgn(geometry::power_test_filtered(d[1], d[0], d[2], d[3])) == -want, "swap p q " << ctx);
  KINETRI_FUZZ_CHECK(sgn(geometry::power_test_filtered(d[0], d[3], d[2], d[1])) == -want, "swap q s " << ctx);
  const geometry::SemiStatic s = geometry::power_test_semi_static(d[0], d[1], d[2], d[3]);
  if (s.decided) KINETRI_FUZZ_CHECK((s.value > 0 ? 1 : -1) == want, "power filter decided wrongly " << ctx);
  if (std::isfinite(s.bound)) {
    Rational err = exact(s.value) - value;
    if (err < 0) err = -err;
    KINETRI_FUZZ_CHECK(err <= exact(s.bound), "power error above its bound " << ctx);
  }

  // The three-disc test, on collinear triples with distinct p and q. Conflict with the
  // segment pq does not depend on the order of p and q.
  const bool distinct = d[0].x != d[1].x || d[0].y != d[1].y;
  if (distinct && geometry::orient2d_exact(d[0].x, d[0].y, d[1].x, d[1].y, d[2].x, d[2].y) == Sign::zero) {
    const int c = sgn(geometry::power_test_collinear(e[0], e[1], e[2]));
    KINETRI_FUZZ_CHECK(sgn(geometry::power_test_collinear_filtered(d[0], d[1], d[2])) == c, "collinear " << ctx);
    KINETRI_FUZZ_CHECK(sgn(geometry::power_test_collinear(e[1], e[0], e[2])) == c, "collinear symmetry " << ctx);
  }
  return 0;
}

}  // namespace kinetri::fuzz

KINETRI_FUZZ_ENTRY(kinetri::fuzz::kinetri_fuzz_predicates)
