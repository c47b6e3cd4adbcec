// Sturm sequences over GMP rationals (sturm.hpp). Degree <= 4 throughout, so the
// sequences have at most five members and every operation is a handful of rational
// products; the cost is dominated by GMP's canonicalization, a few microseconds per
// evaluation (docs/certified.md, "Costs").
#include "kinetri/polynomial/sturm.hpp"

#include "kinetri/polynomial/roots.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace kinetri::polynomial {

using number::Rational;

namespace {

Sign sign_q(const Rational& q) { return number::sign_of(q); }

/// Sturm sequence of a square-free s of degree >= 1: s, s', then negated remainders.
struct Sturm {
  std::array<RationalPolynomial, 5> seq;
  int size = 0;

  explicit Sturm(const RationalPolynomial& s) {
    seq[0] = s;
    seq[1] = s.derivative();
    size = 2;
    while (size < 5 && seq[static_cast<std::size_t>(size - 1)].degree() > 0) {
      const RationalPolynomial r =
          divide(seq[static_cast<std::size_t>(size - 2)], seq[static_cast<std::size_t>(size - 1)]).second;
      if (r.is_zero()) break;  // cannot happen for a square-free s (the last member is a constant)
      seq[static_cast<std::size_t>(size++)] = -r;
    }
  }
  /// Sign variations at x, zeros skipped.
  int variations(const Rational& x) const {
    int v = 0;
    Sign last = Sign::zero;
    for (int i = 0; i < size; ++i) {
      const Sign s = sign_q(seq[static_cast<std::size_t>(i)](x));
      if (s == Sign::zero) continue;
      if (last != Sign::zero && s != last) ++v;
      last = s;
    }
    return v;
  }
  /// Sign variations at +infinity: the signs of the leading coefficients.
  int variations_at_infinity() const {
    int v = 0;
    Sign last = Sign::zero;
    for (int i = 0; i < size; ++i) {
      const RationalPolynomial& p = seq[static_cast<std::size_t>(i)];
      if (p.is_zero()) continue;
      const Sign s = sign_q(p.leading());
      if (last != Sign::zero && s != last) ++v;
      last = s;
    }
    return v;
  }
};

/// Every real root of p (degree >= 1) has |x| < 1 + max |c_i / c_n| (Cauchy).
Rational cauchy_bound(const RationalPolynomial& p) {
  const Rational lead = abs(p.leading());
  Rational m(0);
  for (int i = 0; i < p.degree(); ++i) {
    const Rational r = abs(p[i]) / lead;
    if (m < r) m = r;
  }
  return Rational(1) + m;
}

ExactTime root_in(const RationalPolynomial& s, const Rational& lo, const Rational& hi) {
  ExactTime t;
  t.is_point = false;
  t.lo = lo;
  t.hi = hi;
  t.s = s;
  return t;
}

/// Bisects the root interval of t once (it may become a point).
void bisect(ExactTime& t) {
  if (t.is_point) return;
  const Rational m = (t.lo + t.hi) / 2;
  const Sign sm = sign_q(t.s(m));
  if (sm == Sign::zero) {
    t = ExactTime::point(m);
    return;
  }
  if (sm == sign_q(t.s(t.lo))) t.lo = m;
  else t.hi = m;
}

}  // namespace

std::pair<RationalPolynomial, RationalPolynomial> divide(const RationalPolynomial& a, const RationalPolynomial& b) {
  if (b.is_zero()) throw std::domain_error("kinetri::polynomial::divide: division by the zero polynomial");
  std::array<Rational, 5> r, q;
  for (int i = 0; i < 5; ++i) {
    r[static_cast<std::size_t>(i)] = a[i];
    q[static_cast<std::size_t>(i)] = Rational(0);
  }
  const int db = b.degree();
  const Rational& lb = b.leading();
  for (int k = a.degree(); k >= db; --k) {
    const Rational f = r[static_cast<std::size_t>(k)] / lb;
    if (sign_q(f) == Sign::zero) continue;
    q[static_cast<std::size_t>(k - db)] = f;
    for (int i = 0; i <= db; ++i) r[static_cast<std::size_t>(k - db + i)] -= f * b[i];
  }
  RationalPolynomial qq, rr;
  for (int i = 0; i < 5; ++i) {
    qq.set(i, q[static_cast<std::size_t>(i)]);
    if (i < db) rr.set(i, r[static_cast<std::size_t>(i)]);
  }
  return {qq, rr};
}

RationalPolynomial gcd(RationalPolynomial a, RationalPolynomial b) {
  while (!b.is_zero()) {
    RationalPolynomial r = divide(a, b).second;
    a = std::move(b);
    b = std::move(r);
  }
  if (a.is_zero()) return a;
  const Rational lead = a.leading();
  return (Rational(1) / lead) * a;
}

RationalPolynomial square_free(const RationalPolynomial& p) {
  if (p.degree() <= 1) return p;
  const RationalPolynomial g = gcd(p, p.derivative());
  if (g.degree() <= 0) return p;
  return divide(p, g).first;
}

namespace {

/// The root of s in (a, b] as an ExactTime with ends that are not roots (bisecting the
/// left end off a root when needed); (a, b] holds exactly one root of s.
ExactTime isolated(const RationalPolynomial& s, const Sturm& sturm, Rational a, Rational b, int vb) {
  if (sign_q(s(b)) == Sign::zero) return ExactTime::point(b);
  while (sign_q(s(a)) == Sign::zero) {
    const Rational m = (a + b) / 2;
    if (sign_q(s(m)) == Sign::zero) return ExactTime::point(m);  // the one root of (a, b]
    if (sturm.variations(m) - vb == 1) a = m;
    else b = m;
  }
  return root_in(s, a, b);
}

bool odd_in(const RationalPolynomial& p, const ExactTime& root) {
  if (root.is_point) return sign_before(p, root.lo) != sign_after(p, root.lo);
  return sign_q(p(root.lo)) != sign_q(p(root.hi));
}

}  // namespace

int odd_roots_after(const RationalPolynomial& p, const Rational& t0, int count, ExactTime* out) {
  if (p.is_zero()) throw std::domain_error("kinetri::polynomial::odd_roots_after: zero polynomial");
  if (p.degree() <= 0 || count <= 0) return 0;
  // The Sturm sequence of p ends with its gcd with p'; a non-constant one means repeated
  // roots: then work with the square-free p / gcd.
  RationalPolynomial s = p;
  Sturm sturm(p);
  if (sturm.seq[static_cast<std::size_t>(sturm.size - 1)].degree() >= 1) {
    s = divide(p, sturm.seq[static_cast<std::size_t>(sturm.size - 1)]).first;
    if (s.degree() <= 0) return 0;
    sturm = Sturm(s);
  }
  const int vinf = sturm.variations_at_infinity();
  Rational from = t0;
  int vfrom = sturm.variations(t0);
  if (vfrom - vinf <= 0) return 0;
  int found = 0;
  // Double estimates of the roots, each verified by Sturm counts on a bracket of doubles
  // around it (no root skipped since `from`, exactly one inside); a miss falls back to
  // bisection from there.
  {
    double c[5] = {0, 0, 0, 0, 0};
    bool ok = true;
    for (int i = 0; i <= s.degree() && ok; ++i) {
      c[i] = s[i].convert_to<double>();
      ok = std::isfinite(c[i]);
    }
    const double t0d = t0.convert_to<double>();
    if (ok && std::isfinite(t0d)) {
      const Polynomial<double> q = detail::normalized(Polynomial<double>{c[0], c[1], c[2], c[3], c[4]});
      if (q.degree() == s.degree()) {
        const double end = detail::root_bound(q);
        const SignChanges<double> guesses = t0d < end ? detail::sign_changes(q, t0d, end) : SignChanges<double>{};
        for (int g = 0; g < guesses.size && found < count; ++g) {
          const double r = guesses.items[static_cast<std::size_t>(g)].at;
          bool verified = false;
          for (double rel : {0x1p-50, 0x1p-40, 0x1p-28}) {
            const double delta = std::max(std::fabs(r), std::fabs(t0d)) * rel + 0x1p-1000;
            const Rational a(r - delta), b(r + delta);
            if (!(from < a)) break;
            const int va = sturm.variations(a), vb = sturm.variations(b);
            if (vfrom - va != 0) break;  // a root before the guess: bisect instead
            if (va - vb != 1) continue;
            const ExactTime root = isolated(s, sturm, a, b, vb);
            if (odd_in(p, root)) out[found++] = root;
            from = b;
            vfrom = vb;
            verified = true;
            break;
          }
          if (!verified) break;
        }
        if (found == count || vfrom - vinf == 0) return found;
      }
    }
  }
  Rational end = cauchy_bound(s);
  if (!(from < end)) return found;  // cannot happen: a root above `from` lies below the bound
  // Bisection: depth-first over (a, b] with their variation counts, leftmost first, so
  // roots come out in increasing order and the search stops after `count` odd ones.
  struct Piece {
    Rational a, b;
    int va, vb;
  };
  // (The depth is log2 of the bound over the roots' separation: unbounded in principle.)
  std::vector<Piece> stack;
  stack.push_back({from, end, vfrom, sturm.variations(end)});
  while (!stack.empty()) {
    const Piece piece = stack.back();
    stack.pop_back();
    const int n = piece.va - piece.vb;
    if (n <= 0) continue;
    if (n >= 2) {
      const Rational m = (piece.a + piece.b) / 2;
      const int vm = sturm.variations(m);
      stack.push_back({m, piece.b, vm, piece.vb});
      stack.push_back({piece.a, m, piece.va, vm});
      continue;
    }
    const ExactTime root = isolated(s, sturm, piece.a, piece.b, piece.vb);
    if (odd_in(p, root)) {
      out[found++] = root;
      if (found == count) return found;
    }
  }
  return found;
}

std::optional<ExactTime> exact_failure(const RationalPolynomial& p, const Rational& t0, bool after_turning_valid) {
  if (p.is_zero()) return std::nullopt;
  const Sign after = sign_after(p, t0);
  ExactTime roots[2];
  if (after == Sign::negative) {
    if (!after_turning_valid) return ExactTime::point(t0);
    // Negative now: the first odd root turns it valid, the second is its failure.
    if (odd_roots_after(p, t0, 2, roots) < 2) return std::nullopt;
    return roots[1];
  }
  if (odd_roots_after(p, t0, 1, roots) < 1) return std::nullopt;
  return roots[0];
}

namespace {

/// Refines the root t until q's square-free part has no root in (t.lo, t.hi] other than t
/// itself. Returns whether q(t) = 0. t must be a root (not a point).
bool separate(const RationalPolynomial& q, ExactTime& t) {
  const RationalPolynomial sq = square_free(q);
  if (sq.degree() <= 0) return false;
  const Sturm sturm(sq);
  const RationalPolynomial g = gcd(sq, t.s);
  for (int iter = 0; iter < 100000; ++iter) {
    if (t.is_point) return number::sign_of(q(t.lo)) == Sign::zero;
    const int count = sturm.variations(t.lo) - sturm.variations(t.hi);
    // t is a root of q iff the gcd changes sign over t's interval (its roots there are
    // roots of t.s, which has only t).
    const bool root = g.degree() >= 1 && to_int(sign_q(g(t.lo))) * to_int(sign_q(g(t.hi))) < 0;
    if (count == (root ? 1 : 0) && sign_q(q(t.hi)) != Sign::zero) return root;
    bisect(t);
  }
  throw std::runtime_error("kinetri::polynomial::separate: did not converge");
}

}  // namespace

Sign exact_sign_at(const RationalPolynomial& q, ExactTime& t) {
  if (t.is_point) return sign_q(q(t.lo));
  if (q.is_zero()) return Sign::zero;
  if (separate(q, t)) return Sign::zero;
  return sign_q(q(t.hi));  // no root of q in (t.lo, t.hi]
}

Sign exact_sign_after(const RationalPolynomial& q, ExactTime& t) {
  if (t.is_point) return sign_after(q, t.lo);
  if (q.is_zero()) return Sign::zero;
  separate(q, t);
  return sign_q(q(t.hi));  // q keeps one sign on (t, t.hi]
}

std::optional<ExactTime> exact_failure_after(const RationalPolynomial& p, ExactTime& origin, bool after_turning_valid) {
  if (origin.is_point) return exact_failure(p, origin.lo, after_turning_valid);
  if (p.is_zero()) return std::nullopt;
  separate(p, origin);
  // p has no root in (origin, origin.hi]: the roots after origin are those after hi.
  const Sign after = sign_q(p(origin.hi));
  ExactTime roots[2];
  if (after == Sign::negative) {
    if (!after_turning_valid) return origin;
    if (odd_roots_after(p, origin.hi, 2, roots) < 2) return std::nullopt;
    return roots[1];
  }
  if (odd_roots_after(p, origin.hi, 1, roots) < 1) return std::nullopt;
  return roots[0];
}

ExactTime shifted(const ExactTime& t, const Rational& offset) {
  ExactTime r = t;
  r.lo += offset;
  r.hi += offset;
  if (!t.is_point) {
    // s(x - offset): the Taylor shift by -offset.
    std::array<Rational, 5> c;
    for (int i = 0; i < 5; ++i) c[static_cast<std::size_t>(i)] = t.s[i];
    const int n = t.s.degree();
    const Rational a = -offset;
    for (int i = 0; i < n; ++i)
      for (int j = n - 1; j >= i; --j) c[static_cast<std::size_t>(j)] += a * c[static_cast<std::size_t>(j + 1)];
    r.s = RationalPolynomial{c[0], c[1], c[2], c[3], c[4]};
  }
  return r;
}

int compare(const ExactTime& a, const Rational& q) {
  if (a.is_point) return a.lo.compare(q) < 0 ? -1 : (a.lo.compare(q) > 0 ? 1 : 0);
  if (!(a.lo < q)) return 1;
  if (!(q < a.hi)) return -1;
  const Sign sq = sign_q(a.s(q));
  if (sq == Sign::zero) return 0;
  // The root is the only sign change of s in (lo, hi): q is above it iff s(q) has the
  // sign of s(hi).
  return sq == sign_q(a.s(a.hi)) ? -1 : 1;
}

int compare(ExactTime& a, ExactTime& b) {
  if (a.is_point && b.is_point) return a.lo < b.lo ? -1 : (b.lo < a.lo ? 1 : 0);
  if (a.is_point) return -compare(b, a.lo);
  if (b.is_point) return compare(a, b.lo);
  if (!(b.lo < a.hi)) return -1;
  if (!(a.lo < b.hi)) return 1;
  // Overlapping: equal iff the gcd of the two square-free polynomials changes sign on the
  // overlap (its roots there are roots of both, and each has one root in its interval).
  const RationalPolynomial g = gcd(a.s, b.s);
  if (g.degree() >= 1) {
    const Rational lo = a.lo < b.lo ? b.lo : a.lo;
    const Rational hi = a.hi < b.hi ? a.hi : b.hi;
    if (lo < hi && to_int(sign_q(g(lo))) * to_int(sign_q(g(hi))) < 0) return 0;
  }
  // Different: refine both until the intervals separate.
  for (int iter = 0; iter < 100000; ++iter) {
    bisect(a);
    bisect(b);
    if (a.is_point || b.is_point) return compare(a, b);
    if (!(b.lo < a.hi)) return -1;
    if (!(a.lo < b.hi)) return 1;
  }
  throw std::runtime_error("kinetri::polynomial::compare: roots did not separate");
}

void refine(ExactTime& t, const Rational& width) {
  while (!t.is_point && width < t.hi - t.lo) bisect(t);
}

double round_down(const Rational& q) {
  const double inf = std::numeric_limits<double>::infinity();
  double d = q.convert_to<double>();
  if (std::isnan(d)) throw std::domain_error("kinetri::polynomial::round_down: not a number");
  if (d == inf) d = std::numeric_limits<double>::max();
  if (d == -inf) return -inf;
  while (q < Rational(d)) d = std::nextafter(d, -inf);
  for (;;) {
    const double up = std::nextafter(d, inf);
    if (up == inf || q < Rational(up)) return d;
    d = up;
  }
}

double round_up(const Rational& q) {
  const double inf = std::numeric_limits<double>::infinity();
  double d = q.convert_to<double>();
  if (std::isnan(d)) throw std::domain_error("kinetri::polynomial::round_up: not a number");
  if (d == -inf) d = -std::numeric_limits<double>::max();
  if (d == inf) return inf;
  while (Rational(d) < q) d = std::nextafter(d, inf);
  for (;;) {
    const double down = std::nextafter(d, -inf);
    if (down == -inf || Rational(down) < q) return d;
    d = down;
  }
}

std::pair<double, double> enclose(const ExactTime& t, const Rational& offset) {
  return {round_down(offset + t.lo), round_up(offset + t.hi)};
}

}  // namespace kinetri::polynomial
