// Certified first wall contact (verify/wall_roots_certified.hpp). MPFI encloses the gap
// over intervals; every decision is a certain sign of an enclosure, or exact (rationals
// at t = 0 and for the quadratic part). The search: pieces [a, b] left to right, each
// accepted when the enclosure of the gap over it has a certain sign or that of its slope
// does (then the gap is monotone and its signs at a and b, certain point enclosures, tell
// whether it crosses); a piece that is neither is halved, down to a width the precision
// resolves. The first piece going from + to - holds the first contact.
#include "verify/wall_roots_certified.hpp"

#include <mpfi.h>
#include <mpfr.h>

#include <cstdio>
#include <stdexcept>

#include "kinetri/polynomial/polynomial.hpp"
#include "verify/double_interval.hpp"
#include "verify/exact_roots.hpp"
#include "verify/wall_roots_first_pass.hpp"

namespace kinetri::verify {

namespace {

using number::Interval;
using number::Mpfr;
using number::Rational;
using Kind = CertifiedWallContact::Kind;

/// Sets the MPFR/MPFI precision for the scope and restores the caller's.
class PrecisionGuard {
 public:
  explicit PrecisionGuard(unsigned bits)
      : mpfr_(Mpfr::default_precision()), mpfi_(Interval::default_precision()) {
    number::set_mpfr_bits(bits);
  }
  ~PrecisionGuard() {
    Mpfr::default_precision(mpfr_);
    Interval::default_precision(mpfi_);
  }
  PrecisionGuard(const PrecisionGuard&) = delete;
  PrecisionGuard& operator=(const PrecisionGuard&) = delete;

 private:
  unsigned mpfr_, mpfi_;
};

Interval iv(const Rational& q) {
  Interval r;
  mpfi_set_q(r.backend().data(), q.backend().data());
  return r;
}
Interval iv(const Mpfr& x) {
  Interval r;
  mpfi_set_fr(r.backend().data(), x.backend().data());
  return r;
}
Interval hull(const Mpfr& a, const Mpfr& b) {
  Interval r;
  mpfi_interv_fr(r.backend().data(), a.backend().data(), b.backend().data());
  return r;
}
Mpfr left(const Interval& x) {
  Mpfr r;
  mpfi_get_left(r.backend().data(), x.backend().data());
  return r;
}
Mpfr right(const Interval& x) {
  Mpfr r;
  mpfi_get_right(r.backend().data(), x.backend().data());
  return r;
}
Mpfr mid(const Interval& x) {
  Mpfr r;
  mpfi_mid(r.backend().data(), x.backend().data());
  return r;
}
int sign(const Interval& x) { return left(x) > 0 ? 1 : right(x) < 0 ? -1 : 0; }
/// a intersected with b (both contain the exact value; an empty result would be a bug).
Interval meet(const Interval& a, const Interval& b) {
  Interval r;
  mpfi_intersect(r.backend().data(), a.backend().data(), b.backend().data());
  if (mpfi_is_empty(r.backend().data()))
    throw std::logic_error("certified_wall_contact: disjoint enclosures");
  return r;
}
Interval join(const Interval& a, const Interval& b) {
  Interval r;
  mpfi_union(r.backend().data(), a.backend().data(), b.backend().data());
  return r;
}
Rational rat(const Mpfr& x) {
  Rational r;
  mpfr_get_q(r.backend().data(), x.backend().data());
  return r;
}
Mpfr pow2(long e) {
  Mpfr r(1);
  mpfr_mul_2si(r.backend().data(), r.backend().data(), e, MPFR_RNDN);
  return r;
}

/// The gap and its derivatives as interval functions of time.
struct Model {
  Rational c0, c1, c2, a, w, s, c;
  Interval ic0, ic1, ic2, two_c2, ia, iw, is, ic, rho_range, arho, awrho, aw, aw2, aw3, aw4, bend_down,
      bend_up, period;

  explicit Model(const physics::WallGap<Rational>& g)
      : c0(g.c0), c1(g.c1), c2(g.c2), a(g.amplitude), w(g.omega), s(g.sin_phase), c(g.cos_phase) {
    ic0 = iv(c0);
    ic1 = iv(c1);
    ic2 = iv(c2);
    two_c2 = iv(Rational(2 * c2));
    ia = iv(a);
    iw = iv(w);
    is = iv(s);
    ic = iv(c);
    const Interval rho = boost::multiprecision::sqrt(Interval(is * is + ic * ic));
    const Mpfr r = right(rho);
    rho_range = hull(Mpfr(-r), r);
    arho = ia * rho;
    aw = ia * iw;
    aw2 = aw * iw;
    aw3 = aw2 * iw;
    aw4 = aw3 * iw;
    awrho = aw * rho;
    bend_down = aw2 * rho - two_c2;
    bend_up = aw2 * rho + two_c2;
    if (w > 0) period = Interval(2) * number::NumberTraits<Interval>::pi() / iw;
  }

  /// sin(w x) and cos(w x) over x, computed once for every term that needs them at x (the
  /// certified sin and cos at 160 bits are most of a search's cost).
  struct Trig {
    Interval sn, cs;
  };
  Trig trig(const Interval& x) const {
    const Interval wx = iw * x;
    const Mpfr lo = left(wx), hi = right(wx);
    // One correctly rounded sin_cos per end (MPFR: within half an ulp, so one ulp either
    // side encloses) instead of MPFI's directed sin and cos at both ends with their
    // quadrant reductions. On an interval narrower than pi a function whose derivative has
    // one certain sign at both ends is monotone (the derivative's zeros are pi apart, and
    // it would need two of them to come back to its sign): its range is the hull of the
    // ends' enclosures. Otherwise (an extremum may lie inside) MPFI's sin or cos.
    Mpfr s[2], c[2];
    Interval is_[2], ic_[2];
    const int ends = lo == hi ? 1 : 2;
    for (int k = 0; k < ends; ++k) {
      mpfr_sin_cos(s[k].backend().data(), c[k].backend().data(), (k ? hi : lo).backend().data(), MPFR_RNDN);
      is_[k] = widened(s[k]);
      ic_[k] = widened(c[k]);
    }
    if (ends == 1) return {is_[0], ic_[0]};
    const bool narrow = hi - lo < 3;
    const auto same_sign = [](const Interval& a, const Interval& b) {
      const int sa = sign(a);
      return sa != 0 && sa == sign(b);
    };
    namespace bmp = boost::multiprecision;
    Trig t;
    t.sn = narrow && same_sign(ic_[0], ic_[1]) ? join(is_[0], is_[1]) : Interval(bmp::sin(wx));
    t.cs = narrow && same_sign(is_[0], is_[1]) ? join(ic_[0], ic_[1]) : Interval(bmp::cos(wx));
    return t;
  }
  /// [x - 1 ulp, x + 1 ulp]: encloses the exact value of a result rounded to nearest.
  static Interval widened(const Mpfr& x) {
    Mpfr a = x, b = x;
    mpfr_nextbelow(a.backend().data());
    mpfr_nextabove(b.backend().data());
    return hull(a, b);
  }
  Interval sin_term(const Trig& t) const {  // sin(w x + phi)
    return meet(Interval(t.sn * ic + t.cs * is), rho_range);
  }
  Interval cos_term(const Trig& t) const {  // cos(w x + phi)
    return meet(Interval(t.cs * ic - t.sn * is), rho_range);
  }
  Interval sin_term(const Interval& x) const { return sin_term(trig(x)); }
  Interval cos_term(const Interval& x) const { return cos_term(trig(x)); }
  Interval q_at(const Interval& x) const { return (ic2 * x + ic1) * x + ic0; }
  /// The range of the quadratic over [xa, xb]: its values at the ends and at the vertex.
  Interval q_range(const Mpfr& xa, const Mpfr& xb) const {
    Interval r = join(q_at(iv(xa)), q_at(iv(xb)));
    if (c2 != 0) {
      const Rational v = -c1 / (2 * c2);
      if (rat(xa) < v && v < rat(xb)) r = join(r, iv(Rational(c0 - c1 * c1 / (4 * c2))));
    }
    return r;
  }
  Interval dq(const Interval& x) const { return two_c2 * x + ic1; }
  Interval gap_at(const Interval& x, const Trig& t) const { return q_at(x) - ia * sin_term(t); }
  Interval gap_at(const Mpfr& t) const {
    const Interval x = iv(t);
    return gap_at(x, trig(x));
  }
  Interval slope(const Interval& x, const Trig& t) const { return dq(x) - aw * cos_term(t); }
  Interval slope(const Interval& x) const { return slope(x, trig(x)); }
  Interval bend(const Trig& t) const { return two_c2 + aw2 * sin_term(t); }
  Interval bend(const Interval& x) const { return bend(trig(x)); }
  Interval derivative(int k, const Interval& x) const {
    if (k == 1) return slope(x);
    if (k == 2) return bend(x);
    if (k == 3) return aw3 * cos_term(x);
    return -(aw4 * sin_term(x));
  }
  /// Enclosures of the gap and its slope over [xa, xb]: centred forms (mean value theorem
  /// about the midpoint) intersected with the natural extensions.
  void piece(const Mpfr& xa, const Mpfr& xb, Interval& gap, Interval& slope_out) const {
    const Interval x = hull(xa, xb);
    const Mpfr m = mid(x);
    const Interval xm = x - iv(m);
    const Interval im = iv(m);
    const Trig tx = trig(x), tm = trig(im);
    slope_out = meet(slope(x, tx), Interval(slope(im, tm) + bend(tx) * xm));
    const Interval centred = gap_at(im, tm) + slope_out * xm;
    const Interval natural = q_range(xa, xb) - ia * sin_term(tx);
    gap = meet(centred, natural);
  }
};

CertifiedWallContact contact(const Rational& lo, const Rational& hi, long pieces) {
  CertifiedWallContact r;
  r.kind = Kind::contact;
  r.lo = lo;
  r.hi = hi;
  r.pieces = pieces;
  return r;
}
CertifiedWallContact none(const Rational& hi, bool never, long pieces) {
  CertifiedWallContact r;
  r.kind = Kind::none;
  r.hi = hi;
  r.never = never;
  r.pieces = pieces;
  return r;
}

/// A static wall: the exact counterpart of kinetic::wall_contact_time on rationals.
CertifiedWallContact static_contact(const physics::WallGap<Rational>& g,
                                    const std::optional<Rational>& horizon, unsigned bits) {
  const Rational c0 = g.omega == 0 ? Rational(g.c0 - g.amplitude * g.sin_phase) : g.c0;
  const polynomial::Polynomial<Rational> gap{c0, g.c1, g.c2};
  const Rational zero(0);
  const auto root = [&](const ExactRoot& r) {
    const auto [lo, hi] = r.approximate(static_cast<int>(bits));
    return contact(lo, hi, 0);
  };
  const auto never = [&] { return none(horizon.value_or(zero), true, 0); };
  if (gap.is_zero()) return never();
  if (c0 > 0) {
    const std::optional<ExactRoot> r = exact_first_failure(gap, zero, std::nullopt);
    return r ? root(*r) : never();
  }
  if (polynomial::sign_after(gap.derivative(), zero) == Sign::negative) return contact(zero, zero, 0);
  // Receding or at rest: the first change to negative after the gap turned positive.
  Sign now = polynomial::sign_after(gap, zero);
  bool valid = now == Sign::positive;
  for (const auto& [r, multiplicity] : exact_real_roots(gap)) {
    if (compare(r, zero) <= 0 || multiplicity % 2 == 0) continue;
    now = -now;
    if (!valid) valid = now == Sign::positive;
    else if (now == Sign::negative) return root(r);
  }
  return never();
}

class Search {
 public:
  Search(const physics::WallGap<Rational>& g, const std::optional<Rational>& horizon, unsigned bits,
         long max_pieces, long pieces = 0)
      : m_(g), horizon_(horizon), bits_(bits), max_pieces_(max_pieces), pieces_(pieces) {}

  /// The refinement alone, from [lo, hi] that holds the
  /// first contact, where the gap is >= 0 at lo, <= 0 at hi and strictly decreasing (the
  /// double first pass's bracket, proved in rigorous intervals: a fact at any precision).
  CertifiedWallContact refine_from(const Mpfr& lo, const Mpfr& hi) { return refine(lo, hi); }

  CertifiedWallContact run() {
    const Rational zero(0);
    // Exact derivatives at 0.
    const Rational d[5] = {m_.c0 - m_.a * m_.s, m_.c1 - m_.a * m_.w * m_.c,
                           2 * m_.c2 + m_.a * m_.w * m_.w * m_.s, m_.a * m_.w * m_.w * m_.w * m_.c,
                           -m_.a * m_.w * m_.w * m_.w * m_.w * m_.s};
    Mpfr t(0);
    int sa;
    const Mpfr base_width = Mpfr(mid(m_.period) / 16);
    if (d[0] > 0) {
      sa = 1;
    } else {
      int k = 1;
      while (k < 4 && d[k] == 0) ++k;  // d[3], d[4] are not both 0 (s, c not both 0)
      if (d[k] < 0) return contact(zero, zero, pieces_);
      if (d[0] < 0) {
        sa = -1;
      } else {
        // gap(0) = 0 and the first nonzero derivative positive: while gap^(k) > 0 on
        // [0, b] the lower derivatives, 0 at 0, are positive on (0, b]: gap > 0 there.
        Mpfr b = base_width;
        for (;;) {
          ++pieces_;
          if (sign(m_.derivative(k, hull(t, b))) > 0 && sign(m_.gap_at(b)) > 0) break;
          b = b / 2;
          if (b < min_width(t)) return undecided(t, b);
        }
        t = b;
        sa = 1;
      }
    }
    armed_ = sa > 0;
    Mpfr stretch = t;  // the gap has had the sign sa on [stretch, t]
    Mpfr wd = base_width;
    for (;;) {
      if (pieces_ >= max_pieces_) return none(rat(t), false, pieces_);
      if (horizon_ && !(rat(t) < *horizon_)) return none(rat(t), false, pieces_);
      if (never(sa, t, stretch)) return none(horizon_.value_or(Rational(0)), true, pieces_);
      ++pieces_;
      Mpfr b = t + wd;
      Interval gb = m_.gap_at(b);
      if (sign(gb) == 0) {
        b = t + wd * Mpfr(0.6875);
        gb = m_.gap_at(b);
      }
      const int sb = sign(gb);
      Interval gap, slope;
      if (sb != 0) m_.piece(t, b, gap, slope);
      if (sb == 0 || (sign(gap) == 0 && sign(slope) == 0)) {
        wd = wd / 2;
        if (wd < min_width(t)) return undecided(t, Mpfr(t + wd * 2));
        continue;
      }
      // Constant sign, or monotone: the signs at the ends say whether it crosses once.
      if (sa > 0 && sb < 0) return refine(t, b);
      if (sb != sa) stretch = b;
      if (sb > 0) armed_ = true;
      t = b;
      sa = sb;
      if (wd < pow2(40) * (t + 1)) wd = wd * 2;
    }
  }

 private:
  Mpfr min_width(const Mpfr& t) const {
    return Mpfr((t + mid(m_.period)) * pow2(-static_cast<long>(bits_) * 3 / 4));
  }

  CertifiedWallContact undecided(const Mpfr& lo, const Mpfr& hi) const {
    CertifiedWallContact r;
    r.kind = Kind::undecided;
    r.lo = rat(lo);
    r.hi = rat(hi);
    r.pieces = pieces_;
    return r;
  }

  /// Proofs that sign * gap, > 0 at t (for sign -1: not yet armed), keeps its sign forever.
  bool never(int sgn, const Mpfr& t, const Mpfr& stretch) const {
    if (sgn < 0 && armed_) return false;
    const Rational rt = rat(t), fs(sgn);
    const Rational fc2 = fs * m_.c2, fc1 = fs * m_.c1;
    const Rational fq = fs * ((m_.c2 * rt + m_.c1) * rt + m_.c0), fdq = fs * (2 * m_.c2 * rt + m_.c1);
    // Convex (concave) everywhere and rising (falling) here.
    const Interval bend = sgn > 0 ? m_.bend_down : m_.bend_up;
    if (sign(bend) < 0 || right(bend) == 0) {
      const Interval sl = m_.slope(iv(t));
      if (sgn > 0 ? left(sl) >= 0 : right(sl) <= 0) return true;
    }
    // sign q' non-decreasing and above A w rho.
    if (fc2 >= 0 && fdq > rat(right(m_.awrho))) return true;
    // The band sign q - A rho > 0 from t on.
    if (fq > rat(right(m_.arho))) {
      if (fc2 > 0 && fdq >= 0) return true;
      if (fc2 == 0 && fc1 >= 0) return true;
    }
    if (fc2 > 0 && fs * (m_.c0 - m_.c1 * m_.c1 / (4 * m_.c2)) > rat(right(m_.arho))) return true;
    // Periodicity: the sign held over a whole period from where sign q is non-decreasing.
    if (fc2 > 0 || (fc2 == 0 && fc1 >= 0)) {
      Rational tv(0);
      if (fc2 > 0) {
        tv = -m_.c1 / (2 * m_.c2);
        if (tv < 0) tv = 0;
      }
      const Rational t0 = rat(stretch) < tv ? tv : rat(stretch);
      if (rt - t0 >= rat(right(m_.period))) return true;
    }
    return false;
  }

  /// The root in [lo, hi], where the gap is >= 0 at lo, <= 0 at hi and strictly decreasing
  /// (from the search: > 0 at lo, < 0 at hi): interval Newton steps (the root lies in
  /// m - gap(m) / gap'([lo, hi])), bisection when they stall, until the enclosure is
  /// 2^-(bits - 16) relative or cannot shrink.
  CertifiedWallContact refine(Mpfr lo, Mpfr hi) {
    const Mpfr rel = pow2(-static_cast<long>(bits_) + 16);
    for (int iter = 0; iter < 4 * static_cast<int>(bits_); ++iter) {
      if (!(hi - lo > rel * hi)) break;
      ++pieces_;
      const Interval x = hull(lo, hi);
      const Mpfr m = mid(x);
      const Interval im = iv(m);
      const Model::Trig tx = m_.trig(x), tm = m_.trig(im);
      const Interval gm = m_.gap_at(im, tm);
      const Interval xm = x - im;
      const Interval d = meet(m_.slope(x, tx), Interval(m_.slope(im, tm) + m_.bend(tx) * xm));
      Mpfr nlo = lo, nhi = hi;
      if (sign(d) < 0) {
        const Interval y = meet(x, Interval(iv(m) - gm / d));
        nlo = left(y);
        nhi = right(y);
      }
      if (nhi - nlo > (hi - lo) / 2) {
        const int sm = sign(gm);
        if (sm == 0) break;
        if (sm > 0 && nlo < m) nlo = m;
        if (sm < 0 && m < nhi) nhi = m;
      }
      if (nlo == lo && nhi == hi) break;
      lo = nlo;
      hi = nhi;
    }
    return contact(rat(lo), rat(hi), pieces_);
  }

  Model m_;
  std::optional<Rational> horizon_;
  unsigned bits_;
  long max_pieces_;
  long pieces_;
  bool armed_ = false;
};

/// The first pass's bracket narrowed at `bits`: interval Newton steps y = m - gap(m) / D with
/// D the first pass's enclosure of the slope over the bracket (by the mean value theorem the
/// root lies in y for any D that holds the slope over the current bracket, and every
/// sub-bracket's slope lies in D), so only gap(m) is evaluated at `bits`: one correctly
/// rounded sin_cos per step. D is relatively about 1e-15 wide, so each step gains about 50
/// bits. Raw MPFI and MPFR variables, set up once: the search's cost was MPFR's allocations
/// and per-operation overhead more than its limbs. Returns false when it stops short of the
/// precision's target without having stalled (then the caller's Search::refine goes on from
/// [lo, hi]).
class NewtonAtBits {
 public:
  NewtonAtBits(const physics::WallGap<Rational>& g, unsigned bits, double slope_lo, double slope_hi)
      : bits_(bits), arg_bits_(2 * bits + 64) {
    for (mpfi_ptr p : {c0_, c1_, c2_, a_, s_, c_, d_, q_, t_, u_}) mpfi_init2(p, bits);
    mpfi_init2(w_, arg_bits_);
    mpfi_init2(arg_, arg_bits_);
    for (mpfr_ptr p : {m_, lo_, hi_, sn_, cs_, e1_, e2_, rel_}) mpfr_init2(p, bits);
    mpfi_set_q(c0_, g.c0.backend().data());
    mpfi_set_q(c1_, g.c1.backend().data());
    mpfi_set_q(c2_, g.c2.backend().data());
    mpfi_set_q(a_, g.amplitude.backend().data());
    mpfi_set_q(w_, g.omega.backend().data());
    mpfi_set_q(s_, g.sin_phase.backend().data());
    mpfi_set_q(c_, g.cos_phase.backend().data());
    mpfi_interv_d(d_, slope_lo, slope_hi);
    sharp_ = slope_hi - slope_lo <= 0x1p-20 * -slope_hi;
    mpfr_set_ui_2exp(rel_, 1, -static_cast<long>(bits) + 16, MPFR_RNDN);
  }
  ~NewtonAtBits() {
    for (mpfi_ptr p : {c0_, c1_, c2_, a_, s_, c_, d_, q_, t_, u_, w_, arg_}) mpfi_clear(p);
    for (mpfr_ptr p : {m_, lo_, hi_, sn_, cs_, e1_, e2_, rel_}) mpfr_clear(p);
  }
  NewtonAtBits(const NewtonAtBits&) = delete;
  NewtonAtBits& operator=(const NewtonAtBits&) = delete;

  /// From [lo, hi] (the gap >= 0 at lo, <= 0 at hi, strictly decreasing); pieces counts the
  /// steps. True when the bracket reached 2^-(bits - 16) relative or cannot shrink (the ends
  /// of Search::refine) with a sharp slope enclosure; false when it stalls with a wide one,
  /// after as many steps as Search::refine allows (4 bits), or where sin and cos of an
  /// argument that is not a point could not be enclosed.
  bool run(double lo, double hi, long& pieces, Mpfr& out_lo, Mpfr& out_hi) {
    mpfr_set_d(lo_, lo, MPFR_RNDN);  // exact: bits >= 53
    mpfr_set_d(hi_, hi, MPFR_RNDN);
    bool done = false;
    for (int iter = 0; iter < 4 * static_cast<int>(bits_) && !done; ++iter) {  // Search::refine's cap
      // hi - lo > rel hi ? (both rounded upward / downward so that "no" is certain)
      mpfr_sub(e1_, hi_, lo_, MPFR_RNDU);
      mpfr_mul(e2_, rel_, hi_, MPFR_RNDD);
      if (mpfr_cmp(e1_, e2_) <= 0) {
        done = true;
        break;
      }
      ++pieces;
      mpfr_add(m_, lo_, hi_, MPFR_RNDN);
      mpfr_div_2ui(m_, m_, 1, MPFR_RNDN);
      if (!(mpfr_cmp(lo_, m_) < 0 && mpfr_cmp(m_, hi_) < 0)) {
        done = true;  // adjacent at this precision
        break;
      }
      if (!gap_at_m()) break;
      // y = m - gap(m) / D, met with [lo, hi]
      mpfi_div(t_, q_, d_);
      mpfi_fr_sub(t_, m_, t_);
      mpfi_get_left(e1_, t_);
      mpfi_get_right(e2_, t_);
      mpfr_t nlo, nhi;
      mpfr_init2(nlo, bits_);
      mpfr_init2(nhi, bits_);
      mpfr_max(nlo, lo_, e1_, MPFR_RNDN);
      mpfr_min(nhi, hi_, e2_, MPFR_RNDN);
      if (mpfr_cmp(nlo, nhi) > 0) {
        mpfr_clears(nlo, nhi, static_cast<mpfr_ptr>(nullptr));
        throw std::logic_error("certified_wall_contact: disjoint enclosures");
      }
      // shrunk less than halfway: a bisection step by the sign of gap(m) as well
      mpfr_sub(e1_, nhi, nlo, MPFR_RNDN);
      mpfr_sub(e2_, hi_, lo_, MPFR_RNDN);
      mpfr_div_2ui(e2_, e2_, 1, MPFR_RNDN);
      if (mpfr_cmp(e1_, e2_) > 0) {
        const int sm = mpfi_is_strictly_pos(q_) ? 1 : mpfi_is_strictly_neg(q_) ? -1 : 0;
        if (sm > 0 && mpfr_cmp(nlo, m_) < 0) mpfr_set(nlo, m_, MPFR_RNDN);
        if (sm < 0 && mpfr_cmp(m_, nhi) < 0) mpfr_set(nhi, m_, MPFR_RNDN);
      }
      // Cannot shrink: the sign of gap(m) is lost in its enclosure's width. Search::refine
      // stops there too; with a slope enclosure much wider than the slope's own variation
      // its Newton step (slopes at `bits`) would still contract, so it finishes then.
      const bool same = mpfr_equal_p(nlo, lo_) && mpfr_equal_p(nhi, hi_);
      mpfr_set(lo_, nlo, MPFR_RNDN);
      mpfr_set(hi_, nhi, MPFR_RNDN);
      mpfr_clears(nlo, nhi, static_cast<mpfr_ptr>(nullptr));
      if (same) {
        if (!sharp_) break;
        done = true;
      }
    }

    mpfr_set(out_lo.backend().data(), lo_, MPFR_RNDN);
    mpfr_set(out_hi.backend().data(), hi_, MPFR_RNDN);
    return done;
  }

 private:
  /// q_ = an enclosure of the gap at m_: (c2 m + c1) m + c0 - A (sin(w m) c + cos(w m) s).
  /// w m is computed in 2 bits + 64 bits (exact for a w of up to bits + 64 bits, as the
  /// engine's doubles are), and sin and cos are correctly rounded (MPFR: within half an ulp,
  /// so one ulp either side encloses); a w m that is not exact has its two ends enclosed.
  bool gap_at_m() {
    mpfi_mul_fr(q_, c2_, m_);
    mpfi_add(q_, q_, c1_);
    mpfi_mul_fr(q_, q_, m_);
    mpfi_add(q_, q_, c0_);
    mpfi_mul_fr(arg_, w_, m_);
    mpfr_t x;
    mpfr_init2(x, arg_bits_);
    mpfi_get_left(x, arg_);
    mpfr_sin_cos(sn_, cs_, x, MPFR_RNDN);
    widen(t_, sn_);
    widen(u_, cs_);
    bool ok = true;
    if (!mpfr_equal_p(&arg_->left, &arg_->right)) {
      // sin and cos at the right end too; the hull is the range when neither has an
      // extremum inside: the other function's sign the same, certain, at both ends (the
      // interval is far narrower than pi)
      mpfi_t t2, u2;
      mpfi_init2(t2, bits_);
      mpfi_init2(u2, bits_);
      mpfi_get_right(x, arg_);
      mpfr_sin_cos(sn_, cs_, x, MPFR_RNDN);
      widen(t2, sn_);
      widen(u2, cs_);
      const auto sg = [](mpfi_srcptr v) {
        return mpfi_is_strictly_pos(v) ? 1 : mpfi_is_strictly_neg(v) ? -1 : 0;
      };
      ok = sg(t_) != 0 && sg(t_) == sg(t2) && sg(u_) != 0 && sg(u_) == sg(u2);
      mpfi_union(t_, t_, t2);
      mpfi_union(u_, u_, u2);
      mpfi_clear(t2);
      mpfi_clear(u2);
    }
    mpfr_clear(x);
    if (!ok) return false;
    mpfi_mul(t_, t_, c_);  // sin(w m) cos(phi)
    mpfi_mul(u_, u_, s_);  // cos(w m) sin(phi)
    mpfi_add(t_, t_, u_);
    mpfi_mul(t_, t_, a_);
    mpfi_sub(q_, q_, t_);
    return true;
  }
  static void widen(mpfi_ptr out, mpfr_srcptr v) {
    mpfi_set_fr(out, v);
    mpfr_nextbelow(&out->left);
    mpfr_nextabove(&out->right);
  }

  unsigned bits_, arg_bits_;
  bool sharp_;  // the slope's enclosure within 2^-20 relative
  mpfi_t c0_, c1_, c2_, a_, w_, s_, c_, d_, q_, t_, u_, arg_;
  mpfr_t m_, lo_, hi_, sn_, cs_, e1_, e2_, rel_;
};

void validate(const physics::WallGap<Rational>& g) {
  if (g.amplitude < 0 || g.omega < 0)
    throw std::invalid_argument("certified_wall_contact: amplitude and omega must be >= 0");
}

CertifiedWallContact certified_wall_contact_searched(const physics::WallGap<Rational>& g,
                                                     const std::optional<Rational>& horizon, unsigned bits,
                                                     long max_pieces, bool first_pass) {
  validate(g);
  if (g.amplitude == 0 || g.omega == 0 || (g.sin_phase == 0 && g.cos_phase == 0)) {
    PrecisionGuard guard(bits);
    return static_contact(g, horizon, bits);
  }
  // The double first pass (verify/wall_roots_first_pass.hpp) decides in rigorous double
  // intervals what double resolves: "none before the horizon" and "never" are final, a
  // contact now is exact, a bracket of the first contact is narrowed here at `bits`. What it
  // leaves unresolved (a graze, its budget) is searched at `bits` from the start, exactly
  // as without it.
  long pieces = 0;
  if (first_pass) {
    const WallFirstPass f = wall_first_pass(g, horizon, max_pieces);
    switch (f.kind) {
      case WallFirstPass::Kind::none: return none(f.searched_to, f.never, f.pieces);
      case WallFirstPass::Kind::contact_now: return contact(Rational(0), Rational(0), f.pieces);
      case WallFirstPass::Kind::bracket: {
        PrecisionGuard guard(bits);
        long steps = f.pieces;
        if (bits >= 53 && f.slope_hi < 0) {
          Mpfr lo, hi;
          NewtonAtBits newton(g, bits, f.slope_lo, f.slope_hi);
          if (newton.run(f.lo, f.hi, steps, lo, hi)) return contact(rat(lo), rat(hi), steps);
          return Search(g, horizon, bits, max_pieces, steps).refine_from(lo, hi);
        }
        return Search(g, horizon, bits, max_pieces, steps).refine_from(Mpfr(f.lo), Mpfr(f.hi));
      }
      case WallFirstPass::Kind::unresolved: pieces = f.pieces; break;
    }
  }
  PrecisionGuard guard(bits);
  CertifiedWallContact r = Search(g, horizon, bits, max_pieces).run();
  r.pieces += pieces;
  return r;
}

}  // namespace

CertifiedWallContact certified_wall_contact(const physics::WallGap<Rational>& g,
                                            const std::optional<Rational>& horizon, unsigned bits,
                                            long max_pieces) {
  return certified_wall_contact_searched(g, horizon, bits, max_pieces, true);
}

CertifiedWallContact certified_wall_contact_mpfi(const physics::WallGap<Rational>& g,
                                                 const std::optional<Rational>& horizon, unsigned bits,
                                                 long max_pieces) {
  return certified_wall_contact_searched(g, horizon, bits, max_pieces, false);
}

std::pair<Rational, Rational> certified_wall_offset(const Rational& amplitude, const Rational& omega,
                                                   const Rational& phase, const Rational& t, unsigned bits) {
  if (amplitude == 0 || omega == 0) return {Rational(0), Rational(0)};
  PrecisionGuard guard(bits);
  const Interval x = Interval(iv(omega) * iv(t)) + iv(phase);
  const Interval off = iv(amplitude) * boost::multiprecision::sin(x);
  return {rat(left(off)), rat(right(off))};
}

namespace {
/// wall_band_clear decided in rigorous double intervals where their enclosures decide it
/// (-1 false, 1 true), 0 where they do not (then in rationals, exactly).
int band_clear_in_doubles(const physics::WallGap<Rational>& g, const std::optional<Rational>& horizon) {
  using dint::DI;
  const auto en = [](const Rational& q) { return dint::enclose(q.backend().data()); };
  const int s2 = g.c2 > 0 ? 1 : g.c2 < 0 ? -1 : 0;
  if (!horizon && (s2 < 0 || (s2 == 0 && g.c1 < 0))) return -1;
  const DI c0 = en(g.c0), c1 = en(g.c1), c2 = en(g.c2);
  const auto q = [&](const DI& t) { return (c2 * t + c1) * t + c0; };
  DI qmin = c0;
  const auto take = [&](const DI& v) { qmin = {std::min(qmin.lo, v.lo), std::min(qmin.hi, v.hi)}; };
  DI h{0, 0};
  if (horizon) {
    h = en(*horizon);
    take(q(h));
  }
  if (s2 > 0) {
    const DI v = -c1 / (DI{2, 2} * c2);
    const bool in = v.lo > 0 && (!horizon || v.hi < h.lo), out = v.hi <= 0 || (horizon && v.lo >= h.hi);
    if (!in && !out) return 0;
    if (in) take(q(v));
  }
  if (qmin.hi <= 0) return -1;
  if (!(qmin.lo > 0)) return 0;
  const DI reach = dint::sqr(en(g.amplitude)) * (dint::sqr(en(g.sin_phase)) + dint::sqr(en(g.cos_phase)));
  const DI q2 = dint::sqr(qmin);
  if (q2.lo > reach.hi) return 1;
  if (q2.hi <= reach.lo) return -1;
  return 0;
}
}  // namespace

bool wall_band_clear(const physics::WallGap<Rational>& g, const std::optional<Rational>& horizon) {
  if (const int d = band_clear_in_doubles(g, horizon); d != 0) return d > 0;
  const Rational zero(0);
  const auto q = [&](const Rational& t) { return (g.c2 * t + g.c1) * t + g.c0; };
  // The minimum of q over [0, horizon]: at an end, or at the vertex of a convex q.
  Rational qmin = g.c0;
  if (horizon) {
    const Rational qh = q(*horizon);
    if (qh < qmin) qmin = qh;
  } else if (g.c2 < 0 || (g.c2 == 0 && g.c1 < 0)) {
    return false;  // q falls for ever
  }
  if (g.c2 > 0) {
    const Rational v = -g.c1 / (2 * g.c2);
    if (v > zero && (!horizon || v < *horizon)) {
      const Rational qv = q(v);
      if (qv < qmin) qmin = qv;
    }
  }
  if (!(qmin > 0)) return false;
  return qmin * qmin > g.amplitude * g.amplitude * (g.sin_phase * g.sin_phase + g.cos_phase * g.cos_phase);
}

std::pair<Rational, Rational> certified_gap(const physics::WallGap<Rational>& g, const Rational& t,
                                            unsigned bits, int order) {
  validate(g);
  if (order < 0 || order > 4) throw std::invalid_argument("certified_gap: order must be 0 .. 4");
  PrecisionGuard guard(bits);
  const Model m(g);
  const Interval x = iv(t);
  const Interval v = order == 0 ? Interval(m.q_at(x) - m.ia * m.sin_term(x)) : m.derivative(order, x);
  return {rat(left(v)), rat(right(v))};
}

Rational wall_gap_tolerance(const physics::WallGap<Rational>& g, const Rational& u, const Rational& h) {
  using boost::multiprecision::abs;
  const Rational sum = abs(g.c0) + abs(g.c1) * h + abs(g.c2) * h * h +
                       g.amplitude * (abs(g.sin_phase) + abs(g.cos_phase)) * (g.omega * h + 8);
  return 64 * u * sum;
}

namespace {
std::string show(const Rational& q) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", q.convert_to<double>());
  return buf;
}
physics::WallGap<Rational> lifted(physics::WallGap<Rational> g, const Rational& by) {
  g.c0 += by;
  return g;
}
}  // namespace

std::string check_wall_search(const physics::WallGap<Rational>& g, const std::optional<Rational>& contact,
                              const std::optional<Rational>& searched_to, const Rational& u,
                              const Rational& dt, const Rational& check_horizon, unsigned bits) {
  using K = CertifiedWallContact::Kind;
  using boost::multiprecision::abs;
  const Rational end = contact ? *contact : searched_to ? *searched_to : check_horizon;
  const Rational stop = (end < check_horizon ? end : check_horizon) + dt;
  const Rational tau = wall_gap_tolerance(g, u, stop);
  const Rational g0 = g.c0 - g.amplitude * g.sin_phase, g1 = g.c1 - g.amplitude * g.omega * g.cos_phase;
  const Rational slope_tau =
      64 * u * (abs(g.c1) + 8 * g.amplitude * g.omega * (abs(g.sin_phase) + abs(g.cos_phase)));
  // Never later. From gap(0) >= 0: gap + tau closing before the answer is a dip deeper
  // than tau that was missed. From an overlap with a clear slope, the exact answer.
  if (g0 >= 0 || abs(g1) > slope_tau) {
    const CertifiedWallContact up = certified_wall_contact(g0 >= 0 ? lifted(g, tau) : g, stop, bits);
    if (up.kind != K::none && up.hi + dt < end)
      return std::string(contact ? "contact at " + show(*contact) : "no contact before " + show(end)) +
             ", but " + (g0 >= 0 ? "gap + tau" : "the gap") + " already closes in [" + show(up.lo) + ", " +
             show(up.hi) + "]" + (up.kind == K::undecided ? " (graze)" : "");
  }
  if (!contact) return "";
  // Never earlier (the tolerance for times up to the contact): the gap at the contact is
  // within tau of 0 ...
  const Rational tau_c = wall_gap_tolerance(g, u, *contact + dt);
  const auto [glo, ghi] = certified_gap(g, *contact, bits);
  if (glo > tau_c)
    return "contact at " + show(*contact) + " where the certified gap is " + show(glo) + " > tau " +
           show(tau_c);
  // ... and, from a clearly open start, gap - tau closes no later than the contact.
  if (g0 > tau_c) {
    const CertifiedWallContact down = certified_wall_contact(lifted(g, -tau_c), *contact + dt, bits);
    if (down.kind == K::none || down.lo > *contact + dt)
      return "contact at " + show(*contact) + ", but gap - tau stays positive until " +
             (down.kind == K::none ? show(down.hi) : show(down.lo));
  }
  return "";
}

}  // namespace kinetri::verify
