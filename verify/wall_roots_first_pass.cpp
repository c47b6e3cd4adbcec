// The double first pass of the certified moving-wall search (verify/wall_roots_first_pass.hpp).
// It mirrors Search and Model of verify/wall_roots_certified.cpp step for step, with MPFI
// replaced by rigorous double intervals; where MPFI's enclosures were exact rationals (the
// vertex of the quadratic, the proofs of "never"), this pass uses enclosures of them, and
// every test is written so that a wider enclosure only makes it fail (the search then
// goes on, or gives up to the MPFI search), never pass wrongly.
#include "verify/wall_roots_first_pass.hpp"

#include <cfenv>
#include <cmath>
#include <stdexcept>

#include "verify/double_interval.hpp"

namespace kinetri::verify {

namespace {

using number::Rational;
using dint::DI;
using dint::point;
using Kind = WallFirstPass::Kind;

DI enclose(const Rational& q) { return dint::enclose(q.backend().data()); }
int sgn(const Rational& q) { return q > 0 ? 1 : q < 0 ? -1 : 0; }

DI meet(const DI& a, const DI& b) {
  const DI r = dint::intersect(a, b);
  if (dint::empty(r)) throw std::logic_error("wall_first_pass: disjoint enclosures");
  return r;
}

/// The gap and its derivatives as double interval functions of time (Model's counterpart).
struct DModel {
  DI ic0, ic1, ic2, two_c2, ia, iw, is, ic, rho_range, arho, awrho, aw, aw2, aw3, aw4, bend_down, bend_up,
      period, vertex, vertex_q, vertex_t;
  int sc1, sc2;

  explicit DModel(const physics::WallGap<Rational>& g) : sc1(sgn(g.c1)), sc2(sgn(g.c2)) {
    ic0 = enclose(g.c0);
    ic1 = enclose(g.c1);
    ic2 = enclose(g.c2);
    two_c2 = DI{2, 2} * ic2;
    ia = enclose(g.amplitude);
    iw = enclose(g.omega);
    is = enclose(g.sin_phase);
    ic = enclose(g.cos_phase);
    const DI rho = dint::sqrt(dint::sqr(is) + dint::sqr(ic));
    rho_range = {-rho.hi, rho.hi};
    arho = ia * rho;
    aw = ia * iw;
    aw2 = aw * iw;
    aw3 = aw2 * iw;
    aw4 = aw3 * iw;
    awrho = aw * rho;
    bend_down = aw2 * rho - two_c2;
    bend_up = aw2 * rho + two_c2;
    period = DI{2, 2} * dint::pi() / iw;
    if (sc2 != 0) {
      vertex = -ic1 / two_c2;                            // -c1 / (2 c2)
      vertex_q = ic0 - dint::sqr(ic1) / (DI{2, 2} * two_c2);  // c0 - c1^2 / (4 c2)
      // max(0, vertex): where sign q stops falling (the periodicity proof's start).
      vertex_t = {std::max(vertex.lo, 0.0), std::max(vertex.hi, 0.0)};
    }
  }

  struct Trig {
    DI sn, cs;
  };
  Trig trig(double t) const {
    const dint::SinCos r = dint::sin_cos(iw * point(t));
    return {r.sn, r.cs};
  }
  /// sin(w x) and cos(w x) over x in [xa, xb] from the ends' enclosures: on an argument range
  /// narrower than 3 (< pi) the derivative cos (for sin) has at most one zero (its zeros are
  /// pi apart), so sin is monotone there but for at most one extremum; a maximum (cos going
  /// from + to -) needs cos >= 0 at xa and <= 0 at xb, a minimum the reverse: 1 or -1 joins the
  /// hull of the ends only when those signs allow it. Ranges up to 6 wide are cut in two,
  /// wider ones are [-1, 1].
  Trig trig(double xa, double xb, const Trig& ea, const Trig& eb) const {
    const DI arg = iw * DI{xa, xb};
    const double width = dint::up(arg.hi - arg.lo);
    if (!(width < 3)) {
      const double m = 0.5 * xa + 0.5 * xb;
      if (!(width < 6) || !(xa < m && m < xb)) return {DI{-1, 1}, DI{-1, 1}};
      const Trig em = trig(m);
      const Trig l = trig(xa, m, ea, em), r = trig(m, xb, em, eb);
      return {dint::join(l.sn, r.sn), dint::join(l.cs, r.cs)};
    }
    Trig t{dint::join(ea.sn, eb.sn), dint::join(ea.cs, eb.cs)};
    if (ea.cs.hi >= 0 && eb.cs.lo <= 0) t.sn.hi = 1;  // sin may peak inside
    if (ea.cs.lo <= 0 && eb.cs.hi >= 0) t.sn.lo = -1;
    if (ea.sn.lo <= 0 && eb.sn.hi >= 0) t.cs.hi = 1;  // cos' = -sin: a peak where sin rises through 0
    if (ea.sn.hi >= 0 && eb.sn.lo <= 0) t.cs.lo = -1;
    return t;
  }
  DI sin_term(const Trig& t) const { return meet(t.sn * ic + t.cs * is, rho_range); }  // sin(w x + phi)
  DI cos_term(const Trig& t) const { return meet(t.cs * ic - t.sn * is, rho_range); }  // cos(w x + phi)
  DI q_at(const DI& x) const { return (ic2 * x + ic1) * x + ic0; }
  /// The range of the quadratic over [xa, xb]: its values at the ends, and at the vertex
  /// when the vertex's enclosure meets (xa, xb).
  DI q_range(double xa, double xb) const {
    DI r = dint::join(q_at(point(xa)), q_at(point(xb)));
    if (sc2 != 0 && vertex.hi > xa && vertex.lo < xb) r = dint::join(r, vertex_q);
    return r;
  }
  DI dq(const DI& x) const { return two_c2 * x + ic1; }
  DI gap_at(const DI& x, const Trig& t) const { return q_at(x) - ia * sin_term(t); }
  DI gap_at(double t) const { return gap_at(point(t), trig(t)); }
  DI slope(const DI& x, const Trig& t) const { return dq(x) - aw * cos_term(t); }
  DI bend(const Trig& t) const { return two_c2 + aw2 * sin_term(t); }
  DI derivative(int k, double xa, double xb) const {
    const Trig t = trig(xa, xb, trig(xa), trig(xb));
    if (k == 1) return slope(DI{xa, xb}, t);
    if (k == 2) return bend(t);
    if (k == 3) return aw3 * cos_term(t);
    return -(aw4 * sin_term(t));
  }
  /// Enclosures of the gap and its slope over [xa, xb] (Model::piece): centred forms about
  /// the midpoint intersected with the natural extensions. ta, tb: the trig at the ends.
  void piece(double xa, double xb, const Trig& ta, const Trig& tb, DI& gap, DI& slope_out) const {
    const DI x{xa, xb};
    const double m = dint::mid(x);
    const DI im = point(m);
    const DI xm = x - im;
    const Trig tm = trig(m);
    const Trig tx = trig(xa, xb, ta, tb);
    slope_out = meet(slope(x, tx), slope(im, tm) + bend(tx) * xm);
    const DI centred = gap_at(im, tm) + slope_out * xm;
    const DI natural = q_range(xa, xb) - ia * sin_term(tx);
    gap = meet(centred, natural);
  }
};

class FirstPass {
 public:
  FirstPass(const physics::WallGap<Rational>& g, const std::optional<Rational>& horizon, long max_pieces)
      : g_(g), m_(g), horizon_(horizon), max_pieces_(max_pieces) {
    if (horizon) horizon_up_ = enclose(*horizon).hi;
  }

  WallFirstPass run() {
    const Rational& c0 = g_.c0;
    const Rational& c1 = g_.c1;
    const Rational& c2 = g_.c2;
    const Rational& a = g_.amplitude;
    const Rational& w = g_.omega;
    const Rational& s = g_.sin_phase;
    const Rational& c = g_.cos_phase;
    // Exact derivatives at 0 (as in Search::run), the higher ones only for a gap <= 0 now.
    const Rational d0 = c0 - a * s;
    double t = 0;
    int sa;
    const double base_width = dint::mid(m_.period) / 16;
    if (!(base_width > 0) || !std::isfinite(base_width)) return unresolved();
    if (d0 > 0) {
      sa = 1;
    } else {
      const Rational aw = a * w, aw2 = aw * w, aw3 = aw2 * w;
      const Rational d[5] = {d0, c1 - aw * c, 2 * c2 + aw2 * s, aw3 * c, -(aw3 * w) * s};
      int k = 1;
      while (k < 4 && d[k] == 0) ++k;
      if (d[k] < 0) {
        WallFirstPass r;
        r.kind = Kind::contact_now;
        return r;
      }
      if (d[0] < 0) {
        sa = -1;
      } else {
        double b = base_width;
        for (;;) {
          ++pieces_;
          if (dint::sign(m_.derivative(k, t, b)) > 0 && dint::sign(m_.gap_at(b)) > 0) break;
          b = b / 2;
          if (b < min_width(t)) return unresolved();
        }
        t = b;
        sa = 1;
      }
    }
    armed_ = sa > 0;
    double stretch = t;  // the gap has had the sign sa on [stretch, t]
    double wd = base_width;
    DModel::Trig tt = m_.trig(t);  // the trig at t, carried from piece to piece
    for (;;) {
      if (pieces_ >= max_pieces_) return unresolved();
      if (horizon_ && t >= horizon_up_) return none(Rational(t), false);
      if (never(sa, t, stretch, tt)) return none(horizon_.value_or(Rational(0)), true);
      ++pieces_;
      double b = t + wd;
      DModel::Trig tb = m_.trig(b);
      DI gb = m_.gap_at(point(b), tb);
      if (dint::sign(gb) == 0) {
        b = t + wd * 0.6875;
        tb = m_.trig(b);
        gb = m_.gap_at(point(b), tb);
      }
      const int sb = dint::sign(gb);
      DI gap, slope;
      if (sb != 0) m_.piece(t, b, tt, tb, gap, slope);
      if (sb == 0 || (dint::sign(gap) == 0 && dint::sign(slope) == 0)) {
        wd = wd / 2;
        if (wd < min_width(t)) return unresolved();
        continue;
      }
      // The gap's enclosure holds both signs: the slope's has the certain sign (< 0).
      if (sa > 0 && sb < 0) return refine(t, b, slope);
      if (sb != sa) stretch = b;
      if (sb > 0) armed_ = true;
      t = b;
      tt = tb;
      sa = sb;
      if (wd < 1099511627776.0 * (t + 1)) wd = wd * 2;  // 2^40
    }
  }

 private:
  /// Pieces narrower than 2^-39 (t + period) (3/4 of double's 53 bits, as the MPFI search
  /// stops at 3/4 of its precision) are left to the MPFI search.
  double min_width(double t) const { return (t + dint::mid(m_.period)) * 0x1p-39; }

  WallFirstPass unresolved() const {
    WallFirstPass r;
    r.kind = Kind::unresolved;
    r.pieces = pieces_;
    return r;
  }
  WallFirstPass none(const Rational& to, bool never) const {
    WallFirstPass r;
    r.kind = Kind::none;
    r.searched_to = to;
    r.never = never;
    r.pieces = pieces_;
    return r;
  }

  /// Search::never in double intervals: each comparison of an exact value against an upper
  /// bound is made with the value's lower bound, so it holds for the exact value too.
  bool never(int sgn, double t, double stretch, const DModel::Trig& tt) const {
    if (sgn < 0 && armed_) return false;
    const DI it = point(t);
    const int fc2 = sgn * m_.sc2, fc1 = sgn * m_.sc1;
    const DI q = m_.q_at(it), dq = m_.dq(it);
    const DI fq = sgn > 0 ? q : -q, fdq = sgn > 0 ? dq : -dq;
    // Convex (concave) everywhere and rising (falling) here.
    const DI& bend = sgn > 0 ? m_.bend_down : m_.bend_up;
    if (bend.hi <= 0) {
      const DI sl = m_.slope(it, tt);
      if (sgn > 0 ? sl.lo >= 0 : sl.hi <= 0) return true;
    }
    // sign q' non-decreasing and above A w rho.
    if (fc2 >= 0 && fdq.lo > m_.awrho.hi) return true;
    // The band: sign q - A rho > 0 from t on.
    if (fq.lo > m_.arho.hi) {
      if (fc2 > 0 && fdq.lo >= 0) return true;
      if (fc2 == 0 && fc1 >= 0) return true;
    }
    if (fc2 > 0) {
      const DI fv = sgn > 0 ? m_.vertex_q : -m_.vertex_q;
      if (fv.lo > m_.arho.hi) return true;
    }
    // Periodicity: the sign held over a whole period from where sign q is non-decreasing.
    if (fc2 > 0 || (fc2 == 0 && fc1 >= 0)) {
      const double tv = fc2 > 0 ? m_.vertex_t.hi : 0;
      const double t0 = stretch < tv ? tv : stretch;
      if ((it - point(t0)).lo >= m_.period.hi) return true;
    }
    return false;
  }

  /// Search::refine in double: interval Newton steps on [lo, hi] (gap > 0 at lo, < 0 at hi,
  /// strictly decreasing: slope < 0 certain over it), bisection when they stall, until the
  /// bracket stops shrinking. The slope's enclosure over the last bracket goes with it.
  WallFirstPass refine(double lo, double hi, DI slope) {
    for (int iter = 0; iter < 4 * 53; ++iter) {
      if (!(hi - lo > 0x1p-52 * hi)) break;
      const DI x{lo, hi};
      const double m = dint::mid(x);
      if (!(lo < m && m < hi)) break;
      ++pieces_;
      const DI im = point(m);
      const DModel::Trig tm = m_.trig(m);
      const DModel::Trig tx = m_.trig(lo, hi, m_.trig(lo), m_.trig(hi));
      const DI gm = m_.gap_at(im, tm);
      const DI xm = x - im;
      // the slope over a sub-bracket lies in the slope's enclosure over the bracket
      const DI d = meet(slope, meet(m_.slope(x, tx), m_.slope(im, tm) + m_.bend(tx) * xm));
      double nlo = lo, nhi = hi;
      if (dint::sign(d) < 0) {
        slope = d;
        const DI y = meet(x, im - gm / d);
        nlo = y.lo;
        nhi = y.hi;
      }
      if (nhi - nlo > (hi - lo) / 2) {
        // Newton no longer halves the bracket: at double's floor (within 2^-30 of the root)
        // the Newton steps at the caller's precision take over; bisecting further here would
        // gain a bit a step.
        if (!(hi - lo > 0x1p-30 * hi)) break;
        const int sm = dint::sign(gm);
        if (sm == 0) break;
        if (sm > 0 && nlo < m) nlo = m;
        if (sm < 0 && m < nhi) nhi = m;
      }
      if (nlo == lo && nhi == hi) break;
      lo = nlo;
      hi = nhi;
    }
    WallFirstPass r;
    r.kind = Kind::bracket;
    r.lo = lo;
    r.hi = hi;
    r.slope_lo = slope.lo;
    r.slope_hi = slope.hi;
    r.pieces = pieces_;
    return r;
  }

  const physics::WallGap<Rational>& g_;
  DModel m_;
  std::optional<Rational> horizon_;
  double horizon_up_ = 0;
  long max_pieces_;
  long pieces_ = 0;
  bool armed_ = false;
};

}  // namespace

WallFirstPass wall_first_pass(const physics::WallGap<Rational>& g, const std::optional<Rational>& horizon,
                              long max_pieces) {
  if (std::fegetround() != FE_TONEAREST) return WallFirstPass{};  // unresolved
  return FirstPass(g, horizon, max_pieces).run();
}

std::pair<double, double> wall_slope_bounds(const physics::WallGap<Rational>& g, const Rational& t) {
  const DModel m(g);
  const DI x = enclose(t);
  const DI s = m.slope(x, m.trig(x.lo, x.hi, m.trig(x.lo), m.trig(x.hi)));
  return {s.lo, s.hi};
}

}  // namespace kinetri::verify
