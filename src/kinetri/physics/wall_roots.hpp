// First contact of a disc with a wall that moves sinusoidally along its normal, in T's own
// arithmetic (T floating: double, long double, float128, mpfr). The gap is
//   gap(t) = c0 + c1 t + c2 t^2 - A sin(omega t + phi),   t >= 0 the time since now,
// (the quadratic: the disc's distance to the wall's rest line under gravity; the sinusoid:
// the wall's displacement toward the disc), with sin(omega t + phi) = sin(omega t) c +
// cos(omega t) s for the phase's sine s and cosine c at now, which the engine computes in T.
// The search advances by steps that each prove the gap keeps its sign over the step for
// the exact function of the T inputs (every evaluation carries an error bound), so no
// crossing is skipped; the gap's bending |gap''| <= 2|c2| + A omega^2 bounds each step.
// docs/walls.md has the algorithm, the proofs and the rounding argument.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "kinetri/kinetic/certificates.hpp"
#include "kinetri/number/number_traits.hpp"
#include "kinetri/polynomial/roots.hpp"

namespace kinetri::physics {

/// gap(t) = c0 + c1 t + c2 t^2 - amplitude sin(omega t + phi), sin_phase = sin(phi),
/// cos_phase = cos(phi). amplitude >= 0, omega >= 0 (rad/s).
template <class T>
struct WallGap {
  T c0, c1, c2;
  T amplitude, omega, sin_phase, cos_phase;
};

template <class T>
struct WallSearch {
  std::optional<T> contact;  // time since now of the first contact, if found before searched_to
  T searched_to;             // the search proved there is no contact in [0, searched_to) (contact: ==
                             // *contact); +infinity if never
};

/// What a search cost (benchmarks, tests).
struct WallSearchStats {
  long evaluations = 0;  // points where the gap and its slope were evaluated (one sin, one cos each)
  long steps = 0;        // iterations of the search loop
};

/// Iterations per call before the search returns what it has proved (searched_to < the
/// horizon, no contact); the engine then searches again from there.
inline constexpr long kMaxWallSteps = 4096;

namespace detail {

template <class T>
constexpr void require_floating_wall() {
  using Tr = number::NumberTraits<T>;
  static_assert(!Tr::is_exact && !Tr::is_interval,
                "kinetri::physics::first_wall_contact runs in a floating T (double, long double, "
                "float128, mpfr); the certified version is verify/wall_roots_certified.hpp");
}

/// The neighbour of x in T toward +infinity (up) or -infinity.
template <class T>
T neighbour(const T& x, bool up) {
  if constexpr (std::is_same_v<T, number::Mpfr>) {
    T r = x;
    if (up) mpfr_nextabove(r.backend().data());
    else mpfr_nextbelow(r.backend().data());
    return r;
  } else if constexpr (std::is_same_v<T, number::Float128>) {
    return T(nextafterq(x.backend().value(), up ? HUGE_VALQ : -HUGE_VALQ));
  } else {
    return std::nextafter(x, up ? std::numeric_limits<T>::infinity() : -std::numeric_limits<T>::infinity());
  }
}

/// Constants of one search, each an upper bound where it bounds something (docs/walls.md,
/// "Bounds"). u is T's unit roundoff; up(x) = x (1 + 16u) turns a value computed with at
/// most 14 roundings of relative size u into an upper bound of the exact value.
template <class T>
struct WallModel {
  using Tr = number::NumberTraits<T>;
  T c0, c1, c2, two_c2, a, w, s, c;
  T u, eta, one_up, one_down;
  T rho1;                      // >= |s| + |c| (error bounds of sin and cos terms)
  T rho;                       // >= sqrt(s^2 + c^2) >= |sin(omega t) c + cos(omega t) s|
  T aw, aw2, aw3, aw4, aw5;    // A omega^k rounded (relative error <= k u (1 + u))
  T arho, awrho;               // >= A rho, A omega rho
  T m3, m4, m5;                // >= |gap'''|, |gap''''|, |gap'''''| everywhere
  T m_down, m_up;              // >= max(0, -gap''), max(0, gap'') everywhere
  T period;                    // >= 2 pi / omega

  explicit WallModel(const WallGap<T>& g)
      : c0(g.c0), c1(g.c1), c2(g.c2), two_c2(T(2) * g.c2), a(g.amplitude), w(g.omega),
        s(g.sin_phase), c(g.cos_phase) {
    u = polynomial::detail::unit_roundoff<T>();
    // Underflow adds at most half the smallest subnormal per operation; a few dozen of
    // those stay below the smallest normal number. MPFR's exponent range makes it moot.
    if constexpr (std::is_same_v<T, number::Mpfr>) eta = T(0);
    else eta = std::numeric_limits<T>::min();
    one_up = T(1) + T(16) * u;
    one_down = T(1) - T(16) * u;
    rho1 = up(T(Tr::abs(s) + Tr::abs(c)));
    rho = up(Tr::sqrt(T(s * s + c * c)));
    aw = a * w;
    aw2 = aw * w;
    aw3 = aw2 * w;
    aw4 = aw3 * w;
    aw5 = aw4 * w;
    arho = up(T(a * rho));
    awrho = up(T(aw * rho));
    m3 = up(T(aw3 * rho));
    m4 = up(T(aw4 * rho));
    m5 = up(T(aw5 * rho));
    const T bend = up(T(aw2 * rho));
    // fl(x - y) has the sign of x - y, so a non-positive result is exactly <= 0.
    const T down = bend - two_c2, upward = bend + two_c2;
    m_down = down > T(0) ? up(down) : T(0);
    m_up = upward > T(0) ? up(upward) : T(0);
    period = up(T(T(2) * Tr::pi() / w));
  }
  T up(const T& x) const { return x * one_up; }
};

/// The gap and its slope at a T value t >= 0, with bounds on the distance from the exact
/// values (exact inputs, exact t): |g - gap(t)| <= eg, |d1 - gap'(t)| <= e1. S and C are
/// sin and cos(omega t + phi) as computed, eS a bound on the error of each.
template <class T>
struct WallPoint {
  T t, S, C, eS;
  T q, eq, dq, edq;  // c0 + c1 t + c2 t^2 and its derivative
  T g, eg, d1, e1;
};

template <class T>
WallPoint<T> evaluate(const WallModel<T>& m, const T& t) {
  using Tr = number::NumberTraits<T>;
  WallPoint<T> p;
  p.t = t;
  const T x = m.w * t;
  const T sn = Tr::sin(x), cs = Tr::cos(x);
  p.S = sn * m.c + cs * m.s;
  p.C = cs * m.c - sn * m.s;
  // |x - omega t| <= u x (1 + 2u) moves sin and cos by as much; the library adds <= 4u
  // (assumed: 2 ulps of a value <= 1); the two products and the sum <= 2.01 u rho1.
  p.eS = m.rho1 * m.u * (T(2) * x + T(8));
  const T ac2 = Tr::abs(m.c2), ac1 = Tr::abs(m.c1);
  p.q = (m.c2 * t + m.c1) * t + m.c0;
  p.eq = T(10) * m.u * ((ac2 * t + ac1) * t + Tr::abs(m.c0)) + m.eta;  // Horner: gamma_4 sum
  p.dq = m.two_c2 * t + m.c1;
  p.edq = T(6) * m.u * (T(2) * ac2 * t + ac1) + m.eta;
  p.g = p.q - m.a * p.S;
  p.eg = p.eq + m.a * p.eS + T(2) * m.u * (m.a * m.rho1 + Tr::abs(p.g)) + m.eta;
  p.d1 = p.dq - m.aw * p.C;
  p.e1 = p.edq + m.aw * p.eS + T(4) * m.u * (m.aw * m.rho1 + Tr::abs(p.d1)) + m.eta;
  return p;
}

/// gap^(k)(t), k = 2, 3, 4, and a bound on its error: 2 c2 + A w^2 S, A w^3 C, -A w^4 S
/// (S' = w C, C' = -w S).
template <class T>
void higher_derivative(const WallModel<T>& m, const WallPoint<T>& p, int k, T& v, T& e) {
  using Tr = number::NumberTraits<T>;
  if (k == 2) {
    v = m.two_c2 + m.aw2 * p.S;
    e = m.aw2 * p.eS + T(6) * m.u * (m.aw2 * m.rho1 + Tr::abs(v)) + m.eta;
  } else if (k == 3) {
    v = m.aw3 * p.C;
    e = m.aw3 * p.eS + T(8) * m.u * m.aw3 * m.rho1 + m.eta;
  } else {
    v = -(m.aw4 * p.S);
    e = m.aw4 * p.eS + T(10) * m.u * m.aw4 * m.rho1 + m.eta;
  }
}

/// The quadratic alone at t (band checks): value, slope and their bounds.
template <class T>
void evaluate_quadratic(const WallModel<T>& m, const T& t, T& q, T& eq, T& dq, T& edq) {
  using Tr = number::NumberTraits<T>;
  const T ac2 = Tr::abs(m.c2), ac1 = Tr::abs(m.c1);
  q = (m.c2 * t + m.c1) * t + m.c0;
  eq = T(10) * m.u * ((ac2 * t + ac1) * t + Tr::abs(m.c0)) + m.eta;
  dq = m.two_c2 * t + m.c1;
  edq = T(6) * m.u * (T(2) * ac2 * t + ac1) + m.eta;
}

/// The largest step h (shrunk by 1 - 16u for the rounding of this computation) with
/// L + D h - M h^2 / 2 > 0 on [0, h): a lower bound of f(t + h) for f(t) >= L > 0,
/// f'(t) >= D and f'' >= -M. nullopt: no bound (M = 0 and D >= 0: f never returns to 0).
template <class T>
std::optional<T> safe_step(const WallModel<T>& m, const T& L, const T& D, const T& M) {
  using Tr = number::NumberTraits<T>;
  const T zero(0);
  T h;
  if (!(zero < M)) {
    if (!(D < zero)) return std::nullopt;
    h = L / -D;
  } else {
    const T disc = D * D + T(2) * M * L;
    if (Tr::is_finite(disc)) {
      const T r = Tr::sqrt(disc);
      // Both forms add positive terms only (no cancellation): relative error <= 6u.
      h = D < zero ? T(T(2) * L / (r - D)) : T((D + r) / M);
    } else {
      // Overflow-free lower bounds of the same root: sqrt(x + y) <= sqrt(x) + sqrt(y).
      const T root_l = Tr::sqrt(T(2) * L) / Tr::sqrt(M);
      if (D < zero) h = T(2) * L / (T(2) * -D + Tr::sqrt(M) * Tr::sqrt(T(2) * L));
      else h = root_l > T(D / M) ? root_l : T(D / M);
    }
  }
  h = h * m.one_down;
  if (!(h >= zero)) h = zero;  // NaN only from magnitudes near T's overflow: no step
  return h;
}

/// A T value tn >= t with tn - t <= h (exactly), as large as T allows: fl(t + h), moved
/// one ulp down when it rounded past t + h. When tn <= 2t, tn - t is exact (Sterbenz);
/// otherwise h > t (1 - 2u) and the rounding u (t + h) < 2.1 u h is inside the 16u margin
/// the step was shrunk by. tn == t: no progress possible in T.
template <class T>
T advance(const T& t, const T& h) {
  T tn = t + h;
  if (tn <= T(2) * t && tn - t > h) tn = neighbour(tn, false);
  return tn;
}

/// Direction of the gap just after a point where its value is uncertain: the sign of the
/// first derivative (order 1..4, or 1 only) that T evaluates with a certain sign, and the
/// margin by which it is certain (a lower bound of |gap^(k)(t)|). sign 0: none is.
template <class T>
struct Direction {
  int sign = 0;
  int order = 0;
  T margin;
};

template <class T>
Direction<T> direction(const WallModel<T>& m, const WallPoint<T>& p, bool full_chain) {
  Direction<T> d;
  if (p.d1 > p.e1) return {1, 1, T(p.d1 - p.e1)};
  if (-p.d1 > p.e1) return {-1, 1, T(-p.d1 - p.e1)};
  if (!full_chain) return d;
  for (int k = 2; k <= 4; ++k) {
    T v, e;
    higher_derivative(m, p, k, v, e);
    if (v > e) return {1, k, T(v - e)};
    if (-v > e) return {-1, k, T(-v - e)};
  }
  return d;
}

/// One side of the search: proving gap > 0 (sign +1, the gap open) or gap < 0 (sign -1,
/// the disc inside the wall, waiting for the gap to reopen). f = sign * gap has the same
/// form with the quadratic negated, so both sides share the code.
template <class T>
struct WallSide {
  int sign;
  T bend;              // >= max(0, -f'') everywhere: m_down for +1, m_up for -1
  bool periodic;       // sign * q non-decreasing on [tv, infinity)
  T tv;
  bool band_done = false;
  bool band_forever = false;   // sign * q - A rho > 0 for every t (verified)
  std::optional<T> band_end;   // sign * q - A rho > 0 at band_end, verified (compute_band)
};

template <class T>
WallSide<T> make_side(const WallModel<T>& m, int sign) {
  WallSide<T> sd;
  sd.sign = sign;
  sd.bend = sign > 0 ? m.m_down : m.m_up;
  const T fc2 = sign > 0 ? m.c2 : T(-m.c2), fc1 = sign > 0 ? m.c1 : T(-m.c1);
  const T zero(0);
  sd.periodic = false;
  sd.tv = zero;
  if (zero < fc2) {
    sd.periodic = true;
    const T v = -m.c1 / m.two_c2;  // the vertex: same for both signs
    sd.tv = zero < v ? m.up(v) : zero;
  } else if (fc2 == zero && !(fc1 < zero)) {
    sd.periodic = true;
  }
  return sd;
}

}  // namespace detail

/// A time tau >= 0 before which the gap certainly stays positive because the quadratic
/// stays above the wall's reach (c0 + c1 t + c2 t^2 > A sqrt(s^2 + c^2) on [0, tau)), from
/// the closed-form roots of that quadratic, verified with error bounds at tau. No sin or
/// cos: a cheap early-out for the engine (a full search is due at tau). 0 when the
/// quadratic is not certainly above A at 0; +infinity when it stays above forever.
template <class T>
T no_wall_contact_before(const WallGap<T>& g);

/// The first contact time of a disc with the moving wall (header comment; docs/walls.md):
/// - gap(0) > 0 (certainly, with T's error bound): the first t > 0 where the gap goes from
///   > 0 to <= 0 and below; a touch where the gap returns positive (even root) is none.
/// - gap(0) <= 0 within rounding (touching or overlapping) and approaching (the first
///   derivative of the gap, of order 1..4, that T sees with a certain sign is negative,
///   or none is certain): 0. Receding: the first closing after the gap reopens.
/// - Where T cannot tell the gap's sign later on (a near graze, or the gap near zero
///   while reopening), the gap is taken as closing unless it certainly rises: the answer
///   is then that point, at which the exact gap is within twice T's error bound of 0.
/// From an open start the exact gap is > 0 on [0, contact): a reported contact is never
/// later than the exact first crossing, but by one ulp when the steps fall below T's
/// resolution (docs/walls.md, "Guarantee").
/// amplitude == 0, omega == 0 or sin_phase == cos_phase == 0: the static quadratic,
/// kinetic::wall_contact_time(c0 - A s, c1, c2) (c0 - A s rounded once when omega == 0),
/// bit for bit. Searches [0, horizon] (horizon >= 0, may be +infinity); a contact found
/// beyond the horizon by the same step is reported; without a contact searched_to is >=
/// the horizon, or smaller after kMaxWallSteps iterations. Throws std::invalid_argument
/// for NaN or infinite coefficients, a negative amplitude, omega or horizon.
template <class T>
WallSearch<T> first_wall_contact(const WallGap<T>& g, const T& horizon, WallSearchStats& stats);

template <class T>
WallSearch<T> first_wall_contact(const WallGap<T>& g, const T& horizon) {
  WallSearchStats stats;
  return first_wall_contact(g, horizon, stats);
}

namespace detail {

template <class T>
void validate_wall_gap(const WallGap<T>& g, const T& horizon) {
  using Tr = number::NumberTraits<T>;
  const T zero(0);
  for (const T* x : {&g.c0, &g.c1, &g.c2, &g.amplitude, &g.omega, &g.sin_phase, &g.cos_phase})
    if (!Tr::is_finite(*x))
      throw std::invalid_argument("kinetri::physics::first_wall_contact: a coefficient is not finite");
  if (g.amplitude < zero || g.omega < zero)
    throw std::invalid_argument("kinetri::physics::first_wall_contact: amplitude and omega must be >= 0");
  if (!(horizon >= zero))
    throw std::invalid_argument("kinetri::physics::first_wall_contact: the horizon must be >= 0");
}

template <class T>
bool is_static(const WallGap<T>& g) {
  const T zero(0);
  return g.amplitude == zero || g.omega == zero || (g.sin_phase == zero && g.cos_phase == zero);
}

/// The search (docs/walls.md, "Algorithm"): states open (gap > 0 certain), closed (gap < 0
/// certain) and near (T cannot tell the sign); `armed` once the gap has been open.
template <class T>
class WallSearcher {
 public:
  using Tr = number::NumberTraits<T>;

  WallSearcher(const WallGap<T>& g, const T& horizon, WallSearchStats& stats)
      : m_(g), horizon_(horizon), stats_(stats), pos_(make_side(m_, 1)), neg_(make_side(m_, -1)) {}

  WallSearch<T> run() {
    const T zero(0);
    WallPoint<T> p = eval(zero);
    State state = State::open;
    bool armed = false;
    if (p.g > p.eg) {
      state = State::open;
      armed = true;
    } else {
      // Touching or overlapping at now: approaching (or undecidable) collides now.
      const Direction<T> d = direction(m_, p, true);
      if (d.sign <= 0) return contact(zero);
      state = -p.g > p.eg ? State::closed : State::near;
    }
    stretch_ = zero;
    for (long iter = 0; iter < kMaxWallSteps; ++iter) {
      ++stats_.steps;
      const T t = p.t;
      if (!(t < horizon_)) return none(t);
      if (state == State::open || state == State::closed) {
        WallSide<T>& sd = state == State::open ? pos_ : neg_;
        const bool is_open = state == State::open;
        if (never(sd, p)) return none(inf());
        if (const std::optional<T> b = band_jump(sd, p)) {
          p = eval(*b);
          if (!certain(sd, p)) state = State::near;  // the gap is > 0 (< 0) there: armed stays
          continue;
        }
        const T L = is_open ? T(p.g - p.eg) : T(-p.g - p.eg);
        // Within twice the error bound of zero, safe steps would only creep towards the
        // edge of certainty (a Zeno sequence that ran out of steps 1e-17 s after an
        // overlap by round-off): decide there as near zero instead.
        if (!(p.eg < L)) {
          state = State::near;
          continue;
        }
        const T D = is_open ? T(p.d1 - p.e1) : T(-p.d1 - p.e1);
        const std::optional<T> h = safe_step(m_, L, D, sd.bend);
        if (!h) return none(inf());  // f convex with f' >= 0: keeps its sign forever
        const T tn = advance(t, *h);
        if (!Tr::is_finite(tn)) return none(std::numeric_limits<T>::max());
        if (!(t < tn)) {
          // No T value between t and the step's end: the next T value, if the chord bound
          // min(f(t), f(t+)) - bend w^2 / 8 > 0 proves the ulp interval.
          const T tp = neighbour(t, true);
          const WallPoint<T> pp = eval(tp);
          const T wid = tp - t;
          const T z = m_.up(T(sd.bend * wid * wid / T(8)));
          const bool proven = margin(sd, p) > m_.up(T(p.eg + z)) && margin(sd, pp) > m_.up(T(pp.eg + z));
          p = pp;
          if (proven) continue;
          if (is_open) return contact(tp);  // the crossing lies in (t, tp]
          state = State::near;              // closed: a reopening within an ulp is not seen
          continue;
        }
        p = eval(tn);
        // f > 0 exactly at tn (tn is inside the step), so T sees it certain or near zero.
        if (!certain(sd, p)) state = State::near;
        continue;
      }
      // Near zero: T cannot tell the gap's sign at t. Armed, the gap is > 0 here exactly
      // (it was open just before) and only a certain first-order rise continues; not
      // armed (touching at now, or after the disc was inside the wall) the first certain
      // derivative decides. Closing or undecidable: collide now, the earliest answer (a
      // reopening too small for T to see is taken as real, so no closing after it is lost).
      const Direction<T> d = direction(m_, p, !armed);
      if (d.sign <= 0) return contact(t);
      // gap^(k) >= margin - r h > 0 on [t, t + margin / r): the gap rises (for k >= 2 after
      // a dip of depth <= sum_j e_j h0^j / j!, docs/walls.md, "Near zero").
      const T r = d.order == 1 ? pos_.bend : d.order == 2 ? m_.m3 : d.order == 3 ? m_.m4 : m_.m5;
      if (!(T(0) < r)) return none(inf());  // order 1, convex: rises forever, never closes
      T tn = advance(t, T(d.margin / r * m_.one_down));
      if (!Tr::is_finite(tn)) return none(std::numeric_limits<T>::max());
      if (!(t < tn)) {
        if (armed) return contact(t);
        tn = neighbour(t, true);
      }
      p = eval(tn);
      if (p.g > p.eg) {
        if (!armed) stretch_ = p.t;
        armed = true;
        state = State::open;
      } else if (-p.g > p.eg) {
        if (armed) return contact(t);  // cannot happen after a certain rise: be safe
        state = State::closed;
        stretch_ = p.t;
      }
    }
    return none(p.t);
  }

  /// no_wall_contact_before: the band of the open side that contains t = 0, verified.
  T band_from_zero() {
    const T zero(0);
    T q, eq, dq, edq;
    evaluate_quadratic(m_, zero, q, eq, dq, edq);
    if (!(q > m_.up(T(eq + m_.arho)))) return zero;
    if (zero < m_.c2 && dq >= edq) return inf();             // convex and rising from 0
    if (m_.c2 == zero && !(m_.c1 < zero)) return inf();      // linear, not falling
    compute_band(pos_);
    if (pos_.band_forever) return inf();
    return pos_.band_end ? *pos_.band_end : zero;
  }

 private:
  enum class State { open, closed, near };

  static T inf() { return std::numeric_limits<T>::infinity(); }
  WallSearch<T> contact(const T& t) const { return WallSearch<T>{t, t}; }
  WallSearch<T> none(const T& t) const { return WallSearch<T>{std::nullopt, t}; }

  WallPoint<T> eval(const T& t) {
    ++stats_.evaluations;
    return evaluate(m_, t);
  }

  /// sign * gap as computed (its error bound is p.eg).
  static T margin(const WallSide<T>& sd, const WallPoint<T>& p) { return sd.sign > 0 ? p.g : T(-p.g); }
  static bool certain(const WallSide<T>& sd, const WallPoint<T>& p) { return margin(sd, p) > p.eg; }

  /// Proofs that f = sign * gap (> 0 at p) never returns to 0 (docs/walls.md, "Never").
  bool never(WallSide<T>& sd, const WallPoint<T>& p) {
    const T zero(0);
    const bool plus = sd.sign > 0;
    const T fc2 = plus ? m_.c2 : T(-m_.c2);
    const T fdq = plus ? p.dq : T(-p.dq);
    // f'' >= 0 everywhere and f' >= 0 here.
    if (!(zero < sd.bend) && (plus ? p.d1 : T(-p.d1)) >= p.e1) return true;
    // sign q' non-decreasing and above A omega rho: f' > 0 from here on.
    if (!(fc2 < zero) && fdq > m_.up(T(p.edq + m_.awrho))) return true;
    // The band sign q - A rho > 0 from here on.
    if (sd.band_done && sd.band_forever) return true;
    const T fq = plus ? p.q : T(-p.q);
    if (fq > m_.up(T(p.eq + m_.arho))) {
      if (zero < fc2 && fdq >= p.edq) return true;
      if (fc2 == zero && !((plus ? m_.c1 : T(-m_.c1)) < zero)) return true;
    }
    // Periodicity: f > 0 over a whole period from tv on, with sign q non-decreasing there.
    if (sd.periodic) {
      const T t0 = stretch_ < sd.tv ? sd.tv : stretch_;
      if (m_.up(T(t0 + m_.period)) <= p.t) return true;
    }
    return false;
  }

  /// The end b > t of the band sign q - A rho > 0 containing t, when T verifies it
  /// (docs/walls.md, "Band"): f > 0 on [t, b] without evaluating the sinusoid.
  std::optional<T> band_jump(WallSide<T>& sd, const WallPoint<T>& p) {
    const bool plus = sd.sign > 0;
    const T fq = plus ? p.q : T(-p.q);
    if (!(fq > m_.up(T(p.eq + m_.arho)))) return std::nullopt;
    if (!sd.band_done) compute_band(sd);
    if (sd.band_end && p.t < *sd.band_end) return sd.band_end;
    return std::nullopt;
  }

  /// Q(t) = sign q(t) - A rho: candidate end from the closed-form roots, then verified.
  void compute_band(WallSide<T>& sd) {
    sd.band_done = true;
    const T zero(0);
    const bool plus = sd.sign > 0;
    const T a = plus ? m_.c2 : T(-m_.c2), b = plus ? m_.c1 : T(-m_.c1);
    const T cc = (plus ? m_.c0 : T(-m_.c0)) - m_.arho;
    std::optional<T> root;
    if (a == zero) {
      if (b < zero) root = T(cc / -b);
    } else {
      const T disc = b * b - T(4) * a * cc;
      if (!(zero < disc)) {
        if (zero < a) sd.band_forever = convex_band_positive(sd, T(-b / (T(2) * a)));
        return;
      }
      const T sq = Tr::sqrt(disc);
      const T qq = b < zero ? T((sq - b) / T(2)) : T(-(b + sq) / T(2));
      T r1 = qq / a, r2 = cc / qq;
      if (r2 < r1) std::swap(r1, r2);
      root = zero < a ? r1 : r2;
    }
    if (!root || !(zero < *root) || !Tr::is_finite(*root)) return;
    for (int shrink : {24, 8}) {
      const T bnd = *root - polynomial::detail::scale_pow2(*root, -shrink);
      if (band_holds(sd, bnd)) {
        sd.band_end = bnd;
        return;
      }
    }
  }

  /// Q(b) > 0 certainly, and Q'(b) < 0 certainly when Q is convex (then Q decreases up to b).
  bool band_holds(const WallSide<T>& sd, const T& b) {
    T q, eq, dq, edq;
    evaluate_quadratic(m_, b, q, eq, dq, edq);
    const bool plus = sd.sign > 0;
    const T fq = plus ? q : T(-q), fdq = plus ? dq : T(-dq), fc2 = plus ? m_.c2 : T(-m_.c2);
    if (!(fq > m_.up(T(eq + m_.arho)))) return false;
    if (T(0) < fc2 && !(-fdq > edq)) return false;
    return true;
  }

  /// Convex Q with no certain real root: Q(t) >= Q(v) - Q'(v)^2 / (4a) > 0 for all t.
  bool convex_band_positive(const WallSide<T>& sd, const T& v) {
    if (!Tr::is_finite(v)) return false;
    T q, eq, dq, edq;
    evaluate_quadratic(m_, v, q, eq, dq, edq);
    const bool plus = sd.sign > 0;
    const T fq = plus ? q : T(-q), a = plus ? m_.c2 : T(-m_.c2);
    const T slope = Tr::abs(dq) + edq;
    const T y = m_.up(T(slope * slope / (T(4) * a)));
    return fq > m_.up(T(eq + m_.arho + y));
  }

  WallModel<T> m_;
  T horizon_;
  WallSearchStats& stats_;
  WallSide<T> pos_, neg_;
  T stretch_;  // start of the current stretch over which f > 0 has been proven
};

}  // namespace detail

template <class T>
WallSearch<T> first_wall_contact(const WallGap<T>& g, const T& horizon, WallSearchStats& stats) {
  detail::require_floating_wall<T>();
  detail::validate_wall_gap(g, horizon);
  if (detail::is_static(g)) {
    // The wall rests at A sin(phi) = A s: the engine's static quadratic, bit for bit.
    const T c0 = g.omega == T(0) ? T(g.c0 - g.amplitude * g.sin_phase) : g.c0;
    const std::optional<T> t = kinetic::wall_contact_time(c0, g.c1, g.c2);
    if (!t) return WallSearch<T>{std::nullopt, std::numeric_limits<T>::infinity()};
    return WallSearch<T>{t, *t};
  }
  return detail::WallSearcher<T>(g, horizon, stats).run();
}

template <class T>
T no_wall_contact_before(const WallGap<T>& g) {
  detail::require_floating_wall<T>();
  WallSearchStats stats;
  detail::WallSearcher<T> searcher(g, std::numeric_limits<T>::infinity(), stats);
  return searcher.band_from_zero();
}

#define KINETRI_PHYSICS_WALL_ROOTS_EXTERN(T)                                                          \
  extern template WallSearch<T> first_wall_contact<T>(const WallGap<T>&, const T&, WallSearchStats&); \
  extern template T no_wall_contact_before<T>(const WallGap<T>&);
KINETRI_PHYSICS_WALL_ROOTS_EXTERN(double)
KINETRI_PHYSICS_WALL_ROOTS_EXTERN(long double)
KINETRI_PHYSICS_WALL_ROOTS_EXTERN(number::Float128)
KINETRI_PHYSICS_WALL_ROOTS_EXTERN(number::Mpfr)
#undef KINETRI_PHYSICS_WALL_ROOTS_EXTERN

}  // namespace kinetri::physics
