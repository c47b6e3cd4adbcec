// ShadowVerifier<T> member definitions; included by the per-type instantiation files
// (shadow_verifier_<type>.cpp).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <type_traits>

#include "kinetri/kinetic/engine_inspector.hpp"
#include "kinetri/polynomial/certificates.hpp"
#include "verify/filter.hpp"
#include "verify/periodic_checks.hpp"
#include "verify/shadow_verifier.hpp"
#include "verify/slot_check.hpp"
#include "verify/state_checks.hpp"
#include "verify/wall_roots_certified.hpp"
#include "verify/wall_roots_first_pass.hpp"

namespace kinetri::verify {

using kinetic::EventKind;
using triangulation::HalfEdge;
using triangulation::kInfinite;
using triangulation::VertexId;

namespace shadow_detail {

/// A disc on its exact trajectory at the verifier's now.
struct ExactDisc {
  Dyadic x, y, vx, vy, r;
};

/// What a slot's certificates are built from, copied at the time it was checked: the
/// kind of holder, its discs in their roles, and their motions, so the exact components
/// can be built later (lazily, for the algebraic kernel) after the engine moved on.
template <class T>
struct SlotInput {
  enum class Type : std::uint8_t { power, hull_edge, spoke, pair, wall } type = Type::pair;
  bool just_flipped = false;
  std::uint8_t n = 0;
  VertexId ids[4] = {0, 0, 0, 0};
  kinetic::Motion<T> m[4];
  T r[4];
  T now;
  triangulation::Cell cell[4];  // periodic: each disc's image, in periods (exact shifts)
};

/// What is kept of a live slot beyond its enclosure: the input (exact components are
/// built from it when the kernel needs them), the claim that was checked, and the exact
/// event time once the kernel computed it.
template <class T>
struct Detail {
  SlotInput<T> input;
  Claim::Type claim_type = Claim::Type::none;
  EventKind claim_kind = EventKind::flip;
  std::uint32_t claim_data = 0;
  T claim_t;
  std::optional<ExactTime> exact;
  std::vector<Component> comps;
  bool comps_ready = false;
  // Certified mode: the exact time the semantics start from when it is not input.now
  // (the exact time of the event that rescheduled the slot).
  std::optional<ExactTime> from;
  // Moving walls (absolute times, MPFI enclosures): the queued moving wall's first contact,
  // and the slot's event when it is a moving-wall contact (not algebraic: only enclosed).
  std::optional<std::pair<Rational, Rational>> own, enclosure;
};

/// An event just applied whose exact time may lie after the clock (certified mode: the
/// clock is the lower end of its enclosure): doubles lo <= F <= hi, and F itself, known
/// or computed on demand from the popped slot's input.
template <class T>
struct Applied {
  double lo = 0, hi = 0;
  std::optional<ExactTime> exact;
  SlotInput<T> input;
  std::optional<ExactTime> input_from;
  EventKind kind = EventKind::flip;
  std::uint32_t data = 0;
};

/// The shadow schedule's entry of one slot: its exact event (exists, kind, and doubles
/// lo <= time <= hi; hi = inf when only a lower bound is known: a recheck whose claim
/// held). Small, since there is one per slot; the rest lives in `d` for live slots.
template <class T>
struct Shadow {
  bool live = false, exists = false, bounded_below = false, passed = false, unverified = false;
  bool in_order = false, has_error = false;
  bool undecided = false;  // an order comparison with it was undecided (counted once)
  EventKind kind = EventKind::flip;
  std::uint32_t data = 0;
  double lo = 0, hi = 0;
  double error = 0;  // the claim's root error (checked), for when it is popped
  int error_class = 0;
  std::unique_ptr<Detail<T>> d;
};

inline const char* class_name(int c) { return c == 0 ? "flip/hull" : c == 1 ? "disc_disc" : "disc_wall"; }

}  // namespace shadow_detail

template <class T>
struct ShadowVerifier<T>::State {
  using Insp = kinetic::EngineInspector<T>;
  using Traits = number::NumberTraits<T>;
  using Shadow = shadow_detail::Shadow<T>;
  using DetailT = shadow_detail::Detail<T>;
  using Input = shadow_detail::SlotInput<T>;
  using ExactDisc = shadow_detail::ExactDisc;
  using AppliedT = shadow_detail::Applied<T>;

  kinetic::Engine<T>& engine;
  VerifyOptions opt;
  FaultHook<T> hook;
  VerifyReport rep;
  WorstList worst;
  std::vector<std::uint32_t> log;
  std::vector<Shadow> shadow;
  std::set<std::pair<double, std::uint32_t>> order;
  std::vector<ExactDisc> discs;
  std::vector<std::uint64_t> disc_stamp;
  std::uint64_t stamp = 1;
  T now_t;
  Dyadic now_d;
  Dyadic gx_half, gy_half;
  bool static_wall[4] = {true, true, true, true};
  MovingWallMotion motion[4];
  // The walls that exist: all four in the walled box, none on the torus, two on a cylinder
  // (the walled direction's; the engine's schedule_wall loops over the same).
  bool wall_exists[4] = {true, true, true, true};
  triangulation::Cell padded;  // a cylinder's walled direction ({0, 1} periodic in x); {0, 0} otherwise
  Dyadic e0, d0, w0;              // the exact ledger at the start
  std::uint64_t event_index = 0;  // the event being processed (1-based), 0 at the start
  std::uint64_t last_hooked = 0;
  bool oracle_due = false;
  // Certified mode: the event being applied (from check_pop), and the events applied
  // whose enclosure reaches past the clock (a state check must come after their exact
  // times).
  std::optional<AppliedT> applied;
  struct PopError {
    int cls;
    double error;
    EventKind kind;
    T queued;
    std::vector<std::uint32_t> discs;
    std::string seam;  // periodic: the images' note (across(s)), empty otherwise
  };
  std::optional<PopError> pop_error;

  /// The popped event's root error, for the time `used` the step applied.
  void account_pop_error(const T& used) {
    if (!pop_error) return;
    double err = pop_error->error;
    if (!(used == pop_error->queued) && applied) err = relative_error(to_dyadic(used), applied_exact(*applied));
    RootStats& st = stats(pop_error->cls);
    ++st.checked;
    st.max_rel_error = std::max(st.max_rel_error, err);
    if (err > worst.error_threshold())
      find(kinetic::to_string(pop_error->kind), pop_error->discs,
           std::string("root error of a ") + kinetic::to_string(pop_error->kind) + " time (relative, upper bound)" +
               pop_error->seam,
           err, false);
    pop_error.reset();
  }
  std::vector<AppliedT> pending;
  bool deferred_last = false;  // the last state_check was moved for an applied event's exact time
  double seconds = 0;
  std::uint64_t since_oracle = 0;
  triangulation::Cell flip_diagonal;  // periodic: the offset of the diagonal the popped flip makes

  State(kinetic::Engine<T>& e, const VerifyOptions& o) : engine(e), opt(o), worst(o.worst) {
    const std::size_t n = e.size();
    discs.resize(n);
    disc_stamp.assign(n, 0);
    shadow.resize(Insp::queue(e).slots());
    gx_half = to_dyadic(Insp::gravity(e).x) * Dyadic(0.5);
    gy_half = to_dyadic(Insp::gravity(e).y) * Dyadic(0.5);
    for (std::uint32_t k = 0; k < 4; ++k) {
      // Static as the engine simulates it (schedule_wall, wall_offset): no amplitude or no
      // frequency; with f = 0 the wall rests on its line whatever A and the phase (the
      // scene format's rule, Oscillation::active).
      static_wall[k] = number::sign_of(Insp::wall_amplitude(e, k)) == Sign::zero ||
                       number::sign_of(Insp::wall_omega(e, k)) == Sign::zero;
      wall_exists[k] = !(k < 2 ? e.periodic_x() : e.periodic_y());
      motion[k] = {!static_wall[k] && wall_exists[k], to_rational(to_dyadic(Insp::wall_amplitude(e, k))),
                   to_rational(to_dyadic(Insp::wall_omega(e, k))), to_rational(to_dyadic(Insp::wall_phase(e, k)))};
    }
    for (std::uint32_t k = 0; k < 4; ++k) rep.moving_walls.present = rep.moving_walls.present || motion[k].moving;
    if (e.periodic_x() != e.periodic_y())
      padded = e.periodic_x() ? triangulation::Cell{0, 1} : triangulation::Cell{1, 0};
    if (!(static_wall[0] && static_wall[1] && static_wall[2] && static_wall[3]))
      rep.wall_note =
          "moving walls: each contact time is checked against an MPFI enclosure of the first contact "
          "(verify/wall_roots_certified) for the exact disc state, with the wall's phase sine and cosine "
          "at the clock as the engine computed them; moving_unchecked counts those the enclosure could "
          "not decide; the order of moving-wall events, the queue's claims on moving walls and overlaps "
          "with moving walls are checked against the same enclosures (moving_walls: what they could not "
          "decide is counted there)";
    rep.discs = n;
    rep.number = e.certified() ? "certified" : Traits::name();
    refresh_now();
    e0 = exact_energy();
    d0 = to_dyadic(Insp::dissipated(e));
    w0 = to_dyadic(Insp::wall_work(e));
  }

  // --- exact state ---
  void refresh_now() {
    now_t = engine.now();
    now_d = to_dyadic(now_t);
    ++stamp;
  }
  const ExactDisc& disc(VertexId v) {
    if (disc_stamp[v] == stamp) return discs[v];
    const kinetic::Motion<T>& m = Insp::motions(engine)[v];
    const Dyadic dt = now_d - to_dyadic(m.t_ref);
    const Dyadic vx = to_dyadic(m.vx), vy = to_dyadic(m.vy);
    const Dyadic dt2 = dt * dt;
    ExactDisc& d = discs[v];
    d.x = to_dyadic(m.x) + vx * dt + gx_half * dt2;
    d.y = to_dyadic(m.y) + vy * dt + gy_half * dt2;
    d.vx = vx + Dyadic(2.0) * gx_half * dt;
    d.vy = vy + Dyadic(2.0) * gy_half * dt;
    d.r = to_dyadic(Insp::radii(engine)[v]);
    disc_stamp[v] = stamp;
    return d;
  }
  Dyadic exact_energy() {
    Dyadic sum(0.0);
    const auto& m = Insp::masses(engine);
    const auto& w = Insp::spins(engine);
    for (VertexId i = 0; i < engine.size(); ++i) {
      const ExactDisc& d = disc(i);
      const Dyadic mi = to_dyadic(m[i]), wi = to_dyadic(w[i]);
      sum = sum + mi * (Dyadic(0.5) * (d.vx * d.vx + d.vy * d.vy) + Dyadic(0.25) * d.r * d.r * wi * wi) -
            mi * Dyadic(2.0) * (gx_half * d.x + gy_half * d.y);
    }
    return sum;
  }

  // --- findings ---
  std::string command(std::uint64_t index) const {
    return opt.command + " --max-events " + std::to_string(index);
  }
  void find(const std::string& kind, std::vector<std::uint32_t> who, const std::string& what, double value,
            bool violation) {
    Finding f;
    f.event = event_index;
    f.time = Traits::to_double(now_t);
    f.kind = kind;
    f.discs = std::move(who);
    f.what = what;
    f.value = value;
    f.violation = violation;
    f.command = command(event_index);
    worst.add(std::move(f));
  }
  RootStats& stats(int cls) {
    return cls == 0 ? rep.flip_roots : cls == 1 ? rep.collision_times : rep.wall_times;
  }

  // --- slots ---
  bool has_moving_wall() const { return !(static_wall[0] && static_wall[1] && static_wall[2] && static_wall[3]); }
  bool edge_slot_live(std::uint32_t s) const {
    const triangulation::Tds& tds = engine.tds();
    return triangulation::face_of(s) < tds.face_capacity() && tds.face_alive(triangulation::face_of(s)) &&
           s < tds.twin(s);
  }
  bool is_wall_slot(std::uint32_t s) const { return s >= Insp::wall_slot0(engine); }
  /// Whether there are walls: not on the torus (a cylinder has two).
  bool has_walls() const { return !engine.periodic() || engine.periodic_x() != engine.periodic_y(); }
  /// Whether the slot holds a certificate (on the torus the wall slots hold none).
  bool slot_live(std::uint32_t s) const {
    return is_wall_slot(s) ? has_walls() : !Insp::triangulated(engine) || edge_slot_live(s);
  }

  /// For findings on the torus: " (across the seam: ...)" when the slot's certificate
  /// reads a shifted image, naming the images' cells (u's is 0); else empty.
  std::string across(std::uint32_t s) const {
    if (!engine.periodic() || is_wall_slot(s) || !edge_slot_live(s)) return "";
    triangulation::Cell q[4];
    triangulation::quad_cells(engine.tds(), engine.corner_cells(), s, q);
    if (q[1] == triangulation::Cell{} && q[2] == triangulation::Cell{} && q[3] == triangulation::Cell{})
      return "";
    std::ostringstream out;
    out << " (across the seam: images in cells";
    for (int k = 1; k < 4; ++k) out << " (" << q[k].x << ", " << q[k].y << ")";
    out << ")";
    return out.str();
  }

  /// The discs a slot's certificates read (for findings).
  std::vector<std::uint32_t> slot_discs(std::uint32_t s) const {
    if (is_wall_slot(s)) return {s - Insp::wall_slot0(engine)};
    if (!Insp::triangulated(engine)) {
      const auto& p = Insp::pairs(engine)[s];
      return {p.first, p.second};
    }
    std::vector<std::uint32_t> out;
    if (!edge_slot_live(s)) return out;
    const triangulation::Tds& tds = engine.tds();
    for (VertexId v : {tds.origin(s), tds.target(s), tds.apex(s), tds.apex(tds.twin(s))})
      if (v != kInfinite) out.push_back(v);
    return out;
  }

  /// The gap of disc i (exact state at now) to moving wall k as a function of the time
  /// since now (docs/walls.md); the wall's phase sine and cosine at now are the ones the
  /// engine computes in T, an input like the disc's doubles.
  physics::WallGap<number::Rational> moving_gap(VertexId i, std::uint32_t k) {
    using number::Rational;
    const ExactDisc& d = disc(i);
    // Only wall k's row of {x - r, vx, gx/2}, {W - r - x, -vx, -gx/2}, {y - r, ...}, {H - r - y, ...}
    // (the conversions to rationals were a tenth of a moving-wall check).
    const bool vertical = k >= 2;
    const Rational p = to_rational(vertical ? d.y : d.x), v = to_rational(vertical ? d.vy : d.vx);
    const Rational r = to_rational(d.r), gh = to_rational(vertical ? gy_half : gx_half);
    Rational c[3];
    if (k % 2 == 0) {
      c[0] = p - r;
      c[1] = v;
      c[2] = gh;
    } else {
      const Rational side = to_rational(to_dyadic(vertical ? Insp::height(engine) : Insp::width(engine)));
      c[0] = side - r - p;
      c[1] = -v;
      c[2] = -gh;
    }
    using std::cos;
    using std::sin;
    const T theta = Insp::wall_omega(engine, k) * now_t + Insp::wall_phase(engine, k);
    const T toward = k % 2 == 0 ? T(1) : T(-1);
    const T sn = toward * T(sin(theta)), cs = toward * T(cos(theta));
    return {c[0],
            c[1],
            c[2],
            to_rational(to_dyadic(Insp::wall_amplitude(engine, k))),
            to_rational(to_dyadic(Insp::wall_omega(engine, k))),
            to_rational(to_dyadic(sn)),
            to_rational(to_dyadic(cs))};
  }

  /// A moving wall's first contact for the exact state of disc i at now, enclosed by MPFI
  /// (verify/wall_roots_certified), against the queued time tq: the relative error bound
  /// max |tq - t| / |tq| over the enclosure, or nullopt when no enclosure could be made (a
  /// graze the precision cannot resolve, the piece budget). A queued time outside the
  /// enclosure is listed in `worst`. `own`: the enclosure (absolute) when there is one.
  std::optional<double> check_moving_wall(VertexId i, std::uint32_t k, const T& tq,
                                          std::optional<std::pair<number::Rational, number::Rational>>& own) {
    using number::Rational;
    own.reset();
    const physics::WallGap<Rational> g = moving_gap(i, k);
    const Rational tq_abs = to_rational(to_dyadic(tq)), now_q = to_rational(now_d);
    const Rational rel = tq_abs - now_q;
    // Search a little past the queued time: a later contact is then an error of at least
    // the margin.
    const Rational margin = rel / 1024 + Rational(1) / Rational(boost::multiprecision::pow(
                                                           boost::multiprecision::mpz_int(2), 200u));
    const CertifiedWallContact cw = certified_wall_contact(g, rel + margin, 160, 50000);
    const double scale = std::max(std::fabs(Traits::to_double(tq)), std::numeric_limits<double>::min());
    using K = CertifiedWallContact::Kind;
    if (cw.kind == K::undecided) return std::nullopt;
    double err = 0, outside = 0;
    if (cw.kind == K::none) {
      if (cw.hi < rel + margin) return std::nullopt;  // the piece budget ran out first
      err = outside = Rational(margin / scale).template convert_to<double>();
    } else {
      own = std::make_pair(Rational(now_q + cw.lo), Rational(now_q + cw.hi));
      const Rational e1 = boost::multiprecision::abs(rel - cw.lo), e2 = boost::multiprecision::abs(rel - cw.hi);
      err = Rational((e1 > e2 ? e1 : e2) / scale).template convert_to<double>();
      if (rel < cw.lo) outside = Rational((cw.lo - rel) / scale).template convert_to<double>();
      if (rel > cw.hi) outside = Rational((rel - cw.hi) / scale).template convert_to<double>();
    }
    // The double search's own promise (docs/walls.md, "Tolerance"): the gap within tau of
    // the exact one, so the time within tau / |slope| (plus a few ulps of the time); a time
    // outside the enclosure by more is listed (a graze, slope enclosing 0, has no bound).
    bool beyond = cw.kind == K::none;
    if (outside > 0 && !beyond) {
      const Rational u = Rational(1) / Rational(boost::multiprecision::pow(boost::multiprecision::mpz_int(2),
                                                                          static_cast<unsigned>(floating_bits<T>())));
      const Rational tau = wall_gap_tolerance(g, u, rel + margin);
      const Rational dist = rel < cw.lo ? Rational(cw.lo - rel) : Rational(rel - cw.hi);
      const Rational ulps = 8 * u * boost::multiprecision::abs(tq_abs);
      // The test is monotone in the slope, and the certified slope bound below (|slope| at
      // most) never exceeds the largest |slope| in a double enclosure: when that one fails
      // the test, so does the certified one, and the 160-bit slope is not needed.
      const auto [d_lo, d_hi] = wall_slope_bounds(g, cw.lo);
      const Rational most(std::max(std::fabs(d_lo), std::fabs(d_hi)));
      if (std::isfinite(d_lo) && std::isfinite(d_hi) && !(most > 0 && dist > tau / most + ulps)) {
        beyond = false;
      } else {
        const auto [s_lo, s_hi] = certified_gap(g, cw.lo, 160, 1);
        const Rational slope = s_lo > 0 ? s_lo : s_hi < 0 ? Rational(-s_hi) : Rational(0);
        beyond = slope > 0 && dist > tau / slope + ulps;
      }
    }
    if (beyond)
      find("disc_wall", {i},
           cw.kind == K::none ? "moving-wall contact time before the certified first contact (relative "
                                "distance, at least)"
                              : "moving-wall contact time outside the certified enclosure (relative distance)",
           outside, false);
    return err;
  }

  /// The queue's claim on disc i's wall slot against its moving walls other than `queued`
  /// (the queued moving wall, checked by check_moving_wall; -1: none): no certified contact
  /// before the claimed time (the event's, or the recheck's B), none ever when the slot
  /// holds nothing. Each wall is first cleared by the exact band argument (no sin), then by
  /// the certified search up to that time. A contact certainly before a recheck's B is
  /// missed (a violation); before a queued event, or when nothing is queued, a
  /// disagreement. Returns the earliest certified contact (absolute) that may come before
  /// the claim, with its wall, for the shadow schedule; what no search could decide is
  /// counted in moving_walls.claims_undecided.
  std::optional<std::pair<number::Rational, number::Rational>> check_moving_claims(VertexId i, const Claim& claim,
                                                                                 int queued,
                                                                                 std::uint32_t& wall) {
    using number::Rational;
    const auto t0 = std::chrono::steady_clock::now();
    ++rep.moving_walls.claims_checked;
    const Rational now_q = to_rational(now_d);
    std::optional<Rational> horizon;
    if (claim.type != Claim::Type::none) horizon = Rational(to_rational(claim.t) - now_q);
    std::optional<std::pair<Rational, Rational>> best;
    bool undecided = false;
    for (std::uint32_t k = 0; k < 4; ++k) {
      if (static_wall[k] || !wall_exists[k] || static_cast<int>(k) == queued) continue;
      const physics::WallGap<Rational> g = moving_gap(i, k);
      if (wall_band_clear(g, horizon)) continue;
      const CertifiedWallContact cw = certified_wall_contact(g, horizon, 160, 50000);
      using K = CertifiedWallContact::Kind;
      if (cw.kind == K::none) {
        if (!(cw.never || (horizon && cw.hi >= *horizon))) undecided = true;  // the piece budget ran out
        continue;
      }
      if (horizon && cw.lo >= *horizon) continue;  // not before the claim
      if (cw.kind == K::undecided) {
        undecided = true;
        continue;
      }
      const bool before = !horizon || cw.hi < *horizon;
      if (claim.type == Claim::Type::recheck) {
        if (!before) {
          undecided = true;
          continue;
        }
        ++rep.wall_times.missed;
        static const char* const names[4] = {"left", "right", "bottom", "top"};
        find("disc_wall", {i}, std::string("missed: a moving-wall contact (") + names[k] +
             " wall) certainly before the recheck time (the no-contact bound is false)", 1, true);
        continue;
      }
      if (before) ++rep.wall_times.disagreements;
      const std::pair<Rational, Rational> abs{now_q + cw.lo, now_q + cw.hi};
      if (!best || abs.second < best->first) {
        best = abs;
        wall = k;
      } else if (!(best->second < abs.first)) {
        undecided = true;  // two moving walls' contacts not separated: the earlier one is kept
      }
    }
    if (undecided) ++rep.moving_walls.claims_undecided;
    rep.moving_walls.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return best;
  }

  /// The slot's input: holder kind, discs in their roles, their motions now.
  Input snapshot(std::uint32_t s, bool just_flipped) const {
    Input in;
    in.just_flipped = just_flipped;
    in.now = now_t;
    const auto put = [&](VertexId v) { in.ids[in.n++] = v; };
    if (is_wall_slot(s)) {
      in.type = Input::Type::wall;
      put(s - Insp::wall_slot0(engine));
    } else if (!Insp::triangulated(engine)) {
      in.type = Input::Type::pair;
      put(Insp::pairs(engine)[s].first);
      put(Insp::pairs(engine)[s].second);
    } else {
      const triangulation::Tds& tds = engine.tds();
      const VertexId u = tds.origin(s), w = tds.target(s), a = tds.apex(s), b = tds.apex(tds.twin(s));
      if (u == kInfinite || w == kInfinite) {
        // A spoke: the hull p -> x -> q stays convex at x: orient(p, x, q).
        in.type = Input::Type::spoke;
        put(u == kInfinite ? a : b);
        put(u == kInfinite ? w : u);
        put(u == kInfinite ? b : a);
      } else if (a == kInfinite || b == kInfinite) {
        // A hull edge: its finite face stays counterclockwise, orient(u, w, a) or
        // orient(w, u, b); the contact of the first two.
        in.type = Input::Type::hull_edge;
        put(b == kInfinite ? u : w);
        put(b == kInfinite ? w : u);
        put(b == kInfinite ? a : b);
      } else {
        in.type = Input::Type::power;
        for (VertexId v : {u, w, a, b}) put(v);
        // On the torus the certificate is the walled one on the quadrilateral's images.
        if (engine.periodic()) triangulation::quad_cells(tds, engine.corner_cells(), s, in.cell);
      }
    }
    const auto& motions = Insp::motions(engine);
    const auto& radii = Insp::radii(engine);
    for (std::uint8_t k = 0; k < in.n; ++k) {
      in.m[k] = motions[in.ids[k]];
      in.r[k] = radii[in.ids[k]];
    }
    return in;
  }

  /// The slot's components in arithmetic N (Dyadic: exact; Ae: the filter), in the
  /// engine's tie order; `only` >= 0 builds just that one (same index).
  template <class C, class N, class Conv>
  std::vector<C> build(const Input& in, Conv conv, int only = -1) const {
    using Poly = polynomial::Polynomial<N>;
    const N now = conv(in.now);
    const N half = N(0.5);
    const N gxh = conv(Insp::gravity(engine).x) * half, gyh = conv(Insp::gravity(engine).y) * half;
    polynomial::MovingDisc<N> d[4];
    for (std::uint8_t k = 0; k < in.n; ++k) {
      const kinetic::Motion<T>& m = in.m[k];
      const N dt = now - conv(m.t_ref);
      const N vx = conv(m.vx), vy = conv(m.vy);
      d[k] = {conv(m.x) + vx * dt + gxh * dt * dt, conv(m.y) + vy * dt + gyh * dt * dt,
              vx + N(2.0) * gxh * dt, vy + N(2.0) * gyh * dt, conv(in.r[k])};
      // The image the engine shifts to (image_of), shifted exactly here: the engine's
      // rounding of p + c L is part of what is checked. The periods are the box's on the
      // torus, a cylinder's walled one padded.
      if (in.cell[k].x != 0) d[k].x = d[k].x + conv(T(in.cell[k].x)) * conv(engine.period_x());
      if (in.cell[k].y != 0) d[k].y = d[k].y + conv(T(in.cell[k].y)) * conv(engine.period_y());
    }
    std::vector<C> out;
    const auto want = [&](int i) { return only < 0 || only == i; };
    const auto add = [&](EventKind kind, std::uint32_t data, Mode mode, Poly poly, bool predicate) {
      C c;
      c.kind = kind;
      c.data = data;
      c.mode = mode;
      c.poly = std::move(poly);
      c.check_predicate = predicate;
      out.push_back(std::move(c));
    };
    const Mode cert_mode = in.just_flipped ? Mode::after_turning_valid : Mode::first_failure;
    switch (in.type) {
      case Input::Type::wall: {
        const N w = conv(Insp::width(engine)), h = conv(Insp::height(engine));
        const auto& a = d[0];
        const N gaps[4][3] = {{a.x - a.r, a.vx, gxh},
                              {w - a.r - a.x, -a.vx, -gxh},
                              {a.y - a.r, a.vy, gyh},
                              {h - a.r - a.y, -a.vy, -gyh}};
        int index = 0;
        for (std::uint32_t k = 0; k < 4; ++k) {
          if (!static_wall[k] || !wall_exists[k]) continue;
          if (want(index))
            add(EventKind::disc_wall, k, Mode::wall, Poly{gaps[k][0], gaps[k][1], gaps[k][2]}, true);
          ++index;
        }
        return out;
      }
      case Input::Type::spoke:
        if (want(0))
          add(EventKind::hull, 0, cert_mode, polynomial::orient_polynomial(d[0], d[1], d[2]),
              !in.just_flipped);
        return out;
      case Input::Type::hull_edge:
        if (want(0))
          add(EventKind::hull, 0, cert_mode, polynomial::orient_polynomial(d[0], d[1], d[2]),
              !in.just_flipped);
        break;
      case Input::Type::power:
        if (want(0))
          add(EventKind::flip, 0, cert_mode, -polynomial::power_polynomial(d[0], d[1], d[2], d[3]),
              !in.just_flipped);
        break;
      case Input::Type::pair: break;
    }
    // Across a cylinder's padded seam the engine seeks no contact (schedule_periodic_edge):
    // the free-flight contact of those images lies beyond a wall impact of one of the two
    // discs, which reschedules the edge first (checked at its wall slot); the state checks
    // count any pair near contact there (padded_seam_contacts). The certificate is the flip's.
    if (in.type == Input::Type::power && in.cell[1].x * padded.x + in.cell[1].y * padded.y != 0) return out;
    const int contact_index = in.type == Input::Type::pair ? 0 : 1;
    if (want(contact_index))
      add(EventKind::disc_disc, 0, Mode::contact, polynomial::contact_polynomial(d[0], d[1]), true);
    return out;
  }
  std::vector<Component> exact_components(const Input& in, int only = -1) const {
    return build<Component, Dyadic>(
        in, [](const T& x) { return to_dyadic(x); }, only);
  }
  std::vector<AeComponent> filter_components(const Input& in) const {
    return build<AeComponent, Ae>(in, [](const T& x) { return to_ae(x); });
  }
  const std::vector<Component>& comps_of(Shadow& e) {
    DetailT& d = *e.d;
    if (!d.comps_ready) {
      d.comps = exact_components(d.input);
      d.comps_ready = true;
    }
    return d.comps;
  }

  void drop_shadow(std::uint32_t s) {
    Shadow& e = shadow[s];
    if (e.in_order) order.erase({e.lo, s});
    e.in_order = e.live = e.exists = e.bounded_below = e.passed = e.unverified = e.has_error = e.undecided = false;
  }

  void verify_slot(std::uint32_t s, bool just_flipped, bool from_event = false) {
    const kinetic::EventQueue<T>& queue = Insp::queue(engine);
    const bool live = slot_live(s);
    if (!live) {
      // A slot that holds no certificate (a dead face, a non-canonical half-edge) must hold
      // no event either.
      if (queue.contains(s)) {
        const int cls = kind_class(queue.at(s).kind);
        ++stats(cls).spurious;
        find(kinetic::to_string(queue.at(s).kind), {}, "event queued in a slot that holds no certificate", 1,
             true);
      }
      drop_shadow(s);
      return;
    }
    ++rep.slots_checked;
    const Input input = snapshot(s, just_flipped);
    Claim claim;
    bool moving_wall = false;
    std::optional<double> moving_error;
    std::optional<std::pair<number::Rational, number::Rational>> own;
    Claim original;
    T queued_time = queue.contains(s) ? queue.at(s).time : T(0);
    if (queue.contains(s)) {
      const kinetic::Event<T>& ev = queue.at(s);
      if constexpr (std::is_same_v<T, double>) {
        // Certified mode queues the lower end of an enclosure [lo, hi]; lo == now with
        // hi > now is an event just after now (its lower end clamped to the clock), not
        // "fails now": it is checked as the next double.
        if (engine.certified() && !Insp::is_recheck(ev) && ev.time == now_t && engine.certified_upper(s) > now_t)
          queued_time = std::nextafter(now_t, std::numeric_limits<double>::infinity());
      }
      claim.t = to_dyadic(queued_time);
      claim.unit = ulps(queued_time, 1, 1.0);
      claim.kind = ev.kind;
      claim.data = ev.data;
      claim.type = Insp::is_recheck(ev) ? Claim::Type::recheck : Claim::Type::event;
      original = claim;
      if (ev.kind == EventKind::disc_wall && ev.data < 4 && !static_wall[ev.data]) {
        // A moving wall's contact: the static components must not fire first (a recheck at
        // the queued time); its time against the certified enclosure.
        claim.type = Claim::Type::recheck;
        moving_wall = true;
        moving_error = check_moving_wall(s - Insp::wall_slot0(engine), ev.data, ev.time, own);
        if (!moving_error) ++rep.wall_moving_unchecked;
      }
    }
    SlotVerdict v;
    bool done = false;
    std::vector<Component> comps;
    bool have_comps = false;
    std::optional<ExactTime> from;
    if (from_event && applied) {
      // Certified mode decides this slot from the exact time F of the event just applied
      // (in [now, applied->hi]). When no component fires before applied->hi from now, that
      // is the same as from now (the ordinary checks below); otherwise every semantics is
      // decided at F exactly.
      comps = exact_components(input);
      have_comps = true;
      if (!quiet_through(comps, to_dyadic(applied->hi) - now_d)) {
        from = applied_exact(*applied);
        Claim at = claim;
        if (claim.type != Claim::Type::none) at.t = to_dyadic(queue.at(s).time);
        const Dyadic upper = claim.type == Claim::Type::event && !moving_wall
                                 ? to_dyadic(engine.certified_upper(s))
                                 : at.t;
        v = check_slot_from(comps, now_d, *from, at, upper);
        done = true;
      }
    }
    if (opt.filter && !done) {
      const std::vector<AeComponent> ac = filter_components(input);
      int q = -1;
      if (claim.type == Claim::Type::event)
        for (std::size_t i = 0; i < ac.size(); ++i)
          if (ac[i].kind == claim.kind && (claim.kind != EventKind::disc_wall || ac[i].data == claim.data))
            q = static_cast<int>(i);
      const bool zero = claim.type != Claim::Type::none && queued_time == now_t;
      const Ae sq = claim.type == Claim::Type::none ? Ae(0.0) : to_ae(queued_time) - to_ae(now_t);
      const int type = claim.type == Claim::Type::none ? 0 : claim.type == Claim::Type::event ? 1 : 2;
      const FilterOutcome f = filter_slot(ac, type, q, sq, zero);
      if (f.decided) {
        v.predicates = f.predicates;
        v.wrong_signs = f.wrong_signs;
        if (type == 0) {
          done = true;
        } else if (type == 2) {
          v.exists = v.bounded_below = true;
          v.kind = claim.kind;
          v.data = claim.data;
          v.lo = v.hi = claim.t;
          done = true;
        } else {
          v.exists = true;
          v.kind = claim.kind;
          v.data = claim.data;
          v.root_class = kind_class(claim.kind);
          if (f.queued_resolved == Resolved::now) {
            v.lo = v.hi = now_d;
            v.root_checked = true;
            v.rel_error = 0;
            done = true;
          } else {
            const std::vector<Component> one = exact_components(input, f.queued);
            done = bracket_root(one.front(), f.queued_resolved, now_d, claim, v);
          }
        }
        if (!done) v = SlotVerdict();
      }
    }
    if (done && !from) ++rep.filter_decided;
    if (!done) {
      comps = exact_components(input);
      have_comps = true;
      v = check_slot(comps, now_d, claim);
    }
    rep.predicates.checked += static_cast<std::uint64_t>(v.predicates);
    if (v.wrong_signs > 0) {
      rep.predicates.wrong_sign += static_cast<std::uint64_t>(v.wrong_signs);
      find(claim.type == Claim::Type::none ? "none" : kinetic::to_string(claim.kind), slot_discs(s),
           "wrong predicate sign (the queue's 'fails now' decision against the exact sign)" + across(s),
           v.wrong_signs, true);
    }
    if (v.used_kernel) ++rep.kernel_solves;
    if (v.root_checked && !moving_wall) {
      RootStats& st = stats(v.root_class);
      ++st.computed;
      st.max_rel_error_computed = std::max(st.max_rel_error_computed, v.rel_error);
    }
    if (moving_error) {
      ++rep.wall_times.computed;
      rep.wall_times.max_rel_error_computed = std::max(rep.wall_times.max_rel_error_computed, *moving_error);
    }
    if (v.missed_class >= 0) {
      ++stats(v.missed_class).missed;
      find(shadow_detail::class_name(v.missed_class), slot_discs(s),
           "missed: a root before the recheck time (the no-root bound is false)" + across(s), 1, true);
    }
    if (v.spurious_class >= 0) {
      ++stats(v.spurious_class).spurious;
      find(kinetic::to_string(claim.kind), slot_discs(s), "spurious: an event kind this slot cannot have", 1,
           true);
    }
    if (v.disagreement_class >= 0) ++stats(v.disagreement_class).disagreements;
    // Moving walls: the claim against the disc's other moving walls, and the slot's event
    // when that is a moving-wall contact (an enclosure: the order check compares it).
    std::optional<std::pair<number::Rational, number::Rational>> first_moving;
    std::uint32_t first_wall = 0;
    if (is_wall_slot(s) && has_moving_wall() && !engine.periodic()) {
      const VertexId i = s - Insp::wall_slot0(engine);
      first_moving = check_moving_claims(i, original, moving_wall ? static_cast<int>(original.data) : -1,
                                         first_wall);
      if (moving_wall && own && (!first_moving || !(first_moving->second < own->first))) {
        if (first_moving && !(own->second < first_moving->first)) ++rep.moving_walls.claims_undecided;
        first_moving = own;
        first_wall = original.data;
      }
      if (first_moving && !moving_wall && v.exists && !v.bounded_below) {
        // A static wall's event: the moving contact is the slot's event only if earlier.
        BoundedTime st = v.exact ? BoundedTime::of(*v.exact)
                                 : BoundedTime::enclosed(to_rational(v.lo), to_rational(v.hi));
        const BoundedTime mv = BoundedTime::enclosed(first_moving->first, first_moving->second);
        int c = compare(mv, st);
        if (c == kUndecided && !v.exact) {
          if (!have_comps) comps = exact_components(input), have_comps = true;
          ExactTime tx;
          exact_event(comps, now_d, tx);
          ++rep.kernel_solves;
          v.exact = tx;
          c = compare(mv, BoundedTime::of(tx));
        }
        if (c == kUndecided) ++rep.moving_walls.claims_undecided;
        if (c != -1) first_moving.reset();
      }
      if (first_moving && v.bounded_below && !moving_wall) first_moving.reset();  // a recheck: counted above
    }
    // The shadow schedule's entry.
    drop_shadow(s);
    Shadow& e = shadow[s];
    e.live = true;
    if (!e.d) e.d = std::make_unique<DetailT>();
    DetailT& d = *e.d;
    d.input = input;
    d.comps = std::move(comps);
    d.comps_ready = have_comps;
    d.claim_type = claim.type;
    d.claim_kind = claim.kind;
    d.claim_data = claim.data;
    if (queue.contains(s)) d.claim_t = queue.at(s).time;
    d.exact = v.exact;
    d.from = from;
    d.own = own;
    d.enclosure.reset();
    e.has_error = v.root_checked && !moving_wall;
    e.error = v.rel_error;
    e.error_class = v.root_class;
    if (moving_wall && moving_error) {
      e.has_error = true;
      e.error = *moving_error;
      e.error_class = 2;
    }
    if (first_moving) {
      d.enclosure = first_moving;
      e.exists = true;
      e.kind = EventKind::disc_wall;
      e.data = first_wall;
      e.lo = std::nextafter(first_moving->first.template convert_to<double>(), -std::numeric_limits<double>::infinity());
      e.hi = std::nextafter(first_moving->second.template convert_to<double>(), std::numeric_limits<double>::infinity());
      order.insert({e.lo, s});
      e.in_order = true;
      return;
    }
    if (moving_wall) {
      e.unverified = true;  // no enclosure of the queued contact: not in the order check
      return;
    }
    if (!v.exists) return;
    e.exists = true;
    e.bounded_below = v.bounded_below;
    e.kind = v.kind;
    e.data = v.data;
    e.lo = enclose(v.lo).first;
    e.hi = v.bounded_below ? std::numeric_limits<double>::infinity() : enclose(v.hi).second;
    order.insert({e.lo, s});
    e.in_order = true;
  }

  /// A component's exact time with the entry's semantics (from its scheduling time, or
  /// from the exact time of the event that rescheduled it).
  ExactTime comp_time(const DetailT& d, std::size_t i) const {
    return d.from ? exact_time_from(d.comps[i], to_dyadic(d.input.now), *d.from)
                  : exact_time(d.comps[i], to_dyadic(d.input.now));
  }
  int entry_event(Shadow& e, ExactTime& t) {
    const std::vector<Component>& comps = comps_of(e);
    if (!e.d->from) return exact_event(comps, to_dyadic(e.d->input.now), t);
    int best = -1;
    t = ExactTime::never();
    for (std::size_t i = 0; i < comps.size(); ++i) {
      const ExactTime ti = comp_time(*e.d, i);
      if (ti.finite() && (best < 0 || compare(ti, t) < 0)) {
        best = static_cast<int>(i);
        t = ti;
      }
    }
    return best;
  }
  const ExactTime& applied_exact(AppliedT& a) {
    if (!a.exact) {
      const std::vector<Component> comps = exact_components(a.input);
      ExactTime t = ExactTime::never();
      for (std::size_t i = 0; i < comps.size(); ++i)
        if (comps[i].kind == a.kind && (a.kind != EventKind::disc_wall || comps[i].data == a.data)) {
          t = a.input_from ? exact_time_from(comps[i], to_dyadic(a.input.now), *a.input_from)
                           : exact_time(comps[i], to_dyadic(a.input.now));
          break;
        }
      ++rep.kernel_solves;
      a.exact = t;
    }
    return *a.exact;
  }

  /// The exact event of a shadow entry by the algebraic kernel (cached).
  const ExactTime& ensure_exact(Shadow& e) {
    DetailT& d = *e.d;
    if (!d.exact) {
      ExactTime t;
      const int x = entry_event(e, t);
      ++rep.kernel_solves;
      d.exact = t;
      if (x >= 0) {
        e.kind = d.comps[static_cast<std::size_t>(x)].kind;
        e.data = d.comps[static_cast<std::size_t>(x)].data;
      }
    }
    return *d.exact;
  }

  /// The popped event's reference time for the order check: doubles lo <= t <= hi, and
  /// the exact value (or the entry to compute it from).
  struct Ref {
    double lo = 0, hi = 0;
    std::optional<ExactTime> exact;
    Shadow* entry = nullptr;
    std::optional<std::pair<number::Rational, number::Rational>> enclosure;  // a moving-wall pop
  };
  const ExactTime& exact_of(Ref& ref) {
    if (!ref.exact) ref.exact = ensure_exact(*ref.entry);
    return *ref.exact;
  }

  /// Sign of (time of entry - reference), exactly; with a moving-wall enclosure on either
  /// side, kUndecided when the enclosure does not separate them.
  int compare_to(Shadow& e, Ref& ref) {
    const bool enclosed = e.d->enclosure || ref.enclosure;
    if (enclosed) ++rep.moving_walls.order_compared;
    if (!e.bounded_below && e.hi < ref.lo) return -1;
    if (ref.hi < e.lo) return 1;
    if (!enclosed) return compare(ensure_exact(e), exact_of(ref));
    const BoundedTime a = e.d->enclosure ? BoundedTime::enclosed(e.d->enclosure->first, e.d->enclosure->second)
                                         : BoundedTime::of(ensure_exact(e));
    const BoundedTime b = ref.enclosure ? BoundedTime::enclosed(ref.enclosure->first, ref.enclosure->second)
                                        : BoundedTime::of(exact_of(ref));
    return compare(a, b);
  }
  /// An order comparison the enclosures could not decide: counted once per entry.
  void order_undecided(Shadow& x, std::uint32_t popped, std::uint32_t other, EventKind kind) {
    if (x.undecided) return;
    x.undecided = true;
    ++rep.moving_walls.order_undecided;
    std::vector<std::uint32_t> who = slot_discs(popped);
    for (std::uint32_t d : slot_discs(other)) who.push_back(d);
    find(kinetic::to_string(kind), who,
         "order undecided: a moving-wall contact's enclosure does not separate it from the event popped", 1,
         false);
  }

  void check_pop(const kinetic::Event<T>& ev) {
    const std::uint32_t s = ev.slot;
    Shadow& e = shadow[s];
    applied.reset();
    const Dyadic te = to_dyadic(ev.time);
    const bool as_checked = e.live && e.d->claim_type == Claim::Type::event && e.d->claim_kind == ev.kind &&
                            e.d->claim_data == ev.data && e.d->claim_t == ev.time;
    const bool moving_pop = ev.kind == EventKind::disc_wall && ev.data < 4 && !static_wall[ev.data];
    Ref ref;
    pop_error.reset();
    if (moving_pop) {
      // A moving wall's contact: its time as checked against the certified enclosure (its
      // claim was checked as a recheck of the static walls at that time).
      const bool checked_as = e.live && e.d->claim_kind == ev.kind && e.d->claim_data == ev.data &&
                              e.d->claim_t == ev.time;
      if (checked_as && e.has_error) {
        ++rep.wall_times.checked;
        rep.wall_times.max_rel_error = std::max(rep.wall_times.max_rel_error, e.error);
        if (e.error > worst.error_threshold())
          find("disc_wall", slot_discs(s), "root error of a moving-wall contact time (relative, upper bound)",
               e.error, false);
      }
      // Its order against every other candidate, by that enclosure.
      if (!e.live || !e.d->own || e.d->claim_kind != ev.kind || e.d->claim_data != ev.data) {
        ++rep.moving_walls.order_unchecked;
        return;
      }
      ref.enclosure = e.d->own;
      ref.lo = std::nextafter(e.d->own->first.template convert_to<double>(), -std::numeric_limits<double>::infinity());
      ref.hi = std::nextafter(e.d->own->second.template convert_to<double>(), std::numeric_limits<double>::infinity());
      if (!checked_as) {
        // The queue's time changed after it was checked (a corrupted queue): measure it.
        const number::Rational tq = to_rational(te);
        const number::Rational d1 = boost::multiprecision::abs(tq - ref.enclosure->first),
                               d2 = boost::multiprecision::abs(tq - ref.enclosure->second);
        const double scale = std::max(std::fabs(Traits::to_double(ev.time)), std::numeric_limits<double>::min());
        const double err = number::Rational((d1 > d2 ? d1 : d2) / scale).template convert_to<double>();
        ++rep.wall_times.checked;
        rep.wall_times.max_rel_error = std::max(rep.wall_times.max_rel_error, err);
        find("disc_wall", slot_discs(s),
             "popped at a time other than the one checked when it was scheduled (relative error)", err, false);
      }
    } else {
      {
        const auto [lo, hi] = enclose(te);
        ref.lo = lo;
        ref.hi = hi;
        ref.exact = ExactTime::rational(to_rational(te));
      }
      if (as_checked && e.has_error) {
        // The time the run uses: its error as checked when it was scheduled (accounted after
        // the step: certified mode may tighten a wide enclosure and use a later lower end).
        pop_error = PopError{e.error_class, e.error, ev.kind, ev.time, slot_discs(s), across(s)};
      }
      if (!e.live) {
        ++stats(kind_class(ev.kind)).spurious;
        find(kinetic::to_string(ev.kind), {}, "popped an event of a slot that holds no certificate", 1, true);
      } else {
        const bool slot_event =
            e.exists && e.kind == ev.kind && (ev.kind != EventKind::disc_wall || e.data == ev.data);
        // The queue's time changed after it was checked (a corrupted queue): measure it.
        const auto measure_requeued = [&](const ExactTime& exact) {
          const double err = relative_error(te, exact);
          RootStats& st = stats(kind_class(ev.kind));
          ++st.checked;
          st.max_rel_error = std::max(st.max_rel_error, err);
          find(kinetic::to_string(ev.kind), slot_discs(s),
               "popped at a time other than the one checked when it was scheduled (relative error)" +
                   across(s),
               err, false);
        };
        if (slot_event && !e.bounded_below) {
          ref.lo = e.lo;
          ref.hi = e.hi;
          ref.exact = e.d->exact;
          ref.entry = &e;
          if (!as_checked) measure_requeued(ensure_exact(e));
        } else {
          // The popped component's own exact time.
          const std::vector<Component>& comps = comps_of(e);
          int q = -1;
          for (std::size_t i = 0; i < comps.size(); ++i)
            if (comps[i].kind == ev.kind && (ev.kind != EventKind::disc_wall || comps[i].data == ev.data))
              q = static_cast<int>(i);
          const ExactTime own = q >= 0 ? comp_time(*e.d, static_cast<std::size_t>(q)) : ExactTime::never();
          ++rep.kernel_solves;
          if (!own.finite()) {
            ++stats(kind_class(ev.kind)).spurious;
            find(kinetic::to_string(ev.kind), slot_discs(s),
                 "spurious: popped an event that exactly never happens" + across(s), 1, true);
          } else {
            const auto [blo, bhi] = own.bounds();
            ref.lo = blo;
            ref.hi = bhi;
            ref.exact = own;
            if (!as_checked) measure_requeued(own);
          }
        }
      }
    }
    // The slot's own event, when that is an earlier moving-wall contact than the one popped.
    if (e.live && e.exists && e.d->enclosure && (ev.kind != EventKind::disc_wall || e.data != ev.data)) {
      const int c = compare_to(e, ref);
      if (c < 0) {
        ++rep.wall_times.missed;
        find("disc_wall", slot_discs(s), "missed: a moving-wall contact of the same disc is exactly earlier "
             "than the event popped", 1, true);
      } else if (c == kUndecided) {
        order_undecided(e, s, s, ev.kind);
      }
    }
    // Order: every other slot whose exact event is earlier than the popped one.
    std::vector<std::uint32_t> earlier;
    for (auto it = order.begin(); it != order.end() && it->first <= ref.hi; ++it) {
      const std::uint32_t o = it->second;
      if (o == s || shadow[o].passed) continue;
      const int c = compare_to(shadow[o], ref);
      if (c < 0)
        earlier.push_back(o);
      else if (c == 0)
        ++rep.exact_ties;
      else if (c == kUndecided)
        order_undecided(shadow[o], s, o, ev.kind);
    }
    for (std::uint32_t o : earlier) {
      Shadow& x = shadow[o];
      x.passed = true;
      std::vector<std::uint32_t> who = slot_discs(s);
      for (std::uint32_t d : slot_discs(o)) who.push_back(d);
      // Queued (now) as this very event, only later: an inversion; not queued as it: missed.
      const kinetic::EventQueue<T>& queue = Insp::queue(engine);
      const bool queued = queue.contains(o) && !Insp::is_recheck(queue.at(o)) && queue.at(o).kind == x.kind &&
                          (x.kind != EventKind::disc_wall || queue.at(o).data == x.data);
      if (queued) {
        ++rep.order_inversions;
        find(kinetic::to_string(ev.kind), who,
             std::string("order inversion: a queued ") + kinetic::to_string(x.kind) +
                 " event is exactly earlier than the event popped" + across(o),
             1, true);
      } else {
        ++stats(kind_class(x.kind)).missed;
        find(kinetic::to_string(x.kind), who,
             std::string("missed: a ") + kinetic::to_string(x.kind) +
                 " event the engine did not schedule is exactly earlier than the event popped" + across(o),
             1, true);
      }
    }
    // (A moving-wall contact has no exact time: certified mode decides its slots at the clock.)
    if (engine.certified() && !moving_pop) {
      // The slots this event reschedules are decided from its exact time (verify_after).
      AppliedT a;
      a.lo = ref.lo;
      a.hi = ref.hi;
      a.exact = ref.exact;
      a.kind = ev.kind;
      a.data = ev.data;
      if (!a.exact && ref.entry) {
        a.input = ref.entry->d->input;
        a.input_from = ref.entry->d->from;
      }
      applied = std::move(a);
    }
  }

  /// Slots whose certificates must have been recomputed by the event just processed.
  void dependent_slots(const kinetic::Event<T>& ev, VertexId a, VertexId b, VertexId pa, VertexId pb,
                       std::vector<std::uint32_t>& out, std::uint32_t& flipped) {
    const triangulation::Tds& tds = engine.tds();
    const auto es = [&](HalfEdge h) { return Insp::edge_slot(engine, h); };
    flipped = kinetic::EventQueue<T>::kAbsent;
    const std::uint32_t w0 = Insp::wall_slot0(engine);
    if (ev.kind == EventKind::flip || ev.kind == EventKind::hull) {
      HalfEdge hab = triangulation::kNoEdge;
      tds.for_each_outgoing(pa, [&](HalfEdge h) {
        // On the torus two edges may join pa and pb: the new one has the flip's offset.
        if (tds.target(h) == pb &&
            (!engine.periodic() || triangulation::edge_offset(engine.corner_cells(), h) == flip_diagonal))
          hab = h;
      });
      if (hab == triangulation::kNoEdge) return;
      flipped = es(hab);
      const HalfEdge g = tds.twin(hab);
      for (HalfEdge h : {hab, triangulation::next(hab), triangulation::prev(hab), triangulation::next(g),
                         triangulation::prev(g)})
        out.push_back(es(h));
      return;
    }
    const VertexId i = a, j = ev.kind == EventKind::disc_wall ? a : b;
    if (Insp::triangulated(engine)) {
      for (VertexId v : {i, j})
        tds.for_each_outgoing(v, [&](HalfEdge h) {
          out.push_back(es(h));
          out.push_back(es(triangulation::next(h)));
        });
    } else {
      const auto& pairs = Insp::pairs(engine);
      for (std::uint32_t s = 0; s < pairs.size(); ++s)
        if (pairs[s].first == i || pairs[s].second == i || pairs[s].first == j || pairs[s].second == j)
          out.push_back(s);
    }
    if (!has_walls()) return;  // the torus
    out.push_back(w0 + i);
    out.push_back(w0 + j);
  }

  /// `from_event`: certified mode, after an event whose exact time may lie after the clock
  /// (`applied`): the slots are decided from that exact time, as the engine decides them.
  void verify_after(std::vector<std::uint32_t> dependent, std::uint32_t flipped, bool from_event = false) {
    std::sort(dependent.begin(), dependent.end());
    dependent.erase(std::unique(dependent.begin(), dependent.end()), dependent.end());
    std::vector<std::uint32_t> touched = log;
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    for (std::uint32_t s : dependent)
      if (!std::binary_search(touched.begin(), touched.end(), s)) {
        ++rep.unscheduled;
        find("reschedule", slot_discs(s), "a certificate whose discs changed was not rescheduled", 1, true);
      }
    std::vector<std::uint32_t> all = touched;
    all.insert(all.end(), dependent.begin(), dependent.end());
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    for (std::uint32_t s : all) {
      // Certified mode keeps each slot's semantics (an edge created by a flip stays "after
      // turning valid" through its rechecks): the engine's flag is the one to check.
      const bool live = slot_live(s);
      verify_slot(s, engine.certified() && live ? engine.certified_just_flipped(s) : s == flipped, from_event);
    }
  }

  // --- state checks every K events ---
  bool state_check() {
    const T tc = engine.check_time();
    deferred_last = false;
    if (!(now_t < tc)) return false;  // events at the same time are pending: check later
    // Certified mode: an event applied at the lower end of its enclosure happens at its
    // exact time F; the state it left is the state from F on, so check after F.
    const Dyadic tcd = to_dyadic(tc);
    for (AppliedT& x : pending)
      if (!(to_dyadic(x.hi) < tcd) && applied_exact(x).compare(to_rational(tcd)) >= 0) {
        ++rep.oracle_deferred;
        deferred_last = true;
        deferred_state_check(tc);
        return false;
      }
    pending.clear();
    ++rep.oracle_checks;
    const std::vector<RationalDisc> dq = engine.discs_exact(tc);
    if (engine.periodic()) periodic_state_check(dq, tc);
    if (Insp::triangulated(engine) && !engine.periodic()) {
      if (!engine.triangulation_is_valid(nullptr, tc)) {
        ++rep.oracle_mismatches;
        find("oracle", {}, "the triangulation is not valid and regular halfway to the next event (exact)", 1,
             true);
      }
      const OracleComparison cmp = compare_with_cgal(engine.tds(), dq);
      rep.oracle_mismatches += cmp.mismatched.size() + cmp.hidden.size();
      for (std::size_t k = 0; k < cmp.mismatched.size() && k < 3; ++k)
        find("oracle", {cmp.mismatched[k].first, cmp.mismatched[k].second},
             "edge not in CGAL's regular triangulation (exact kernel) and not degenerate", 1, true);
      for (std::size_t k = 0; k < cmp.hidden.size() && k < 3; ++k)
        find("oracle", {cmp.hidden[k]}, "CGAL hides this disc (it overlaps another)", 1, true);
      const auto cv = engine.contact_edge_violations(opt.contact_tolerance, tc);
      rep.contact_edge_violations += cv.size();
      for (std::size_t k = 0; k < cv.size() && k < 3; ++k)
        find("contact_edge", {cv[k].first, cv[k].second},
             "discs within the contact tolerance are not an edge", 1, true);
    }
    const auto ov = engine.periodic() ? std::vector<std::pair<std::uint32_t, std::uint32_t>>()
                                      : exact_overlaps(dq, config_width(), config_height(), static_wall);
    rep.overlaps += ov.size();
    for (std::size_t k = 0; k < ov.size() && k < 3; ++k)
      find("overlap", {ov[k].first, ov[k].second}, "exact overlap (second index >= 0xFFFFFFF0: a wall)", 1,
           true);
    if (has_moving_wall() && !engine.periodic()) moving_overlaps(dq, to_rational(tcd));
    // Energy balance, exact from the state (at now; free flight conserves it).
    const Dyadic e1 = exact_energy();
    const Dyadic gap =
        e0 - e1 - (to_dyadic(Insp::dissipated(engine)) - d0) + (to_dyadic(Insp::wall_work(engine)) - w0);
    const double scale = std::max(std::fabs(e0.to_double()), std::fabs(e1.to_double()));
    const double err = scale > 0 ? std::fabs(gap.to_double()) / scale : std::fabs(gap.to_double());
    rep.energy_balance_error = std::max(rep.energy_balance_error, err);
    return true;
  }
  /// A state check moved to a later event still decides, exactly, the triangulation a state
  /// query sees at tc: certified mode promises it valid and regular there (docs/certified.md,
  /// "The clock after a flip or hull event"), and the later check sees another state. Before
  /// that promise was kept (fuzzing finding 15: a flip applied 1.4e-8 s before its exact
  /// time, the next event 3.4e-13 s after it, the new diagonal illegal at every time
  /// between), every failing check was one of these and the verifier reported the run clean.
  /// The tests' strict check: O(N) exact (filtered) predicates and the contact edges, as the
  /// state check's own first tests.
  void deferred_state_check(const T& tc) {
    if (!Insp::triangulated(engine)) return;
    ++rep.oracle_deferred_checked;
    if (!engine.triangulation_is_valid(nullptr, tc)) {
      ++rep.oracle_mismatches;
      ++rep.oracle_deferred_mismatches;
      find("oracle", {},
           "the triangulation is not valid and regular halfway to the next event (exact), which lies before "
           "the exact time of an event applied at the lower end of its enclosure",
           1, true);
    }
    const auto cv = engine.contact_edge_violations(opt.contact_tolerance, tc);
    rep.contact_edge_violations += cv.size();
    rep.oracle_deferred_mismatches += cv.size();
    for (std::size_t k = 0; k < cv.size() && k < 3; ++k)
      find("contact_edge", {cv[k].first, cv[k].second},
           "discs within the contact tolerance are not an edge halfway to the next event, before the exact time "
           "of an event applied",
           1, true);
  }
  /// Discs past a moving wall at tc (exact state, MPFI wall position), beyond the documented
  /// tolerance (verify/state_checks.hpp): overlaps; what the enclosure cannot place: counted.
  void moving_overlaps(const std::vector<RationalDisc>& dq, const number::Rational& tc) {
    using number::Rational;
    const auto t0 = std::chrono::steady_clock::now();
    const int bits = floating_bits<T>();
    const Rational u = Rational(1) / Rational(boost::multiprecision::pow(boost::multiprecision::mpz_int(2),
                                                                        static_cast<unsigned>(bits)));
    const MovingWallOverlaps mo =
        moving_wall_overlaps(dq, tc, to_rational(to_dyadic(Insp::width(engine))),
                             to_rational(to_dyadic(Insp::height(engine))), motion, u,
                             static_cast<unsigned>(std::max(256, 2 * bits + 64)));
    rep.moving_walls.overlap_checks += mo.checked;
    rep.moving_walls.overlaps += mo.overlaps.size();
    rep.moving_walls.overlaps_undecided += mo.undecided.size();
    rep.moving_walls.max_depth = std::max(rep.moving_walls.max_depth, mo.max_depth);
    rep.overlaps += mo.overlaps.size();
    static const char* const names[4] = {"left", "right", "bottom", "top"};
    for (std::size_t k = 0; k < mo.overlaps.size() && k < 3; ++k)
      find("overlap", {mo.overlaps[k].first, mo.overlaps[k].second},
           std::string("past the moving ") + names[mo.overlaps[k].second - kWall] +
               " wall by more than the tolerance (exact disc, certified wall position; second index >= "
               "0xFFFFFFF0: the wall)",
           1, true);
    for (std::size_t k = 0; k < mo.undecided.size() && k < 3; ++k)
      find("overlap", {mo.undecided[k].first, mo.undecided[k].second},
           "undecided: the enclosure of the gap to a moving wall straddles the tolerance", 1, false);
    rep.moving_walls.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  /// The whole-state checks on the torus (verify/periodic_checks.hpp).
  void periodic_state_check(const std::vector<RationalDisc>& dq, const T& tc) {
    // A cylinder: the torus with the walled direction's period padded (the engine's
    // periods), and its two walls where the engine places them at tc.
    std::optional<CylinderWalls> cyl;
    if (has_walls()) {
      const bool along_y = engine.periodic_x();
      const std::uint32_t lo = along_y ? 2 : 0, hi = lo + 1;
      const number::Rational size(along_y ? config_height() : config_width());
      cyl = CylinderWalls{along_y ? triangulation::Cell{0, 1} : triangulation::Cell{1, 0},
                          to_rational(to_dyadic(engine.wall_offset(lo, tc))),
                          size + to_rational(to_dyadic(engine.wall_offset(hi, tc)))};
      rep.cylinder = true;
    }
    const PeriodicStateCheck c =
        check_periodic_state(engine.tds(), engine.corner_cells(), dq, Traits::to_double(engine.period_x()),
                             Traits::to_double(engine.period_y()), opt.contact_tolerance,
                             cyl ? &*cyl : nullptr);
    rep.oracle_mismatches += c.oracle_mismatches;
    rep.contact_edge_violations += c.contact_edge_violations;
    rep.overlaps += c.overlaps;
    rep.padded_seam_contacts += c.padded_seam_contacts;
    for (const PeriodicStateCheck::Item& x : c.named) find(x.kind, x.discs, x.what, 1, true);
  }
  double config_width() const { return Insp::config(engine).width; }
  double config_height() const { return Insp::config(engine).height; }

  void initial() {
    const kinetic::EventQueue<T>& queue = Insp::queue(engine);
    if (Insp::triangulated(engine)) {
      engine.tds().for_each_edge([&](HalfEdge h) { verify_slot(h, false); });
    } else {
      for (std::uint32_t s = 0; s < Insp::pairs(engine).size(); ++s) verify_slot(s, false);
    }
    for (std::uint32_t i = 0; i < engine.size(); ++i) verify_slot(Insp::wall_slot0(engine) + i, false);
    // No other slot may hold an event.
    for (std::uint32_t s = 0; s < Insp::wall_slot0(engine); ++s)
      if (queue.contains(s) && !shadow[s].live) verify_slot(s, false);
  }

  kinetic::StopReason run(double until, std::uint64_t max_events) {
    const auto t0 = std::chrono::steady_clock::now();
    const T until_t = Traits::from_double(until);
    kinetic::StopReason stop = kinetic::StopReason::max_events;
    std::uint64_t processed = 0;
    while (true) {
      if (!engine.error().empty()) {
        stop = kinetic::StopReason::error;
        break;
      }
      if (processed >= max_events) break;
      event_index = engine.counts().total + 1;
      std::uint32_t chosen = kinetic::EventQueue<T>::kAbsent;
      if (engine.certified()) {
        // Certified mode chooses the exact earliest event, which need not be the top:
        // rechecks (and tentative bounds inside the top's enclosure) are processed one at
        // a time and checked at their own time, then the choice is checked as a pop.
        if (hook && last_hooked != event_index) {
          last_hooked = event_index;
          hook(engine, FaultPhase::before_step, event_index);
        }
        log.clear();
        Insp::set_log(engine, &log);
        const int r = Insp::certified_choose(engine, until_t, chosen);
        Insp::set_log(engine, nullptr);
        if (r == 1) {
          ++rep.rechecks_checked;
          refresh_now();
          verify_after({}, kinetic::EventQueue<T>::kAbsent);
          continue;
        }
        if (r == 0) {
          stop = !engine.error().empty()          ? kinetic::StopReason::error
                 : Insp::queue(engine).empty()    ? kinetic::StopReason::no_more_events
                                                  : kinetic::StopReason::until_reached;
          break;
        }
      } else if (Insp::recheck_due(engine, until_t)) {
        const std::uint32_t slot = Insp::queue(engine).top().slot;
        log.clear();
        Insp::set_log(engine, &log);
        Insp::process_recheck(engine);
        Insp::set_log(engine, nullptr);
        ++rep.rechecks_checked;
        refresh_now();
        verify_after({slot}, kinetic::EventQueue<T>::kAbsent);
        continue;
      }
      if (!engine.certified() && hook && last_hooked != event_index) {
        last_hooked = event_index;
        hook(engine, FaultPhase::before_step, event_index);
        continue;  // the queue may have changed: look at its top again
      }
      const kinetic::EventQueue<T>& queue = Insp::queue(engine);
      if (!engine.certified() && (queue.empty() || until_t < queue.top().time)) {
        stop = queue.empty() ? kinetic::StopReason::no_more_events : kinetic::StopReason::until_reached;
        break;
      }
      const kinetic::Event<T> ev = engine.certified() ? queue.at(chosen) : queue.top();
      VertexId a = 0, b = 0, pa = 0, pb = 0;
      const triangulation::Tds& tds = engine.tds();
      if (ev.kind == EventKind::flip || ev.kind == EventKind::hull) {
        const HalfEdge f = ev.kind == EventKind::hull ? Insp::resolve_hull_event(engine, ev.slot) : ev.slot;
        a = tds.origin(f);
        b = tds.target(f);
        pa = tds.apex(f);
        pb = tds.apex(tds.twin(f));
        if (engine.periodic()) {
          triangulation::Cell q[4];
          triangulation::quad_cells(tds, engine.corner_cells(), f, q);
          flip_diagonal = q[3] - q[2];  // the new diagonal pa -> pb
        }
      } else if (ev.kind == EventKind::disc_disc) {
        if (Insp::triangulated(engine)) {
          a = tds.origin(ev.slot);
          b = tds.target(ev.slot);
        } else {
          a = Insp::pairs(engine)[ev.slot].first;
          b = Insp::pairs(engine)[ev.slot].second;
        }
      } else {
        a = b = ev.slot - Insp::wall_slot0(engine);
      }
      check_pop(ev);
      log.clear();
      Insp::set_log(engine, &log);
      // The event step applies must be the one checked as the pop.
      bool other_applied = false;
      const bool ok = engine.step(until_t, [&](const kinetic::Engine<T>&, const kinetic::Event<T>& done) {
        other_applied = done.slot != ev.slot || done.kind != ev.kind;
      });
      // The time the event was applied at: the clock (certified mode: a tightened lower end).
      if (ok && !other_applied) account_pop_error(engine.now());
      pop_error.reset();
      if (other_applied) {
        ++rep.pop_mismatches;
        find(kinetic::to_string(ev.kind), slot_discs(ev.slot), "the engine applied another event than the one "
             "checked as its pop", 1, true);
      }
      if (ok && hook) hook(engine, FaultPhase::after_step, event_index);
      Insp::set_log(engine, nullptr);
      if (!ok) {
        // (Certified mode: the chosen event exactly after `until`.)
        stop = !engine.error().empty() ? kinetic::StopReason::error
               : engine.certified()    ? kinetic::StopReason::until_reached
                                       : kinetic::StopReason::no_more_events;
        break;
      }
      ++processed;
      ++rep.events_checked;
      refresh_now();
      std::vector<std::uint32_t> dep;
      std::uint32_t flipped = kinetic::EventQueue<T>::kAbsent;
      dependent_slots(ev, a, b, pa, pb, dep, flipped);
      // Certified mode: the clock is the lower end of the event's enclosure; when the
      // enclosure reaches past it, the event happens at its exact time F >= the clock.
      const bool from_event = engine.certified() && applied && now_d < to_dyadic(applied->hi);
      verify_after(std::move(dep), flipped, from_event);
      std::erase_if(pending, [&](const AppliedT& x) { return to_dyadic(x.hi) < now_d; });
      if (from_event) pending.push_back(*applied);
      if (opt.oracle_every > 0 && ++since_oracle >= opt.oracle_every) {
        since_oracle = 0;
        oracle_due = true;
      }
      if (oracle_due && state_check()) oracle_due = false;
    }
    refresh_now();
    if (!state_check() && deferred_last) {
      // The final check would come before the exact time of an event applied: counted.
      ++rep.oracle_unplaced;
      find("oracle", {}, "final state check not placed: halfway to the next event is before the exact time "
           "of an event applied", 1, false);
    }
    rep.stop_reason = stop == kinetic::StopReason::until_reached    ? "until"
                      : stop == kinetic::StopReason::max_events     ? "max_events"
                      : stop == kinetic::StopReason::no_more_events ? "no_more_events"
                                                                    : "error";
    rep.engine_error = engine.error();
    if (!rep.engine_error.empty()) find("engine", {}, "the engine stopped: " + rep.engine_error, 1, true);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return stop;
  }
};

template <class T>
ShadowVerifier<T>::ShadowVerifier(kinetic::Engine<T>& engine, const VerifyOptions& options)
    : s_(std::make_unique<State>(engine, options)) {
  const auto t0 = std::chrono::steady_clock::now();
  s_->initial();
  s_->seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class T>
ShadowVerifier<T>::~ShadowVerifier() = default;

template <class T>
void ShadowVerifier<T>::set_fault_hook(FaultHook<T> hook) {
  s_->hook = std::move(hook);
}

template <class T>
kinetic::StopReason ShadowVerifier<T>::run(double until, std::uint64_t max_events) {
  return s_->run(until, max_events);
}

template <class T>
VerifyReport ShadowVerifier<T>::report() const {
  VerifyReport r = s_->rep;
  r.worst = s_->worst.list();
  r.seconds = s_->seconds;
  r.sim_time = number::NumberTraits<T>::to_double(s_->engine.now());
  r.max_overlap_engine = s_->engine.max_overlap();
  return r;
}

template <class T>
VerifyReport verify_run(const kinetic::EngineConfig& config, const RunSpec& spec) {
  double base = -1, base_events = 0;
  if (spec.baseline) {
    kinetic::Engine<T> plain(config);
    const auto t0 = std::chrono::steady_clock::now();
    plain.run(spec.until, spec.max_events);
    base = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    base_events = static_cast<double>(plain.counts().total);
  }
  kinetic::Engine<T> engine(config);
  ShadowVerifier<T> verifier(engine, spec.options);
  verifier.run(spec.until, spec.max_events);
  VerifyReport r = verifier.report();
  r.baseline_seconds = base;
  r.baseline_events = base_events;
  return r;
}

}  // namespace kinetri::verify
