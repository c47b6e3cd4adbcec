// Certified root decisions in double arithmetic (certified_roots.hpp; proofs in
// docs/certified.md, section "The filter").
#include "kinetri/polynomial/certified_roots.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>
#include <optional>

#include "kinetri/polynomial/roots.hpp"

namespace kinetri::polynomial::certified {

namespace {

constexpr double u = kUnit;
constexpr int kDepthOn = 10;   // de Casteljau halvings allowed for positivity on [a, b]
constexpr int kDepthFrom = 10; // and on [a, infinity)

double binomial(int n, int k) {
  static constexpr double table[5][5] = {{1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};
  return table[n][k];
}

bool certain_positive(double v, double e) { return v > e + kTiny; }
bool certain_negative(double v, double e) { return -v > e + kTiny; }

/// Bernstein coefficients b (with error bounds e) of a polynomial of degree <= n on a
/// piece of s in [0, 1].
struct Bernstein {
  double b[5], e[5];
  int n;
};

/// (1 - s)^n q(X s / (1 - s)) = sum_k q_k X^k s^k (1 - s)^(n - k): Bernstein coefficients
/// q_k X^k / C(n, k) on s in [0, 1], which maps to t in [0, infinity), s = 1/2 to t = X.
Bernstein moebius(const Ball& q, double X) {
  Bernstein m;
  m.n = q.n;
  double xk = 1;
  for (int k = 0; k <= q.n; ++k) {
    const double binom = binomial(q.n, k);
    m.b[k] = q.c[k] * xk / binom;
    // xk carries k - 1 roundings, the product and the quotient two more: (k + 2) u.
    m.e[k] = kUp * (q.e[k] * xk / binom + (k + 2) * u * std::fabs(m.b[k]));
    xk *= X;
  }
  return m;
}

/// de Casteljau at s = 1/2: the Bernstein coefficients of both halves. Halving is exact
/// (underflow aside, covered by kTiny); each sum rounds once.
void halve(const Bernstein& m, Bernstein& left, Bernstein& right) {
  const int n = m.n;
  double t[5], e[5];
  for (int j = 0; j <= n; ++j) {
    t[j] = m.b[j];
    e[j] = m.e[j];
  }
  left.n = right.n = n;
  left.b[0] = t[0];
  left.e[0] = e[0];
  right.b[n] = t[n];
  right.e[n] = e[n];
  for (int r = 1; r <= n; ++r) {
    for (int j = 0; j + r <= n; ++j) {
      t[j] = (t[j] + t[j + 1]) * 0.5;
      e[j] = kUp * ((e[j] + e[j + 1]) * 0.5 + u * std::fabs(t[j]));
    }
    left.b[r] = t[0];
    left.e[r] = e[0];
    right.b[n - r] = t[n - r];
    right.e[n - r] = e[n - r];
  }
}

/// All Bernstein coefficients certainly positive on the piece, or on each half, to `depth`.
bool positive(const Bernstein& m, int depth) {
  bool all = true;
  for (int j = 0; j <= m.n && all; ++j) all = certain_positive(m.b[j], m.e[j]);
  if (all) return true;
  // An end coefficient is the value there: certainly negative means not positive at all.
  if (certain_negative(m.b[0], m.e[0]) || certain_negative(m.b[m.n], m.e[m.n]) || depth == 0) return false;
  Bernstein left, right;
  halve(m, left, right);
  return positive(left, depth - 1) && positive(right, depth - 1);
}

/// sign_at(p, lo) == before && sign_at(p, hi) == -before, with lo and hi evaluated side by
/// side in two lanes: per lane the operations of evaluate and sign_at, so the answer is
/// theirs (tests/certified/bit_identity_test.cpp compares the two).
bool signs_at(const Ball& p, double lo, double hi, Sign before) {
  typedef double Lanes2 __attribute__((vector_size(16)));
  typedef long long Mask2 __attribute__((vector_size(16)));
  const Mask2 mask = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  const auto abs2 = [&](Lanes2 v) { return reinterpret_cast<Lanes2>(reinterpret_cast<Mask2>(v) & mask); };
  const int n = p.n;
  const Lanes2 x = {lo, hi}, ax = abs2(x);
  Lanes2 v = {p.c[n], p.c[n]}, s = {p.e[n], p.e[n]};
  double a0 = std::fabs(p.c[n]);
  Lanes2 a = {a0, a0};
  for (int i = n - 1; i >= 0; --i) {
    v = v * x + p.c[i];
    a = a * ax + std::fabs(p.c[i]);
    s = s * ax + p.e[i];
  }
  const Lanes2 err = kUp * (s + (2 * n + 1) * u * a) + kTiny;
  const auto sign = [](double value, double bound) {
    if (std::fabs(value) > bound) return value > 0 ? Sign::positive : Sign::negative;
    return Sign::zero;
  };
  return sign(v[0], err[0]) == before && sign(v[1], err[1]) == -before;
}

Polynomial<double> as_polynomial(const Ball& p) {
  return Polynomial<double>{p.c[0], p.c[1], p.c[2], p.c[3], p.c[4]};
}

}  // namespace

Value evaluate(const Ball& p, double x) {
  const int n = p.n;
  double v = p.c[n], a = std::fabs(p.c[n]), s = p.e[n];
  const double ax = std::fabs(x);
  for (int i = n - 1; i >= 0; --i) {
    v = v * x + p.c[i];
    a = a * ax + std::fabs(p.c[i]);
    s = s * ax + p.e[i];
  }
  // Horner's rounding: gamma_2n times the same sum on absolute values (Higham 5.1).
  return {v, kUp * (s + (2 * n + 1) * u * a) + kTiny};
}

Sign sign_at(const Ball& p, double x) {
  const Value val = evaluate(p, x);
  if (std::fabs(val.v) > val.err) return val.v > 0 ? Sign::positive : Sign::negative;
  return Sign::zero;
}

Ball normalized(const Ball& p) {
  Ball q = p;
  while (q.n > 0 && q.c[q.n] == 0 && q.e[q.n] == 0) --q.n;
  double m = 0;
  for (int k = 0; k <= q.n; ++k) m = std::max(m, std::max(std::fabs(q.c[k]), q.e[k]));
  if (!(m > 0) || !std::isfinite(m)) return q;
  // 2^-ex with m = f 2^ex, 0.5 <= f < 1, built from its bits (m is normal: ex in
  // [-1021, 1024], so 2^-ex is a normal double). ex = ilogb(m) + 1 read from the biased
  // exponent E (no libm call): E - 1022 for a normal m; E = 0 (subnormal m) is ex < -1021.
  const int biased = static_cast<int>((std::bit_cast<std::uint64_t>(m) >> 52) & 0x7ff);
  if (biased == 0) return q;
  const int ex = biased - 1022;
  if (ex < -1021 || ex > 1022) return q;
  const double factor = std::bit_cast<double>(static_cast<std::uint64_t>(1023 - ex) << 52);
  for (int k = 0; k <= q.n; ++k) {
    const double c = q.c[k] * factor, e = q.e[k] * factor;
    // Exact but for underflow; a coefficient or bound that underflowed keeps kTiny of room.
    const bool tiny = (q.c[k] != 0 && std::fabs(c) < 0x1p-1000) || (q.e[k] != 0 && e < kTiny);
    q.c[k] = c;
    q.e[k] = tiny ? std::max(e, kTiny) : e;
  }
  return q;
}

Ball negated(const Ball& p) {
  Ball q = p;
  for (int k = 0; k <= q.n; ++k) q.c[k] = -q.c[k];
  return q;
}

Ball derivative(const Ball& p) {
  Ball d;
  d.n = std::max(p.n - 1, 0);
  for (int k = 0; k < p.n; ++k) {
    d.c[k] = (k + 1) * p.c[k + 1];  // exact for the factors 1, 2, 4; 3 rounds once
    d.e[k] = kUp * ((k + 1) * p.e[k + 1] + u * std::fabs(d.c[k]));
  }
  return d;
}

Ball shift(const Ball& p, double a) {
  // Repeated synthetic division (Taylor shift). Every path from an input coefficient to
  // an output passes at most n (n + 1) roundings, so the rounding error of d_k is at most
  // gamma_{n(n+1)} times the same shift of |c| by |a|; the input errors shift with |a|.
  Ball q = p;
  const int n = p.n;
  double absc[5], err[5];
  for (int k = 0; k <= n; ++k) {
    absc[k] = std::fabs(p.c[k]);
    err[k] = p.e[k];
  }
  const double aa = std::fabs(a);
  for (int i = 0; i < n; ++i)
    for (int j = n - 1; j >= i; --j) {
      q.c[j] += a * q.c[j + 1];
      absc[j] += aa * absc[j + 1];
      err[j] += aa * err[j + 1];
    }
  for (int k = 0; k <= n; ++k) q.e[k] = kUp * (err[k] + (n * (n + 1) + 1) * u * absc[k]);
  return q;
}

namespace {

/// positive_on for q = p(a + t), already shifted (p itself when a == 0: no copy of it).
bool positive_on_shifted(const Ball& q, double a, double b) {
  // [a, a + X] with X >= b - a despite rounding: s in [0, 1/2].
  const double X = (b - a) * (1 + 0x1p-50);
  if (!(X > 0) || !std::isfinite(X)) return false;
  if (q.n == 0) return certain_positive(q.c[0], q.e[0]);
  Bernstein left, right;
  halve(moebius(q, X), left, right);
  return positive(left, kDepthOn);
}

/// positive_from for q = normalized(p(a + t)). first_failure and
/// failure_after_turning_valid pass their normalized ball (or its negation) for a = 0
/// without normalizing it again: normalized is idempotent, bit for bit (its scale of an
/// already scaled ball is 1, exact, and every bound it raised to kTiny stays raised;
/// CertifiedBitIdentity.NormalizedIsIdempotent checks it).
bool positive_from_normalized(const Ball& q) {
  const int n = q.n;
  if (!certain_positive(q.c[0], q.e[0])) return false;
  if (n == 0) return true;
  if (!certain_positive(q.c[n], q.e[n])) return false;  // needed at infinity (s = 1)
  // s = 1/2 maps to X: the subdivision resolves t ~ X 2^-depth .. X 2^depth. Scales to try,
  // as powers of two: the largest roots' (Fujiwara: max (|q_k| / q_n)^(1 / (n - k))), and
  // the geometric middle of the ratios |q_k / q_(k+1)| of consecutive nonzero
  // coefficients (where a negative coefficient competes with its neighbours).
  int fujiwara = std::numeric_limits<int>::min();
  // ilogb_of is std::ilogb bit for bit (CertifiedBitIdentity.IlogbAndPowersOfTwoAreLibms).
  for (int k = 0; k < n; ++k)
    if (q.c[k] != 0) fujiwara = std::max(fujiwara, (ilogb_of(q.c[k]) - ilogb_of(q.c[n])) / (n - k) + 1);
  int lo = std::numeric_limits<int>::max(), hi = std::numeric_limits<int>::min();
  for (int k = 1; k < n; ++k)
    if (q.c[k] != 0 && q.c[k + 1] != 0) {
      const int r = ilogb_of(q.c[k]) - ilogb_of(q.c[k + 1]);
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
  const int middle = lo <= hi ? (lo + hi) / 2 : fujiwara;
  if (positive(moebius(q, power_of_two(std::clamp(fujiwara, -300, 300))), kDepthFrom)) return true;
  if (middle == fujiwara) return false;
  return positive(moebius(q, power_of_two(std::clamp(middle, -300, 300))), kDepthFrom);
}

}  // namespace

bool positive_on(const Ball& p, double a, double b) {
  if (!(a >= 0 && a < b && std::isfinite(b))) return false;
  return a == 0 ? positive_on_shifted(p, a, b) : positive_on_shifted(shift(p, a), a, b);
}

bool positive_from(const Ball& p, double a) {
  if (!(a >= 0) || !std::isfinite(a)) return false;
  return positive_from_normalized(a == 0 ? normalized(p) : normalized(shift(p, a)));
}

bool enclose_crossing(const Ball& p, double r, Sign before, double& lo, double& hi) {
  if (!(r > 0) || !std::isfinite(r)) return false;
  const Value val = evaluate(p, r);
  // Slope at r (plain Horner): the uncertain region is about err / |p'(r)| wide.
  double slope = p.n * p.c[p.n];
  for (int i = p.n - 1; i >= 1; --i) slope = slope * r + i * p.c[i];
  double delta = r * 0x1p-50;
  if (std::isfinite(slope) && slope != 0) delta = std::max(delta, 2 * val.err / std::fabs(slope));
  if (!std::isfinite(delta)) return false;
  for (int attempt = 0; attempt < 4; ++attempt, delta *= 16) {
    lo = r - delta;
    hi = r + delta;
    if (signs_at(p, lo, hi, before)) return true;
  }
  return false;
}

double positive_until(const Ball& p) {
  // kinetic::no_root_before's bound on q(t) = c0 - sum neg_k t^k <= the exact polynomial
  // for t >= 0: c0 - e0 rounded down, every coefficient that may be negative at its most
  // negative, rounded up in magnitude. Its margins (each term below c0 / (4m), then
  // q > c0 / 4 while doubling) are far above the few roundings of q.
  const double c0 = (p.c[0] - p.e[0]) * (1 - 0x1p-52);
  if (!(c0 > kTiny) || !std::isfinite(c0)) return 0;
  double neg[5] = {0, 0, 0, 0, 0};
  int m = 0;
  for (int k = 1; k <= p.n; ++k) {
    const double v = p.e[k] - p.c[k];
    if (!(v <= 0)) {  // a NaN coefficient or bound counts as unbounded below (then 0)
      neg[k] = v * (1 + 0x1p-51);
      if (!std::isfinite(neg[k])) return 0;
      ++m;
    }
  }
  if (m == 0) return std::numeric_limits<double>::infinity();
  const auto q = [&](double t) { return c0 - t * (neg[1] + t * (neg[2] + t * (neg[3] + t * neg[4]))); };
  double bound = std::numeric_limits<double>::infinity();
  const double quarter = c0 / (4.0 * m);
  if (neg[1] > 0) bound = std::min(bound, quarter / neg[1]);
  if (neg[2] > 0) bound = std::min(bound, std::sqrt(quarter / neg[2]));
  if (neg[4] > 0) bound = std::min(bound, std::sqrt(std::sqrt(quarter / neg[4])));
  if (neg[3] > 0) {
    // The cube root (a libm call, the dearest step here) last, and skipped when it cannot
    // be the least: with b = bound, cube = fl(b b b) >= b^3 (1 - u)^2 when it is normal, so
    // x > 1.0001 cube means cbrt(x) > b 1.0001^(1/3) (1 - u) > b (1 + 3e-5), and libm's
    // cbrt (within a few ulps) is then above b: the minimum is the same double either way
    // (the same bound as before, bit for bit; CertifiedFilter.PositiveUntilSkipsOnlyLargerCubeRoots
    // compares both). A subnormal or zero cube (b < 2^-340) is no such bound: computed then.
    const double x = quarter / neg[3];
    const double cube = bound * bound * bound;
    if (!(cube >= 0x1p-1000 && x > 1.0001 * cube)) bound = std::min(bound, std::cbrt(x));
  }
  bound *= 1 - 0x1p-40;
  for (int step = 0; step < 6 && q(2 * bound) > c0 / 4; ++step) bound *= 2;
  return std::isfinite(bound) ? bound : 0;
}

namespace {

/// A point at or after b1 (where p > 0, p increasing on [a1, b1]) moved out of the rounding
/// noise around the turn (p there well above its error bound), if p stays increasing that
/// far: what follows proves positivity from there on, which the noise would defeat.
double out_of_noise(const Ball& p, double a1, double b1) {
  double far = b1;
  // Each step's value at far is the previous step's at far * 16 (the same double): kept,
  // not evaluated again. next is positive exactly when sign_at(p, far * 16) says so.
  Value v = evaluate(p, far);
  for (int grow = 0; grow < 12; ++grow) {
    if (v.v > 4096 * v.err) break;
    const Value next = evaluate(p, far * 16);
    if (!(std::fabs(next.v) > next.err && next.v > 0)) break;
    far *= 16;
    v = next;
  }
  if (far > b1 && (p.n <= 2 || positive_on(derivative(p), a1, far))) return far;
  return b1;
}

/// b1 > 0 with p(b1) > 0 and p increasing on [0, b1], given p(0) < 0 (known): exactly one
/// turn to positive in (0, b1), out of the noise (out_of_noise). 0 when not shown.
double turn_near_zero(const Ball& p, double r1) {
  const Value v0 = evaluate(p, 0.0);
  const double slope = p.c[1];
  double delta = std::max(r1, 0.0) + (slope > 0 ? 2 * v0.err / slope : 0.0);
  if (!(delta > 0)) delta = 0x1p-1000;
  bool found = false;
  for (int attempt = 0; attempt < 6 && !found; ++attempt) {
    if (!std::isfinite(delta)) return 0;
    found = sign_at(p, delta) == Sign::positive;
    if (!found) delta *= 16;
  }
  if (!found) return 0;
  // Degree <= 2: p(0) < 0 < p(b1) leaves room for one root only.
  if (p.n > 2 && !positive_on(derivative(p), 0, delta)) return 0;
  return out_of_noise(p, 0, delta);
}

/// No root of p in [a, lo], given p(lo) > 0 > p(hi) certain (a < lo < hi): positive on
/// [a, lo] directly, or else on [a, m] with p decreasing on [m, hi] for some m < lo (near
/// lo the value is within the transform's rounding, so the direct proof fails there).
bool no_root_before_crossing(const Ball& p, double a, double lo, double hi) {
  if (positive_on(p, a, lo)) return true;
  const Ball slope = negated(derivative(p));
  for (const double f : {0x1p-12, 0x1p-6, 0x1p-2}) {
    const double m = lo - (lo - a) * f;
    if (!(a < m && m < lo)) continue;
    if (positive_on(slope, m, hi) && positive_on(p, a, m)) return true;
  }
  return false;
}

}  // namespace

double positive_after_turn_until(const Ball& in, bool negative_at_zero, double& turned) {
  const Ball p = normalized(in);
  if (!negative_at_zero && !certain_negative(p.c[0], p.e[0])) return 0;
  if (p.n == 0) return 0;
  // The double's estimate of the turn: -c0 / c1 when p rises through 0 near 0.
  const double r1 = p.c[1] > 0 ? std::max(-p.c[0] / p.c[1], 0.0) : 0.0;
  const double b1 = turn_near_zero(p, r1);
  if (!(b1 > 0)) return 0;
  const double t = positive_until(shift(p, b1));
  if (!(t > 0)) return 0;
  turned = b1;
  return b1 + t * (1 - 0x1p-50);  // b1 + t rounded: stay inside [b1, b1 + t]
}

Failure first_failure(const Ball& in) {
  const Ball p = normalized(in);
  if (!certain_positive(p.c[0], p.e[0])) return {};
  if (p.n == 0) return {Outcome::none};
  const std::optional<double> r = polynomial::first_failure(as_polynomial(p), 0.0, std::optional<double>());
  if (!r) return positive_from_normalized(p) ? Failure{Outcome::none} : Failure{};
  Failure f{Outcome::root};
  if (!enclose_crossing(p, *r, Sign::positive, f.lo, f.hi) || !(f.lo > 0)) return {};
  // Degree <= 2: p(0) > 0, p(lo) > 0, p(hi) < 0 leave no room for roots in (0, lo).
  if (p.n > 2 && !no_root_before_crossing(p, 0, f.lo, f.hi)) return {};
  return f;
}

Failure failure_after_turning_valid(const Ball& in, bool negative_at_zero) {
  const Ball p = normalized(in);
  if (!negative_at_zero && !certain_negative(p.c[0], p.e[0])) return {};
  if (p.n == 0) return {Outcome::none};
  const Polynomial<double> q = as_polynomial(p);
  const double end = detail::root_bound(q);
  // The double's view: the turn to positive r1 (0 when it already sees p >= 0 at 0), then
  // the next turn to negative r2; the enumeration stops there (lazy, as first_failure's).
  std::optional<double> r1, r2;
  if (!(p.c[0] < 0)) r1 = 0.0;
  auto collect = [&](const double& at, Sign after) {
    if (!r1) {
      if (after == Sign::positive) r1 = at;
      return false;
    }
    if (after == Sign::negative) r2 = at;
    return r2.has_value();
  };
  detail::for_each_sign_change(q, 0.0, end, detail::EmitRef<double>(collect));
  if (!r1) return positive_from_normalized(negated(p)) ? Failure{Outcome::none} : Failure{};
  double a1 = 0, b1 = 0;
  if (*r1 > 0 && enclose_crossing(p, *r1, Sign::negative, a1, b1) && a1 > 0) {
    // Degree <= 2: p(0) < 0, p(a1) < 0, p(b1) > 0 place exactly one root in (a1, b1) and
    // none before; degree 3-4: negative on [0, a1] and increasing on [a1, b1].
    if (p.n > 2 && (!positive_on(negated(p), 0, a1) || !positive_on(derivative(p), a1, b1))) return {};
    b1 = out_of_noise(p, a1, b1);
  } else {
    // The turn is within rounding of 0: (0, b1) with p(0) < 0, p(b1) > 0, p increasing.
    a1 = 0;
    b1 = turn_near_zero(p, *r1);
    if (!(b1 > 0)) return {};
  }
  if (!r2) return positive_from(p, b1) ? Failure{Outcome::none} : Failure{};
  Failure f{Outcome::root};
  if (!enclose_crossing(p, *r2, Sign::positive, f.lo, f.hi) || !(f.lo > b1)) return {};
  if (p.n > 2 && !no_root_before_crossing(p, b1, f.lo, f.hi)) return {};
  return f;
}

}  // namespace kinetri::polynomial::certified
