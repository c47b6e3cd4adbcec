#include "verify/slot_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kinetri::verify {

using kinetic::EventKind;

namespace {

int sg(const Dyadic& x) { return x.sign(); }
const Dyadic& zero_dy() {
  static const Dyadic z(0.0);
  return z;
}

}  // namespace

Resolved resolve(const Component& c) {
  const DyPoly& p = c.poly;
  switch (c.mode) {
    case Mode::first_failure:
      if (p.is_zero()) return Resolved::never;
      return sign_after_at(p, zero_dy()) == Sign::negative ? Resolved::now : Resolved::first_failure;
    case Mode::after_turning_valid:
      if (p.is_zero()) return Resolved::never;
      return sign_after_at(p, zero_dy()) == Sign::positive ? Resolved::first_failure
                                                           : Resolved::after_turning_valid;
    case Mode::contact: {
      // P = a s^2 + b2 s + c, b2 = 2 d.dv: approaching iff b2 < 0.
      if (!(sg(p[1]) < 0)) return Resolved::never;
      if (sg(p[0]) <= 0) return Resolved::now;
      const int disc = sg(p[1] * p[1] - Dyadic(4.0) * p[2] * p[0]);
      if (disc < 0) return Resolved::never;
      return disc == 0 ? Resolved::contact_double : Resolved::contact_root;
    }
    case Mode::wall: {
      if (p.is_zero()) return Resolved::never;
      if (sg(p[0]) > 0) return Resolved::first_failure;
      if (sign_after_at(p.derivative(), zero_dy()) == Sign::negative) return Resolved::now;
      return Resolved::after_turning_valid;
    }
  }
  return Resolved::never;
}

namespace {

/// The number of roots of p in (a, b) when bisection with Descartes' rule settles it
/// within a small budget (each piece with 0 or 1 sign variations: none, or exactly one
/// simple root; no root at a cut point); -1 otherwise (the kernel decides).
int roots_in(const DyPoly& p, const Dyadic& a, const Dyadic& b) {
  struct Piece {
    Dyadic a, b;
    int depth;
  };
  std::vector<Piece> stack{{a, b, 0}};
  int count = 0, used = 0;
  while (!stack.empty()) {
    const Piece piece = stack.back();
    stack.pop_back();
    if (++used > 48) return -1;
    const int v = descartes_variations(p, piece.a, piece.b);
    if (v <= 1) {
      count += v;
      continue;
    }
    if (piece.depth >= 12) return -1;
    const Dyadic m = (piece.a + piece.b) * Dyadic(0.5);
    if (sg(p(m)) == 0) return -1;
    stack.push_back({m, piece.b, piece.depth + 1});
    stack.push_back({piece.a, m, piece.depth + 1});
  }
  return count;
}

/// No root of p in (a, b): one Descartes test, then bisection.
bool no_root_in(const DyPoly& p, const Dyadic& a, const Dyadic& b) {
  return descartes_variations(p, a, b) == 0 || roots_in(p, a, b) == 0;
}

/// Exactly one root of p in (a, b).
bool one_root_in(const DyPoly& p, const Dyadic& a, const Dyadic& b) {
  return descartes_variations(p, a, b) == 1 || roots_in(p, a, b) == 1;
}

/// A power of two B with no root of p in (B, inf) (Descartes on p(B + x)), if one is found.
std::optional<Dyadic> positive_root_bound(const DyPoly& p) {
  const int n = p.degree();
  if (n <= 0) return Dyadic(1.0);
  const double lead = std::fabs(p[n].to_double());
  if (!(lead > 0) || !std::isfinite(lead)) return std::nullopt;
  double cauchy = 1;
  for (int k = 0; k < n; ++k) cauchy = std::max(cauchy, 1 + std::fabs(p[k].to_double()) / lead);
  if (!std::isfinite(cauchy)) return std::nullopt;
  int e = 0;
  (void)std::frexp(cauchy, &e);
  for (int tries = 0; tries < 4; ++tries, e += 4) {
    const Dyadic b = pow2(e);
    if (descartes_variations_from(p, b) == 0) return b;
  }
  return std::nullopt;
}

/// No firing in [0, b] (b > 0) for the resolved semantics, proved by signs, closed forms
/// for degree <= 2 and Descartes' rule (with bisection) above.
bool quiet_until(const Component& c, Resolved r, const Dyadic& b) {
  const DyPoly& p = c.poly;
  switch (r) {
    case Resolved::never: return true;
    case Resolved::now: return false;
    case Resolved::first_failure:
      if (sg(p(b)) <= 0) return false;
      if (p.degree() <= 1) return true;
      if (p.degree() == 2) {
        // Positive at 0+ and at b: a concave quadratic stays positive between; a convex
        // one dips only around its vertex -p1 / (2 p2), and only if its discriminant > 0.
        if (sg(p[2]) < 0 || sg(p[1]) >= 0 || sg(Dyadic(2.0) * p[2] * b + p[1]) <= 0) return true;
        return sg(p[1] * p[1] - Dyadic(4.0) * p[2] * p[0]) <= 0;
      }
      return no_root_in(p, zero_dy(), b);
    case Resolved::after_turning_valid:
      // Exactly one root in (0, b) (where p turns positive) and p(b) > 0; a quadratic
      // negative at 0+ and positive at b has exactly one.
      if (sg(p(b)) <= 0) return false;
      return p.degree() <= 2 || one_root_in(p, zero_dy(), b);
    case Resolved::contact_root:
    case Resolved::contact_double: {
      // Before the vertex of the parabola and still apart: the smaller root is later.
      if (sg(p(b)) <= 0) return false;
      return sg(Dyadic(2.0) * p[2] * b + p[1]) < 0;
    }
  }
  return false;
}

/// Never fires: closed forms for degree <= 2, else no sign change up to a root bound.
bool quiet_forever(const Component& c, Resolved r) {
  const DyPoly& p = c.poly;
  if (r == Resolved::never) return true;
  if (r != Resolved::first_failure && r != Resolved::after_turning_valid) return false;
  const bool turning = r == Resolved::after_turning_valid;
  if (p.degree() <= 2) {
    const int s2 = sg(p[2]), s1 = sg(p[1]);
    if (turning) return s2 > 0 || (s2 == 0 && s1 > 0);  // once positive, no second root
    if (s2 < 0) return false;
    if (s2 == 0) return s1 >= 0;
    return s1 >= 0 || sg(p[1] * p[1] - Dyadic(4.0) * p[2] * p[0]) <= 0;  // a touch is no failure
  }
  if (descartes_variations_from(p, zero_dy()) == (turning ? 1 : 0)) return true;
  const std::optional<Dyadic> bound = positive_root_bound(p);
  if (!bound || sg(p(*bound)) <= 0) return false;
  return roots_in(p, zero_dy(), *bound) == (turning ? 1 : 0);
}

/// The reference time lies in (lo, hi] (0 <= lo < hi), proved by signs and Descartes.
bool fires_in(const Component& c, Resolved r, const Dyadic& lo, const Dyadic& hi) {
  const DyPoly& p = c.poly;
  const int ph = sg(p(hi));
  const bool negative_at_hi = ph < 0 || (ph == 0 && sign_after_at(p, hi) == Sign::negative);
  switch (r) {
    case Resolved::first_failure:
      if (!negative_at_hi) return false;
      if (lo.is_zero()) return true;  // positive just after 0, failing by hi
      if (sg(p(lo)) <= 0) return false;
      // Degree <= 2: a failure in (0, lo) and a sign change in (lo, hi] need 3 roots.
      return p.degree() <= 2 || no_root_in(p, zero_dy(), lo);
    case Resolved::after_turning_valid:
      if (!negative_at_hi || lo.is_zero() || sg(p(lo)) <= 0) return false;
      // Degree <= 2: negative after 0, positive at lo, negative at hi: one root each side.
      return p.degree() <= 2 || one_root_in(p, zero_dy(), lo);
    case Resolved::contact_root:
      // P(0) > 0 and P(vertex) < 0: the smaller root is the only one where P turns negative.
      return ph < 0 && (lo.is_zero() || sg(p(lo)) > 0);
    default: return false;
  }
}

/// Whether (lo, hi) holds exactly one root of p (for bisection by signs).
bool single_root(const Component& c, Resolved r, const Dyadic& lo, const Dyadic& hi) {
  if (c.poly.degree() <= 2 || r == Resolved::contact_root) return true;
  return descartes_variations(c.poly, lo, hi) == 1;
}

int component_of(const std::vector<Component>& comps, EventKind kind, std::uint32_t data) {
  for (std::size_t i = 0; i < comps.size(); ++i) {
    const Component& c = comps[i];
    if (c.kind != kind) continue;
    if (kind == EventKind::disc_wall && c.data != data) continue;
    return static_cast<int>(i);
  }
  return -1;
}

double to_d(const Dyadic& x) { return x.to_double(); }

}  // namespace

// --- ExactTime ---

ExactTime ExactTime::rational(const Rational& q) {
  ExactTime t;
  t.kind_ = Kind::rational;
  t.q_ = q;
  return t;
}

ExactTime ExactTime::algebraic(const ExactRoot& r) {
  ExactTime t;
  // A root isolated to a point is rational: keep it as such (cheaper comparisons).
  if (r.lower() == r.upper()) return rational(r.lower());
  t.kind_ = Kind::algebraic;
  t.root_ = std::make_shared<ExactRoot>(r);
  return t;
}

namespace {
double down(const Rational& q) {
  double d = q.convert_to<double>();
  while (Rational(d) > q) d = std::nextafter(d, -std::numeric_limits<double>::infinity());
  return d;
}
double up(const Rational& q) {
  double d = q.convert_to<double>();
  while (Rational(d) < q) d = std::nextafter(d, std::numeric_limits<double>::infinity());
  return d;
}
}  // namespace

std::pair<double, double> ExactTime::bounds() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  switch (kind_) {
    case Kind::never: return {inf, inf};
    case Kind::rational: return {down(q_), up(q_)};
    case Kind::algebraic: {
      const auto [lo, hi] = root_->approximate(64);
      return {down(lo), up(hi)};
    }
  }
  return {inf, inf};
}

std::pair<Rational, Rational> ExactTime::approximate(int bits) const {
  if (kind_ == Kind::rational) return {q_, q_};
  if (kind_ == Kind::algebraic) return root_->approximate(bits);
  return {Rational(0), Rational(0)};
}

int compare(const ExactTime& a, const ExactTime& b) {
  using K = ExactTime::Kind;
  if (a.kind_ == K::never || b.kind_ == K::never) return (a.kind_ == K::never) - (b.kind_ == K::never);
  if (a.kind_ == K::rational && b.kind_ == K::rational) return a.q_ < b.q_ ? -1 : (b.q_ < a.q_ ? 1 : 0);
  if (a.kind_ == K::rational) return -verify::compare(*b.root_, a.q_);
  if (b.kind_ == K::rational) return verify::compare(*a.root_, b.q_);
  return verify::compare(*a.root_, *b.root_);
}

int ExactTime::compare(const Rational& q) const {
  switch (kind_) {
    case Kind::never: return 1;
    case Kind::rational: return q_ < q ? -1 : (q < q_ ? 1 : 0);
    case Kind::algebraic: return verify::compare(*root_, q);
  }
  return 1;
}

int compare(const BoundedTime& a, const BoundedTime& b) {
  if (a.exact && b.exact) return compare(*a.exact, *b.exact);
  if (a.exact) {
    if (!a.exact->finite()) return 1;
    if (a.exact->compare(b.lo) < 0) return -1;
    if (a.exact->compare(b.hi) > 0) return 1;
    return b.lo == b.hi ? 0 : kUndecided;
  }
  if (b.exact) {
    const int c = compare(b, a);
    return c == kUndecided ? c : -c;
  }
  if (a.hi < b.lo) return -1;
  if (b.hi < a.lo) return 1;
  return a.lo == a.hi && b.lo == b.hi ? 0 : kUndecided;
}

double relative_error(const Dyadic& t, const ExactTime& x) {
  if (!x.finite()) return std::numeric_limits<double>::infinity();
  const auto [lo, hi] = x.approximate(400);
  const Rational tq = to_rational(t);
  const Rational e1 = boost::multiprecision::abs(tq - lo), e2 = boost::multiprecision::abs(tq - hi);
  const Rational err = e1 > e2 ? e1 : e2;
  const Rational scale = boost::multiprecision::abs(lo) > boost::multiprecision::abs(hi)
                             ? boost::multiprecision::abs(lo)
                             : boost::multiprecision::abs(hi);
  if (scale == 0) return err.convert_to<double>();
  return Rational(err / scale).convert_to<double>();
}

ExactTime exact_time(const Component& c, const Dyadic& now) {
  const Resolved r = resolve(c);
  const Rational now_q = to_rational(now);
  switch (r) {
    case Resolved::never: return ExactTime::never();
    case Resolved::now: return ExactTime::rational(now_q);
    case Resolved::contact_double:
      // P = a (s - s0)^2 with s0 = -b2 / (2a).
      return ExactTime::rational(now_q - to_rational(c.poly[1]) / (2 * to_rational(c.poly[2])));
    default: break;
  }
  const polynomial::Polynomial<Rational> abs_p = to_absolute_time(c.poly, now);
  if (r == Resolved::first_failure) {
    const std::optional<ExactRoot> root = exact_first_failure(abs_p, now_q, std::nullopt);
    return root ? ExactTime::algebraic(*root) : ExactTime::never();
  }
  if (r == Resolved::contact_root) {
    for (const auto& [root, m] : exact_real_roots(abs_p))
      if (verify::compare(root, now_q) > 0) return ExactTime::algebraic(root);
    return ExactTime::never();  // unreachable: both roots are after now
  }
  // after_turning_valid: negative just after now; the first odd root after now turns it
  // positive, the next odd one where it turns negative is the failure.
  int sign = -1;
  bool valid = false;
  for (const auto& [root, m] : exact_real_roots(abs_p)) {
    if (verify::compare(root, now_q) <= 0 || m % 2 == 0) continue;
    sign = -sign;
    if (sign > 0)
      valid = true;
    else if (valid)
      return ExactTime::algebraic(root);
  }
  return ExactTime::never();
}

ExactRoot ExactTime::root() const {
  if (kind_ == Kind::algebraic) return *root_;
  return exact_point(q_);
}

namespace {
/// The first odd-multiplicity root of p after t, skipping `skip` of them.
ExactTime odd_root_after(const polynomial::Polynomial<Rational>& p, const ExactRoot& t, int skip) {
  for (const auto& [root, m] : exact_real_roots(p)) {
    if (verify::compare(root, t) <= 0 || m % 2 == 0) continue;
    if (skip-- > 0) continue;
    return ExactTime::algebraic(root);
  }
  return ExactTime::never();
}

/// The verdict's exact event (component x, time tx; x < 0: none fires) and the claim
/// against it, from exact component times: time_of(i) is component i's (with the
/// semantics of the caller: from now, or from an exact time after it).
template <class TimeOf>
void settle_claim(SlotVerdict& v, const std::vector<Component>& comps, const Claim& claim, int q, int x,
                  const ExactTime& tx, TimeOf time_of) {
  if (x >= 0) {
    v.exists = true;
    v.kind = comps[static_cast<std::size_t>(x)].kind;
    v.data = comps[static_cast<std::size_t>(x)].data;
    v.exact = tx;
    const auto [blo, bhi] = tx.bounds();
    v.lo = Dyadic(blo);
    v.hi = Dyadic(bhi);
  }
  const Rational tq = to_rational(claim.t);
  switch (claim.type) {
    case Claim::Type::none:
      if (x >= 0) v.disagreement_class = kind_class(v.kind);
      break;
    case Claim::Type::recheck:
      // (An exact event at or after B: the claim held, the cheap proof was too weak.)
      if (x >= 0 && tx.compare(tq) < 0) v.missed_class = kind_class(v.kind);
      break;
    case Claim::Type::event: {
      const int cls = kind_class(claim.kind);
      if (q < 0) {
        // The engine queued a kind this slot cannot have.
        v.spurious_class = cls;
        if (x >= 0) v.missed_class = kind_class(v.kind);
        break;
      }
      const ExactTime own = time_of(static_cast<std::size_t>(q));
      if (!own.finite()) {
        v.disagreement_class = cls;
      } else {
        v.root_checked = true;
        v.root_class = cls;
        v.rel_error = relative_error(claim.t, own);
      }
      if (x >= 0 && x != q && tx.compare(tq) < 0) v.disagreement_class = kind_class(v.kind);
      break;
    }
  }
}
}  // namespace

ExactTime exact_time_from(const Component& c, const Dyadic& now, const ExactTime& from) {
  if (!from.finite()) return ExactTime::never();
  if (from.compare(to_rational(now)) == 0) return exact_time(c, now);
  if (c.poly.is_zero()) return c.mode == Mode::contact ? ExactTime::never() : ExactTime::never();
  const polynomial::Polynomial<Rational> p = to_absolute_time(c.poly, now);
  const ExactRoot f = from.root();
  switch (c.mode) {
    case Mode::first_failure:
      if (exact_sign_after(p, f) == Sign::negative) return from;
      return odd_root_after(p, f, 0);
    case Mode::after_turning_valid:
      // Negative just after `from`: the first odd root turns it valid, the next one fails.
      return odd_root_after(p, f, exact_sign_after(p, f) == Sign::negative ? 1 : 0);
    case Mode::contact: {
      // Approaching at `from` (P' < 0), touching or overlapping: then; else the smaller
      // root (both are after `from`: P > 0 and decreasing there), a double root included.
      if (exact_sign_at(p.derivative(), f) != Sign::negative) return ExactTime::never();
      if (exact_sign_at(p, f) != Sign::positive) return from;
      if (sg(c.poly[1] * c.poly[1] - Dyadic(4.0) * c.poly[2] * c.poly[0]) < 0) return ExactTime::never();
      for (const auto& [root, m] : exact_real_roots(p))
        if (verify::compare(root, f) > 0) return ExactTime::algebraic(root);
      return ExactTime::never();
    }
    case Mode::wall:
      if (exact_sign_at(p, f) == Sign::positive) return odd_root_after(p, f, 0);
      if (exact_sign_after(p.derivative(), f) == Sign::negative) return from;
      return odd_root_after(p, f, exact_sign_after(p, f) == Sign::negative ? 1 : 0);
  }
  return ExactTime::never();
}

bool quiet_through(const std::vector<Component>& comps, const Dyadic& b) {
  for (const Component& c : comps)
    if (!quiet_until(c, resolve(c), b)) return false;
  return true;
}

SlotVerdict check_slot_from(const std::vector<Component>& comps, const Dyadic& now, const ExactTime& from,
                            const Claim& claim, const Dyadic& upper) {
  SlotVerdict v;
  v.used_kernel = true;
  std::vector<ExactTime> t(comps.size());
  int x = -1;
  for (std::size_t i = 0; i < comps.size(); ++i) {
    t[i] = exact_time_from(comps[i], now, from);
    if (t[i].finite() && (x < 0 || compare(t[i], t[static_cast<std::size_t>(x)]) < 0)) x = static_cast<int>(i);
  }
  const bool is_event = claim.type == Claim::Type::event;
  const int q = is_event ? component_of(comps, claim.kind, claim.data) : -1;
  const Rational tq = to_rational(claim.t), uq = to_rational(upper);
  const auto inside = [&](const ExactTime& e) { return e.finite() && e.compare(tq) >= 0 && e.compare(uq) <= 0; };
  const bool claim_holds_from = is_event && q >= 0 && inside(from);
  // Predicates: "fails at from", per component, against what the queue shows.
  for (std::size_t i = 0; i < comps.size(); ++i) {
    if (!comps[i].check_predicate || comps[i].mode == Mode::after_turning_valid) continue;
    const bool exact_now = t[i].finite() && compare(t[i], from) == 0;
    // A component after the queued one in tie order is hidden by a queued event at from.
    if (claim_holds_from && static_cast<int>(i) > q && !exact_now) continue;
    const bool engine_now = claim_holds_from && q == static_cast<int>(i);
    ++v.predicates;
    if (engine_now == exact_now) continue;
    // The queue shows the component at an enclosure that holds from and its exact time
    // just after: what it claims holds.
    if (engine_now && inside(t[i])) continue;
    // Hidden behind an earlier component in tie order that the queue shows at from.
    if (exact_now && claim_holds_from && q < static_cast<int>(i) && t[static_cast<std::size_t>(q)].finite() &&
        compare(t[static_cast<std::size_t>(q)], from) == 0)
      continue;
    ++v.wrong_signs;
  }
  settle_claim(v, comps, claim, q, x, x >= 0 ? t[static_cast<std::size_t>(x)] : ExactTime::never(),
               [&](std::size_t i) { return t[i]; });
  return v;
}

int exact_event(const std::vector<Component>& comps, const Dyadic& now, ExactTime& time) {
  int best = -1;
  time = ExactTime::never();
  for (std::size_t i = 0; i < comps.size(); ++i) {
    const ExactTime t = exact_time(comps[i], now);
    if (!t.finite()) continue;
    if (best < 0 || compare(t, time) < 0) {
      best = static_cast<int>(i);
      time = t;
    }
  }
  return best;
}

int kind_class(EventKind k) {
  switch (k) {
    case EventKind::flip:
    case EventKind::hull: return 0;
    case EventKind::disc_disc: return 1;
    case EventKind::disc_wall: return 2;
  }
  return 0;
}

bool bracket_root(const Component& c, Resolved r, const Dyadic& now, const Claim& claim, SlotVerdict& v) {
  const Dyadic sq = claim.t - now;
  Dyadic lo, hi;
  bool proved = false;
  for (const double k : {1.0, 8.0, 64.0, 512.0, 4096.0, 32768.0, 262144.0, 2097152.0}) {
    const Dyadic step = Dyadic(k) * claim.unit;
    Dyadic a = sq - step;
    const Dyadic b = sq + step;
    if (sg(a) < 0) a = zero_dy();
    if (!(a < b)) continue;
    if (fires_in(c, r, a, b)) {
      lo = a;
      hi = b;
      proved = true;
      break;
    }
  }
  if (!proved) return false;
  // Narrow (lo, hi] around t_q by signs where it provably holds one root.
  Dyadic a = lo, b = hi;
  if (single_root(c, r, lo, hi)) {
    if (a < sq && sq < b) {
      const int s = sg(c.poly(sq));
      if (s == 0)
        a = b = sq;
      else if (s > 0)
        a = sq;
      else
        b = sq;
    }
    // Until the enclosure is small against t_q's distance to it (the error is then known
    // to 25%), or is within 1/16 of its first width when t_q is inside it.
    const Dyadic first = b - a;
    for (int k = 0; k < 64 && a < b; ++k) {
      const Dyadic width = b - a;
      const Dyadic dist = sq < a ? Dyadic(a - sq) : b < sq ? Dyadic(sq - b) : Dyadic(0.0);
      if (dist.is_zero() ? Dyadic(16.0) * width <= first : Dyadic(4.0) * width <= dist) break;
      const Dyadic m = (a + b) * Dyadic(0.5);
      const int s = sg(c.poly(m));
      if (s == 0) {
        a = b = m;
      } else if (s > 0) {
        a = m;
      } else {
        b = m;
      }
    }
  }
  const Dyadic d1 = sq - a, d2 = b - sq;
  const double err = std::max(std::fabs(to_d(d1)), std::fabs(to_d(d2)));
  const double t_abs = std::fabs(to_d(claim.t));
  v.root_checked = true;
  v.rel_error = t_abs > 0 ? err / t_abs : err;
  v.lo = now + a;
  v.hi = now + b;
  return true;
}

SlotVerdict check_slot(const std::vector<Component>& comps, const Dyadic& now, const Claim& claim) {
  SlotVerdict v;
  std::vector<Resolved> res(comps.size());
  for (std::size_t i = 0; i < comps.size(); ++i) res[i] = resolve(comps[i]);
  const bool is_event = claim.type == Claim::Type::event;
  const int q = is_event ? component_of(comps, claim.kind, claim.data) : -1;
  const Dyadic sq = claim.type == Claim::Type::none ? zero_dy() : Dyadic(claim.t - now);
  const bool at_now = claim.type != Claim::Type::none && sq.is_zero();

  // Predicates: the queue shows, per component, whether the engine decided it fires now.
  for (std::size_t i = 0; i < comps.size(); ++i) {
    if (!comps[i].check_predicate || comps[i].mode == Mode::after_turning_valid) continue;
    // A component after the queued one in tie order is hidden by a queued event at now.
    if (is_event && at_now && q >= 0 && static_cast<int>(i) > q) continue;
    const bool engine_now = is_event && at_now && q == static_cast<int>(i);
    const bool exact_now = res[i] == Resolved::now;
    ++v.predicates;
    if (engine_now != exact_now) ++v.wrong_signs;
  }

  // Cheap proofs of the claim.
  bool proved = true;
  Dyadic lo, hi;
  if (claim.type == Claim::Type::none) {
    for (std::size_t i = 0; i < comps.size() && proved; ++i) proved = quiet_forever(comps[i], res[i]);
  } else if (claim.type == Claim::Type::recheck) {
    // No component fires before B (a recheck at now claims only "not now").
    for (std::size_t i = 0; i < comps.size() && proved; ++i)
      proved = sq.is_zero() ? res[i] != Resolved::now : quiet_until(comps[i], res[i], sq);
  } else if (q < 0) {
    proved = false;  // a kind this slot cannot have: the kernel path reports it
  } else {
    // The queued component fires at t_q (a bracket around it), the others not before.
    for (std::size_t i = 0; i < comps.size() && proved; ++i) {
      if (static_cast<int>(i) == q) continue;
      if (sq.is_zero()) {
        // Ties at now go to the earlier component: an earlier one must not fire now.
        proved = !(static_cast<int>(i) < q && res[i] == Resolved::now);
      } else {
        proved = quiet_until(comps[i], res[i], sq);
        // An earlier component (tie order) firing exactly at t_q is a tie the engine
        // resolves the other way; quiet_until is strict, so the kernel decides that.
      }
    }
    if (proved) {
      const Component& c = comps[static_cast<std::size_t>(q)];
      const Resolved r = res[static_cast<std::size_t>(q)];
      if (r == Resolved::now) {
        proved = sq.is_zero();
        lo = hi = zero_dy();
        if (proved) {
          v.root_checked = true;
          v.rel_error = 0;
        }
      } else if (r == Resolved::first_failure || r == Resolved::after_turning_valid ||
                 r == Resolved::contact_root) {
        proved = bracket_root(c, r, now, claim, v);
        if (proved) {
          lo = v.lo - now;
          hi = v.hi - now;
        }
      } else {
        proved = false;  // never, or a grazing double root: the kernel decides
      }
    }
  }

  if (proved) {
    v.root_class = is_event ? kind_class(claim.kind) : 0;
    if (claim.type == Claim::Type::none) {
      v.exists = false;
    } else if (claim.type == Claim::Type::recheck) {
      v.exists = true;
      v.bounded_below = true;
      v.kind = claim.kind;
      v.data = claim.data;
      v.lo = claim.t;
      v.hi = claim.t;
    } else {
      v.exists = true;
      v.kind = claim.kind;
      v.data = claim.data;
      v.lo = now + lo;
      v.hi = now + hi;
    }
    return v;
  }

  // The algebraic kernel decides: the exact event of the slot against the claim.
  v.used_kernel = true;
  ExactTime tx;
  const int x = exact_event(comps, now, tx);
  settle_claim(v, comps, claim, q, x, tx, [&](std::size_t i) { return exact_time(comps[i], now); });
  return v;
}

}  // namespace kinetri::verify
