// Fuzz target: the double first-root solver (polynomial::first_failure) and
// collision_time against the exact oracle (verify/exact_roots), with the acceptance
// criteria of tests/polynomial/roots_prop.cpp, unchanged: separated roots within 1e-10 s;
// on arbitrary polynomials "fails now" decided exactly, every reported failure preceded
// by an exact one, and every missed failure too shallow for double (within the Horner
// error bound at 15 sample points); collision decisions agree unless within their
// rounding bounds, times within the formula's error bound. Polynomials come from small
// integer factors, arbitrary doubles, the certificate builders on decoded disc motions
// (some passing through an exact degeneracy), and prescribed separated roots.
#include <optional>
#include <vector>

#include "fuzz/fuzz_support.hpp"
#include "kinetri/polynomial/certificates.hpp"
#include "kinetri/polynomial/roots.hpp"
#include "verify/exact_roots.hpp"

namespace kinetri::fuzz {
namespace {

using number::Rational;
using polynomial::Polynomial;

constexpr double kU = 0x1p-53;

std::string show(const Polynomial<double>& p) {
  std::string s = "{";
  for (int i = 0; i <= p.degree(); ++i) s += (i ? ", " : "") + hex(p[i]);
  return s + "}";
}

Rational pow2(int e) {
  Rational r = 1;
  const Rational two = e >= 0 ? Rational(2) : Rational(1, 2);
  for (int i = 0; i < std::abs(e); ++i) r *= two;
  return r;
}

/// sum |c_i| |x|^i, exactly.
Rational abs_sum(const Polynomial<Rational>& p, const Rational& x) {
  Rational s = 0, ax = x < 0 ? Rational(-x) : x;
  for (int i = p.degree(); i >= 0; --i) s = s * ax + (p[i] < 0 ? Rational(-p[i]) : p[i]);
  return s;
}

/// RootsProp.DoubleOnArbitraryIntegerPolynomials' criteria, from t = 0, no horizon.
void check_arbitrary(const Polynomial<double>& p) {
  if (p.is_zero()) return;
  // Within the solver's documented domain only: a coefficient more than double's
  // exponent range below the largest may be flushed to 0 by the normalization.
  int emin = 100000, emax = -100000;
  for (int i = 0; i <= p.degree(); ++i)
    if (p[i] != 0) {
      const int e = std::ilogb(p[i]);
      emin = std::min(emin, e), emax = std::max(emax, e);
    }
  if (emax - emin > 900) return;
  const Polynomial<Rational> pe = verify::to_rational(p);
  const auto got = polynomial::first_failure(p);
  const auto want = verify::exact_first_failure(pe, Rational(0), std::nullopt);
  const std::string ctx = show(p);
  KINETRI_FUZZ_CHECK((got && *got == 0.0) == (want && compare(*want, 0.0) == 0), "fails-now decision " << ctx);
  if (got) {
    KINETRI_FUZZ_CHECK(want.has_value(), "double reports a failure at " << hex(*got) << ", exact none: " << ctx);
    KINETRI_FUZZ_CHECK(want->approx() <= *got + 1e-4 * std::max(1.0, *got),
                       "double failure " << hex(*got) << " before the exact one " << want->approx() << ": " << ctx);
  }
  if (want && (!got || *got > want->approx() + 1e-4 * std::max(1.0, want->approx()))) {
    const auto roots = verify::exact_real_roots(pe);
    std::optional<Rational> end;
    bool after = false;
    for (const auto& [r, m] : roots) {
      if (after && m % 2 == 1) {
        end = r.approximate(80).first;
        break;
      }
      if (compare(r, want->approximate(80).first) >= 0 && compare(r, want->approximate(80).second) <= 0) after = true;
    }
    KINETRI_FUZZ_CHECK(end.has_value(), "exact failure at " << want->approx() << " missed, negative forever: " << ctx);
    const Rational start = want->approximate(80).second;
    for (int k = 1; k < 16; ++k) {
      const Rational x = start + (*end - start) * Rational(k, 16);
      const Rational bound = Rational(16 * 4 + 2) * Rational(kU) * 4 * abs_sum(pe, x);
      KINETRI_FUZZ_CHECK(-pe(x) <= bound, "double missed a visible failure at " << want->approx()
                                              << " (got " << (got ? hex(*got) : std::string("none")) << "): " << ctx);
    }
  }
}

/// RootsProp.DoubleSeparatedRootsWithin1em10, driven by bytes.
void check_separated(Bytes& in) {
  const int se = in.range(-30, 30);
  const Rational scale = pow2(se);
  const int degree = in.range(1, 4);
  const bool pair = degree >= 2 && (in.u8() & 1);
  std::vector<int> grid;
  for (int i = 0; i < degree - (pair ? 2 : 0); ++i) {
    const int k = in.range(0, 1000);
    bool ok = true;
    for (int g : grid) ok = ok && std::abs(g - k) >= 50;
    if (ok) grid.push_back(k);
  }
  const int mantissa = in.range(0, (1 << 20) - 1) + (1 << 20);
  Rational lead = Rational(mantissa, 1 << 20) * pow2(in.range(-900, 900));
  if (in.u8() & 1) lead = -lead;
  Polynomial<Rational> exact = Polynomial<Rational>::constant(lead);
  for (int k : grid) exact = exact * Polynomial<Rational>::linear(-Rational(k, 1000) * scale, Rational(1));
  if (pair) {
    const Rational re = Rational(in.range(0, 1000), 1000) * scale;
    const Rational im = Rational(in.range(50, 1000), 1000) * scale;
    exact = exact * Polynomial<Rational>{re * re + im * im, -2 * re, 1};
  }
  const auto away = [&](int k) { return Rational(2 * k + 1, 2000) * scale; };
  Rational t_now = 0;
  if (in.u8() & 1) {
    t_now = away(in.range(0, 999));
    for (int g : grid)
      if (boost::multiprecision::abs(Rational(Rational(g, 1000) * scale - t_now)) <= scale / 400) return;  // RC_PRE
  }
  std::optional<Rational> horizon;
  if (in.u8() & 1) {
    horizon = away(in.range(0, 1099));
    if (*horizon <= t_now) horizon.reset();
  }
  Polynomial<double> p;
  for (int i = 0; i <= exact.degree(); ++i) p.set(i, exact[i].convert_to<double>());
  if (p.degree() != exact.degree()) return;  // RC_PRE
  const Polynomial<Rational> pe = verify::to_rational(p);
  const double tn = t_now.convert_to<double>();
  const std::optional<double> hz = horizon ? std::optional<double>(horizon->convert_to<double>()) : std::nullopt;
  const auto got = polynomial::first_failure(p, tn, hz);
  const auto want = verify::exact_first_failure(
      pe, verify::to_rational(tn), hz ? std::optional<Rational>(verify::to_rational(*hz)) : std::nullopt);
  const std::string ctx = show(p) + " t_now " + hex(tn) + " horizon " + (hz ? hex(*hz) : std::string("none"));
  KINETRI_FUZZ_CHECK(got.has_value() == want.has_value(), "separated roots: existence differs: " << ctx);
  if (!got) return;
  const auto [lo, hi] = want->approximate(400);
  Rational diff = verify::to_rational(*got) - (lo + hi) / 2;
  if (diff < 0) diff = -diff;
  KINETRI_FUZZ_CHECK(Rational(diff / scale).convert_to<double>() <= 1e-10,
                     "separated roots: " << hex(*got) << " vs exact " << want->approx() << ": " << ctx);
}

/// RootsProp.CollisionTimeAgainstExact, at a scale chosen by the bytes.
void check_collision(Bytes& in) {
  const double sp = std::ldexp(1.0, in.range(-60, 60)), sv = std::ldexp(1.0, in.range(-60, 60));
  // One read per statement: the decoding must not depend on the compiler's evaluation order.
  const auto coord = [&](double s) {
    const int high = in.range(-(1 << 15), (1 << 15) - 1);
    return double(high * 32 + (in.u8() & 31)) / (1 << 20) * s;
  };
  const double dx = coord(sp), dy = coord(sp), dvx = coord(sv), dvy = coord(sv);
  const int sigma_high = in.range(1, (1 << 15) - 1);
  const double sigma = double(sigma_high * 16 + (in.u8() & 15)) / (1 << 20) * sp;
  const auto got = polynomial::collision_time(dx, dy, dvx, dvy, sigma);
  const auto want = verify::exact_collision_time(Rational(dx), Rational(dy), Rational(dvx), Rational(dvy), Rational(sigma));
  const double b = dx * dvx + dy * dvy, a = dvx * dvx + dvy * dvy;
  const double c = dx * dx + dy * dy - sigma * sigma, disc = b * b - a * c;
  const double c_err = 4 * kU * (dx * dx + dy * dy + sigma * sigma);
  const double disc_err = 4 * kU * (b * b + a * std::abs(c)) + a * c_err;
  const bool clear = std::abs(c) > c_err && std::abs(disc) > disc_err &&
                     std::abs(b) > 4 * kU * (std::abs(dx * dvx) + std::abs(dy * dvy));
  const std::string ctx = hex(dx) + " " + hex(dy) + " " + hex(dvx) + " " + hex(dvy) + " sigma " + hex(sigma);
  if (clear) KINETRI_FUZZ_CHECK(got.has_value() == want.has_value(), "collision existence: " << ctx);
  if (!got || !want) return;
  if (*got == 0.0) {
    KINETRI_FUZZ_CHECK(!clear || compare(*want, 0.0) == 0, "collision now: " << ctx);
    return;
  }
  if (!clear) return;
  const double sq = std::sqrt(disc), q = -b + sq;
  const double rel = (c_err / c) + 8 * kU + (disc_err / disc) * (sq / q);
  const double t = want->approx();
  KINETRI_FUZZ_CHECK(std::abs(*got - t) <= 2 * rel * t, "collision time " << hex(*got) << " vs " << t << ": " << ctx);
}

/// Four moving discs; with `degenerate`, they pass through positions on one circle (equal
/// radii) at t = 1, so the power certificate has an exact root there.
std::array<polynomial::MovingDisc<double>, 4> moving_discs(Bytes& in) {
  std::array<polynomial::MovingDisc<double>, 4> d{};
  const double s = std::ldexp(1.0, in.range(-40, 40)), sv = std::ldexp(s, in.range(-8, 8));
  const bool degenerate = in.u8() & 1;
  static constexpr int kPts[][2] = {{5, 0}, {4, 3}, {3, 4}, {0, 5}, {-3, 4}, {-4, 3}, {-5, 0}, {-4, -3}, {0, -5}, {3, -4}};
  const double r = (in.u8() % 4) * s / 8;
  for (auto& m : d) {
    m.vx = static_cast<std::int8_t>(in.u8()) * sv / 64;
    m.vy = static_cast<std::int8_t>(in.u8()) * sv / 64;
    if (degenerate) {
      const auto& p = kPts[in.u8() % 10];
      m.x = p[0] * s - m.vx, m.y = p[1] * s - m.vy, m.r = r;
    } else {
      m.x = static_cast<std::int16_t>(in.u16()) * s / 4096;
      m.y = static_cast<std::int16_t>(in.u16()) * s / 4096;
      m.r = in.u8() * s / 256;
    }
  }
  return d;
}

}  // namespace

int kinetri_fuzz_roots(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  switch (in.u8() % 6) {
    case 0: {  // products of small integer factors: multiple roots, touches, clusters
      Polynomial<double> p{1.0};
      const int degree = in.range(0, 4);
      for (int i = 0; i < degree; ++i) {
        const Polynomial<double> f{double(in.range(-4, 4)), double(in.range(-3, 3))};
        if (p.degree() + f.degree() <= 4) p = p * f;
      }
      if (in.u8() & 1) p = p + Polynomial<double>{double(in.range(-2, 2))};
      check_arbitrary(p);
      break;
    }
    case 1: {  // arbitrary finite coefficients
      Polynomial<double> p;
      const int degree = in.range(0, 4);
      for (int i = 0; i <= degree; ++i) p.set(i, in.finite_double());
      check_arbitrary(p);
      break;
    }
    case 2: {  // the certificate builders on decoded motions
      const auto d = moving_discs(in);
      check_arbitrary(polynomial::power_polynomial(d[0], d[1], d[2], d[3]));
      check_arbitrary(-polynomial::power_polynomial(d[0], d[1], d[2], d[3]));
      check_arbitrary(polynomial::orient_polynomial(d[0], d[1], d[2]));
      check_arbitrary(polynomial::contact_polynomial(d[0], d[1]));
      break;
    }
    case 3: check_separated(in); break;
    case 4: check_collision(in); break;
    default: {  // arbitrary coefficients of one scale, small mantissas: near-ties
      Polynomial<double> p;
      const int e = in.range(-500, 500);
      for (int i = 0; i <= 4; ++i) {
        const int m = static_cast<std::int8_t>(in.u8());
        p.set(i, std::ldexp(m, e + in.range(-4, 4)));
      }
      check_arbitrary(p);
      break;
    }
  }
  return 0;
}

}  // namespace kinetri::fuzz

KINETRI_FUZZ_ENTRY(kinetri::fuzz::kinetri_fuzz_roots)
