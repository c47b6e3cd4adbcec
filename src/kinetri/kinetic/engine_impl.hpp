// Engine<T> member definitions. Included only by the per-type instantiation files
// (engine_<type>.cpp), so the template is compiled once per number type.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ostream>
#include <limits>
#include <type_traits>
#include <unordered_set>
#include <utility>

#include <boost/math/constants/constants.hpp>

#include "kinetri/kinetic/certificates.hpp"
#include "kinetri/kinetic/engine.hpp"
#include "kinetri/kinetic/exact_geometry.hpp"
#include "kinetri/kinetic/certified_batch.hpp"
#include "kinetri/kinetic/flip_batch.hpp"
#include "kinetri/physics/impact.hpp"
#include "kinetri/physics/wall_roots.hpp"
#include "kinetri/triangulation/regular_triangulation.hpp"
#include "kinetri/triangulation/static_geometry.hpp"

namespace kinetri::kinetic {

using triangulation::HalfEdge;
using triangulation::kInfinite;
using triangulation::VertexId;

inline constexpr const char* kWallNames[4] = {"left", "right", "bottom", "top"};

namespace detail {
/// x as a C99 hex float (exact, for reproducers in messages).
template <class T>
std::string hexfloat(const T& x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", number::NumberTraits<T>::to_double(x));
  return buf;
}
}  // namespace detail
using detail::hexfloat;

namespace detail {
template <class T>
T sin_of(const T& x) {
  using std::sin;
  return sin(x);
}
template <class T>
T cos_of(const T& x) {
  using std::cos;
  return cos(x);
}
}  // namespace detail

template <class T>
Engine<T>::Engine(const EngineConfig& config) : config_(config) {
  if (!(config.restitution >= 0 && config.restitution <= 1))
    throw UnsupportedScene("restitution must be in [0, 1]");
  certified_ = config.certified;
  if (certified_ && !std::is_same_v<T, double>)
    throw UnsupportedScene("certified mode runs on double arithmetic (--number certified), not on " + Traits::name());
  // The impact laws, and from them the model: only what the scene requires.
  materials_ = std::max<std::uint32_t>(1, config.materials);
  if (config.laws.empty()) {
    laws_.assign(static_cast<std::size_t>(materials_) * materials_,
                 {Traits::from_double(config.restitution), T(0), T(0)});
    model_.inelastic = config.restitution < 1;
  } else {
    if (config.laws.size() != static_cast<std::size_t>(materials_) * materials_)
      throw UnsupportedScene("contact laws: expected " + std::to_string(materials_ * materials_) +
                             " entries (materials squared), got " + std::to_string(config.laws.size()));
    for (const ContactLaw& l : config.laws) {
      if (!(l.e >= 0 && l.e <= 1) || !(l.mu >= 0) || !std::isfinite(l.mu) || !(l.beta0 >= -1 && l.beta0 <= 1))
        throw UnsupportedScene("contact law out of range (e in [0, 1], mu >= 0, beta0 in [-1, 1])");
      laws_.push_back({Traits::from_double(l.e), Traits::from_double(l.mu), Traits::from_double(l.beta0)});
      model_.friction = model_.friction || l.mu > 0;
      model_.inelastic = model_.inelastic || l.e < 1 || l.mu > 0;
    }
  }
  for (const DiscInit& d : config.discs)
    if (d.material >= materials_) throw UnsupportedScene("disc material index out of range");
  for (const WallInit& w : config.walls) {
    if (w.material >= materials_) throw UnsupportedScene("wall material index out of range");
    model_.moving_walls = model_.moving_walls || w.normal.active();
    model_.sliding_walls = model_.sliding_walls || w.tangential.active();
  }
  model_.gravity = config.gx != 0 || config.gy != 0;
  model_.tc = model_.inelastic ? config.tc : 0;
  check_periodic_config();
  if (model_.inelastic && model_.gravity && !(config.tc > 0))
    throw UnsupportedScene(
        "inelastic impacts under gravity with tc = 0: a resting disc would make infinitely many impacts "
        "in finite time (inelastic collapse); give the TC model a duration tc > 0");
  // A resting contact with a wall (touching, no normal velocity, pushed into it by
  // gravity) needs a contact force, which event-driven hard discs do not have: the
  // impact would exchange nothing and recur at the same instant for ever. So would a
  // disc stopped dead on a floor by e = 0.
  if (model_.gravity) {
    for (std::size_t i = 0; i < config.discs.size(); ++i) {
      const DiscInit& d = config.discs[i];
      const double off[4] = {config.walls[0].normal.displacement_at(0), config.walls[1].normal.displacement_at(0),
                             config.walls[2].normal.displacement_at(0), config.walls[3].normal.displacement_at(0)};
      const bool rest[4] = {
          d.x - d.r == off[0] && d.vx == 0 && config.gx < 0 && !config.walls[0].normal.active(),
          d.x + d.r == config.width + off[1] && d.vx == 0 && config.gx > 0 && !config.walls[1].normal.active(),
          d.y - d.r == off[2] && d.vy == 0 && config.gy < 0 && !config.walls[2].normal.active(),
          d.y + d.r == config.height + off[3] && d.vy == 0 && config.gy > 0 && !config.walls[3].normal.active()};
      for (int k = 0; k < 4; ++k)
        if (rest[k])
          throw UnsupportedScene("disc " + std::to_string(i) + " starts at rest on the " + kWallNames[k] +
                                 " wall, pushed into it by gravity: a resting contact, which event-driven hard "
                                 "discs cannot hold (start it a little above, e.g. 1e-6 m, or give it a velocity)");
    }
    for (std::uint32_t k = 0; k < 4; ++k)
      for (const DiscInit& d : config.discs) {
        const std::size_t at = static_cast<std::size_t>(d.material) * materials_ + config.walls[k].material;
        if (!config.laws.empty() && at < config.laws.size() && config.laws[at].e == 0)
          throw UnsupportedScene(std::string("restitution 0 between a disc and the ") + kWallNames[k] +
                                 " wall under gravity: a disc stopped dead on a wall stays in a resting contact, "
                                 "which event-driven hard discs cannot hold; use e > 0");
      }
  }
  g_ = {Traits::from_double(config.gx), Traits::from_double(config.gy)};
  width_ = Traits::from_double(config.width);
  height_ = Traits::from_double(config.height);
  period_x_ = Traits::from_double(period_xd_);
  period_y_ = Traits::from_double(period_yd_);
  e_ = Traits::from_double(config.restitution);
  tc_ = Traits::from_double(model_.tc);
  dissipated_ = T(0);
  wall_work_ = T(0);
  now_ = T(0);
  {
    const T two_pi = T(2) * boost::math::constants::pi<T>();
    double f_max = 0;
    for (std::uint32_t k = 0; k < 4; ++k) {
      const Oscillation& o = config.walls[k].normal;
      const Oscillation& ot = config.walls[k].tangential;
      amp_[k] = Traits::from_double(o.amplitude);
      omega_[k] = two_pi * Traits::from_double(o.frequency);
      phase_[k] = Traits::from_double(o.phase);
      amp_t_[k] = Traits::from_double(ot.amplitude);
      omega_t_[k] = two_pi * Traits::from_double(ot.frequency);
      phase_t_[k] = Traits::from_double(ot.phase);
      if (o.active()) f_max = std::max(f_max, o.frequency);
    }
    // One search covers at most a quarter period of the fastest wall; a disc whose
    // contact lies further ahead is searched again then (most discs have another event
    // long before).
    wall_horizon_ = Traits::from_double(f_max > 0 ? 0.25 / f_max : 0.0);
  }
  const std::size_t n = config.discs.size();
  disc_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const DiscInit& d = config.discs[i];
    disc_[i].motion = {Traits::from_double(d.x), Traits::from_double(d.y), Traits::from_double(d.vx),
                       Traits::from_double(d.vy), T(0)};
    disc_[i].r = Traits::from_double(d.r);
    disc_[i].material = d.material;
    m_.push_back(Traits::from_double(d.mass));
    w0_.push_back(Traits::from_double(d.w));
  }
  // No rotation state without friction: the spins are then constant, and so is their energy.
  rot_const_ = T(0);
  if (model_.friction) {
    w_ = w0_;
  } else {
    for (std::size_t i = 0; i < n; ++i) rot_const_ += m_[i] * radius(i) * radius(i) * w0_[i] * w0_[i] / T(4);
  }
  if (model_.tc > 0) last_impact_.assign(n, -std::numeric_limits<T>::infinity());
  // The initial positions are doubles for every T, so the initial triangulation is the
  // same exact one for every number type.
  // Three discs or fewer: all pairs (a single triangle cannot be repaired by flips when
  // it turns over; with four or more discs that cannot happen without an earlier event).
  if (periodic_) {
    build_periodic_triangulation();
  } else if (n >= 4 && config.detection == EngineConfig::Detection::triangulation) {
    std::vector<geometry::Disc<double>> discs(n);
    for (std::size_t i = 0; i < n; ++i) discs[i] = {config.discs[i].x, config.discs[i].y, config.discs[i].r};
    const triangulation::StaticGeometry geometry(discs);
    const triangulation::BuildResult built = triangulation::build_incremental(tds_, geometry);
    if (!built.ok) throw UnsupportedScene("initial triangulation failed: " + built.error);
    if (!built.hidden.empty())
      throw UnsupportedScene("initial triangulation hides disc " + std::to_string(built.hidden[0]) +
                             ": discs overlap");
    triangulated_ = built.dimension == 2;
  }
  std::size_t edge_slots = 0;
  if (triangulated_) {
    edge_slots = 3 * tds_.face_capacity();
  } else {
    tds_.clear(0);
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t j = i + 1; j < n; ++j) pairs_.emplace_back(i, j);
    edge_slots = pairs_.size();
  }
  wall_slot0_ = static_cast<std::uint32_t>(edge_slots);
  stamp_ = 1;  // every disc's cache is stale (its stamp is 0)
  queue_.resize(edge_slots + n);
  if (certified_) {
    upper_.assign(edge_slots + n, std::numeric_limits<double>::infinity());
    origin_.assign(edge_slots + n, 0.0);
    flags_.assign(edge_slots + n, 0);
    slot_exact_.assign(edge_slots + n, nullptr);
    ccache_.resize(n);
    ccache_stamp_.assign(n, 0);
    moving_wall_.assign(n, {std::numeric_limits<double>::infinity(), 0});
  }
  build_schedule();
}

template <class T>
[[gnu::always_inline]] inline typename Engine<T>::Moving Engine<T>::moving(VertexId v) const {
  // Inlined: two Horner steps of the disc's one cache line.
  const DiscState& d = disc_[v];
  return {d.motion.position_at(now_, g_), d.motion.velocity_at(now_, g_), d.r};
}

template <class T>
[[gnu::always_inline]] inline void Engine<T>::prefetch_disc(VertexId v) const {
  if (v == kInfinite) return;
  __builtin_prefetch(&disc_[v]);  // the disc's one line
}

template <class T>
void Engine<T>::prefetch_next_event() const {
  // At N = 1e5 an event's first reads (its discs' records, then their faces) miss the caches
  // one after the other. The next event is almost always the earliest of the root's
  // children now: the ~20 events this one schedules lie a mean free time ahead, the runner-up
  // about N times closer. Its slot's discs load while this event is applied.
  const std::vector<Event<T>>& heap = queue_.heap();
  const std::size_t end = std::min<std::size_t>(heap.size(), 1 + EventQueue<T>::kArity);
  if (end < 2) return;
  std::size_t m = 1;
  for (std::size_t c = 2; c < end; ++c)
    if (EventQueue<T>::less(heap[c], heap[m])) m = c;
  const std::uint32_t s = heap[m].slot;
  if (s >= wall_slot0_) {
    prefetch_disc(s - wall_slot0_);
  } else {
    prefetch_disc(tds_.origin(s));
    prefetch_disc(tds_.target(s));
  }
}

template <class T>
void Engine<T>::build_schedule() {
  if (triangulated_) {
    tds_.for_each_edge([&](HalfEdge h) { schedule(h, false); });
  } else {
    for (std::uint32_t s = 0; s < pairs_.size(); ++s) schedule_pair(s, pairs_[s].first, pairs_[s].second);
  }
  for (std::uint32_t i = 0; i < disc_.size(); ++i) schedule_wall(i);
}

template <class T>
void Engine<T>::schedule_pair(std::uint32_t slot, std::uint32_t i, std::uint32_t j) {
  if (certified_) return schedule_pair_certified(slot, i, j);
  const Moving a = moving(i), b = moving(j);
  const std::optional<T> tc = contact_time(a.p, a.v, a.r, b.p, b.v, b.r);
  if (tc) queue_.set({now_ + *tc, EventKind::disc_disc, slot, 0});
  else queue_.erase(slot);
}

template <class T>
void Engine<T>::schedule_edge(HalfEdge h, bool just_flipped, std::uint32_t rechecks_left) {
  if (periodic_) return schedule_periodic_edge(h, just_flipped, rechecks_left);
  // Only an edge's slot (its smaller half-edge) ever holds its event: a flip, the one
  // change of pairing (on the plane and the torus), erases both half-edges of the five
  // edges it changes before they are scheduled again (apply_flip), and a rebuild erases
  // every edge's; so the twin needs no erase here (triangulation_is_valid checks this,
  // events_at_edge_slots, wherever the tests check the structure).
  const HalfEdge slot = edge_slot(h);
  const HalfEdge tw = tds_.twin(slot);
  const VertexId u = tds_.origin(slot), w = tds_.target(slot);
  const VertexId a = tds_.apex(slot), b = tds_.apex(tw);

  std::optional<T> t_cert;
  EventKind kind = EventKind::flip;
  bool tentative = false;
  std::optional<T> t_contact;
  if (u == kInfinite || w == kInfinite) {
    // A spoke x -> infinity: the hull, in counterclockwise order p -> x -> q, must stay
    // convex at x: orient(p, x, q) > 0 while valid.
    kind = EventKind::hull;
    const VertexId x = u == kInfinite ? w : u;
    const VertexId p = u == kInfinite ? a : b, q = u == kInfinite ? b : a;
    t_cert = first_failure_time(orient_certificate(moving(p), moving(x), moving(q)), just_flipped);
  } else {
    const Moving mu = moving(u);
    const Moving mw = moving(w);
    t_contact = contact_time(mu.p, mu.v, mu.r, mw.p, mw.v, mw.r);
    if (a == kInfinite || b == kInfinite) {
      // A hull edge: its finite face must stay counterclockwise.
      kind = EventKind::hull;
      t_cert = b == kInfinite ? first_failure_time(orient_certificate(mu, mw, moving(a)), just_flipped)
                              : first_failure_time(orient_certificate(mw, mu, moving(b)), just_flipped);
    } else {
      // An interior edge stays legal while b is outside the power circle of (u, w, a).
      // Most such certificates are replaced (a disc of the four collides) long before
      // they fail, so the failure time is first bounded cheaply: a recheck at a time
      // before which it cannot fail; the exact solve runs only if it survives.
      const polynomial::Polynomial<T> c = flip_certificate(mu, mw, moving(a), moving(b));
      const double bound = rechecks_left == 0 || just_flipped ? 0.0 : no_root_before(c);
      if (bound > 0) {
        tentative = true;
        if (bound < std::numeric_limits<double>::infinity()) t_cert = Traits::from_double(bound);
      } else {
        t_cert = first_failure_time(c, just_flipped);
      }
    }
  }
  set_edge_event(slot, t_contact, t_cert, kind, tentative, rechecks_left);
}

template <class T>
[[gnu::always_inline]] inline void Engine<T>::set_edge_event(std::uint32_t slot, const std::optional<T>& t_contact,
                                                             const std::optional<T>& t_cert, EventKind kind,
                                                             bool tentative, std::uint32_t rechecks_left) {
  if (t_contact && (!t_cert || *t_contact < *t_cert)) {
    queue_.set({now_ + *t_contact, EventKind::disc_disc, slot, 0});
  } else if (t_cert) {
    queue_.set({now_ + *t_cert, kind, slot, tentative ? rechecks_left : 0u});
  } else {
    queue_.erase(slot);
  }
}

template <class T>
[[gnu::always_inline]] inline void Engine<T>::set_batched_edge_event(std::uint32_t slot, const double* r,
                                                                     bool contact_allowed) {
  // schedule_edge's interior branch from the batch's fields (field f at r[4 f]): the contact
  // where there is one, the bound as a recheck, or the exact failure when there is no bound.
  std::optional<T> t_contact;
  if (r[28] != 0 && contact_allowed) t_contact = T(r[24]);
  const double bound = r[20];
  std::optional<T> t_cert;
  const bool tentative = bound > 0;
  if (tentative) {
    if (bound < std::numeric_limits<double>::infinity()) t_cert = T(bound);
  } else {
    const T d[5] = {T(r[0]), T(r[4]), T(r[8]), T(r[12]), T(r[16])};  // double only: the same values
    t_cert = first_failure_time(polynomial::Polynomial<T>::negated(d), false);
  }
  set_edge_event(slot, t_contact, t_cert, EventKind::flip, tentative, kRechecks);
}

template <class T>
void Engine<T>::schedule_touched() {
#ifdef KINETRI_POWER_AVX2
  if constexpr (std::is_same_v<T, double>) {
    if (detail::have_avx2()) {
      // The torus (the plane has schedule_touched_plane): first every edge's quadrilateral
      // (no hull: every edge is batched, its discs taken as the images its cells say), then
      // the certificates and bounds four edges at a time, then schedule_edge's decisions edge
      // by edge in touched_'s order. Nothing the kernel reads changes in between (no disc
      // moves, the triangulation stays), so each edge gets the numbers its schedule_edge call
      // would compute and the queue sees the same calls in the same order.
      const std::size_t n = touched_.size();
      batch_discs_.resize(4 * n);
      // schedule_periodic_edge's quadrilateral: u as it is, w, a and b as the images its
      // cells say (image_of, the same values), and no contact across a padded seam.
      batch_images_.resize(4 * n);
      batch_padded_.resize(n);
      for (std::size_t e = 0; e < n; ++e) {
        const HalfEdge slot = edge_slot(touched_[e]);
        const HalfEdge tw = tds_.twin(slot);
        triangulation::Cell q[4];
        triangulation::quad_cells(tds_, cells_, slot, q);
        Moving* img = &batch_images_[4 * e];
        img[0] = moving(tds_.origin(slot));
        img[1] = image_of(tds_.target(slot), q[1]);
        img[2] = image_of(tds_.apex(slot), q[2]);
        img[3] = image_of(tds_.apex(tw), q[3]);
        batch_padded_[e] = q[1].x * padded_.x + q[1].y * padded_.y != 0;
        for (int k = 0; k < 4; ++k) batch_discs_[4 * e + k] = &img[k];
      }
      batch_out_.resize(detail::flip_batch_size(n));
      // Eight edges a vector where the CPU has AVX-512 (the same bits, the same layout).
      if (n > 0) {
        if (detail::have_avx512()) detail::flip_bounds_avx512(batch_discs_.data(), n, batch_out_.data());
        else detail::flip_bounds_avx2(batch_discs_.data(), n, batch_out_.data());
      }
      for (std::size_t e = 0; e < n; ++e) {
        // schedule_edge(touched_[e], false) from here on, its interior branch (no erase of
        // the twin: schedule_edge says why).
        const HalfEdge slot = edge_slot(touched_[e]);
        set_batched_edge_event(slot, &batch_out_[detail::flip_batch_index(e, 0)], !batch_padded_[e]);
      }
      return;
    }
  }
#endif
  for (HalfEdge h : touched_) schedule_edge(h, false);
}

template <class T>
void Engine<T>::touch_edge(HalfEdge h) {
  const HalfEdge slot = edge_slot(h);
  const HalfEdge tw = tds_.twin(slot);
  touched_plane_.push_back({slot, tw, tds_.origin(slot), tds_.target(slot), tds_.apex(slot), tds_.apex(tw)});
}

template <class T>
template <class SkipAt, class SkipOpposite, class Seen>
[[gnu::always_inline]] inline void Engine<T>::touch_link(VertexId c, SkipAt&& skip_at, SkipOpposite&& skip_opposite,
                                                         Seen&& seen) {
  // Around c, tds_.for_each_outgoing's half-edges h_n = c -> x_n, h_(n+1) = twin(prev(h_n)),
  // face n = (c, x_n, x_(n+1)): so twin(h_n) = prev(h_(n-1)), the half-edge x_n -> c of face
  // n - 1, whose apex is x_(n-1). Edge c x_n's quadrilateral is (c, x_n, x_(n+1), x_(n-1))
  // seen from h_n; edge x_n x_(n+1) (next(h_n)) has apex c and across it its twin's apex,
  // the one load a face beyond the walk's own. Each edge is taken from its slot's side
  // (the smaller half-edge), as schedule_edge(slot) reads it.
  // next and prev without branches (GCC made branches of triangulation::next and prev here,
  // on h % 3, a half-edge's place in its face, which the walk meets in no pattern), and each
  // edge's side taken without one either (h < twin(h) has no pattern either).
  const auto next = [](HalfEdge e) { return e + 1 - 3 * HalfEdge(e % 3 == 2); };
  const auto prev = [](HalfEdge e) { return e - 1 + 3 * HalfEdge(e % 3 == 0); };
  const auto push = [this](HalfEdge e, HalfEdge t, VertexId u, VertexId w, VertexId a, VertexId b) {
    // {e, t, u, w, a, b} from e's side, or {t, e, w, u, b, a} from t's: the slot's.
    const std::uint32_t m = -std::uint32_t(t < e);
    const std::uint32_t ds = (e ^ t) & m, dv = (u ^ w) & m, da = (a ^ b) & m;
    touched_plane_.push_back({e ^ ds, t ^ ds, u ^ dv, w ^ dv, a ^ da, b ^ da});
  };
  const HalfEdge start = tds_.edge_of(c);
  if (start == triangulation::kNoEdge) return;
  HalfEdge h = start;
  HalfEdge tw = tds_.twin(h);
  VertexId xm = tds_.origin(prev(tw)), x = tds_.origin(next(h));
  do {
    const HalfEdge k = next(h), p = prev(h);
    const VertexId y = tds_.origin(p);
    if (!skip_at(x)) push(h, tw, c, x, y, xm);
    if (!skip_opposite(x, y)) {
      const HalfEdge kt = tds_.twin(k);
      push(k, kt, x, y, c, tds_.origin(prev(kt)));
    }
    seen(x, y);
    tw = p;
    xm = x;
    x = y;
    h = tds_.twin(p);
  } while (h != start);
}

template <class T>
void Engine<T>::schedule_touched_plane() {
#ifdef KINETRI_POWER_AVX2
  if constexpr (std::is_same_v<T, double>) {
    if (detail::have_avx2()) {
      // schedule_touched's batch on the plane, each edge's slot, twin and discs as
      // touched_plane_ holds them.
      const std::size_t n = touched_plane_.size();
      batch_index_.resize(n);
      batch_free_.resize(4 * n);
      std::uint32_t m = 0;
      for (std::size_t e = 0; e < n; ++e) {
        const TouchedEdge& q = touched_plane_[e];
        if (q.u == kInfinite || q.w == kInfinite || q.a == kInfinite || q.b == kInfinite) {
          batch_index_[e] = kNotBatched;
          continue;
        }
        batch_index_[e] = m;
        const FreeDisc<T>** out = &batch_free_[4 * m];
        out[0] = &disc_[q.u];
        out[1] = &disc_[q.w];
        out[2] = &disc_[q.a];
        out[3] = &disc_[q.b];
        ++m;
      }
      batch_out_.resize(detail::flip_batch_size(m));
      if (m > 0) {
        // Eight edges a vector where the CPU has AVX-512 (the same bits, the same layout).
        if (detail::have_avx512()) detail::flip_bounds_avx512(batch_free_.data(), m, now_, g_, batch_out_.data());
        else detail::flip_bounds_avx2(batch_free_.data(), m, now_, g_, batch_out_.data());
      }
      for (std::size_t e = 0; e < n; ++e) {
        const TouchedEdge& q = touched_plane_[e];
        const std::uint32_t k = batch_index_[e];
        if (k == kNotBatched) {
          schedule_edge(q.slot, false);
          continue;
        }
        // schedule_edge(q.slot, false) from here on, its interior branch (no erase of the
        // twin: schedule_edge says why).
        set_batched_edge_event(q.slot, &batch_out_[detail::flip_batch_index(k, 0)], true);
      }
      return;
    }
  }
#endif
  for (const TouchedEdge& e : touched_plane_) schedule_edge(e.slot, false);
}

template <class T>
T Engine<T>::wall_offset(std::uint32_t k, const T& t) const {
  // An oscillation with A = 0 or f = 0 is no motion, whatever its phase (the scene format's rule).
  if (number::sign_of(amp_[k]) == Sign::zero || number::sign_of(omega_[k]) == Sign::zero) return T(0);
  return amp_[k] * detail::sin_of(T(omega_[k] * t + phase_[k]));
}

template <class T>
Vec2<T> Engine<T>::wall_velocity(std::uint32_t k, const T& t) const {
  const T zero(0);
  const bool moving = number::sign_of(amp_[k]) != Sign::zero && number::sign_of(omega_[k]) != Sign::zero;
  const bool sliding = number::sign_of(amp_t_[k]) != Sign::zero && number::sign_of(omega_t_[k]) != Sign::zero;
  const T vn = moving ? T(amp_[k] * omega_[k] * detail::cos_of(T(omega_[k] * t + phase_[k]))) : zero;
  const T vt = sliding ? T(amp_t_[k] * omega_t_[k] * detail::cos_of(T(omega_t_[k] * t + phase_t_[k]))) : zero;
  return k < 2 ? Vec2<T>{vn, vt} : Vec2<T>{vt, vn};
}

template <class T>
void Engine<T>::schedule_wall(std::uint32_t i) {
  if (wall_k0_ == wall_k1_) return;  // no walls (the torus)
  if (certified_) return schedule_wall_certified(i);
  const Moving d = moving(i);
  // Gap to each wall's rest line as a quadratic in the time since now, c0 + c1 t + c2 t^2;
  // the wall's displacement along +x / +y closes the left and bottom gaps and opens the
  // right and top ones.
  const T half(0.5);
  const T gaps[4][3] = {
      {d.p.x - d.r, d.v.x, g_.x * half},                  // left, x = 0
      {width_ - d.r - d.p.x, -d.v.x, -g_.x * half},       // right, x = width
      {d.p.y - d.r, d.v.y, g_.y * half},                  // bottom, y = 0
      {height_ - d.r - d.p.y, -d.v.y, -g_.y * half},      // top, y = height
  };
  std::optional<T> best;
  std::uint32_t best_wall = 0;
  std::optional<T> recheck;  // a moving-wall search that ran out before finding a contact
  for (std::uint32_t k = wall_k0_; k < wall_k1_; ++k) {  // the walls that exist (a cylinder has two)
    const T toward = k % 2 == 0 ? T(1) : T(-1);  // +offset closes the left/bottom gap
    std::optional<T> t;
    if (number::sign_of(amp_[k]) == Sign::zero || number::sign_of(omega_[k]) == Sign::zero) {
      t = wall_contact_time(gaps[k][0], gaps[k][1], gaps[k][2]);
    } else {
      const T theta = omega_[k] * now_ + phase_[k];
      const T s = detail::sin_of(theta), c = detail::cos_of(theta);
      const physics::WallGap<T> g{gaps[k][0], gaps[k][1], gaps[k][2], amp_[k], omega_[k], toward * s, toward * c};
      // While the disc's free flight stays beyond the wall's reach A no contact can
      // happen (a closed form, ~30 ns): recheck then instead of searching now, since
      // most discs have another event before they get there.
      // (A bound too small to move the clock, now + clear == now, would recheck for ever.)
      const T clear = physics::no_wall_contact_before(g);
      if (now_ < T(now_ + clear)) {
        if (!(clear == std::numeric_limits<T>::infinity()) && (!recheck || clear < *recheck)) recheck = clear;
        continue;
      }
      const physics::WallSearch<T> found = physics::first_wall_contact(g, wall_horizon_);
      t = found.contact;
      if (!t && !(found.searched_to == std::numeric_limits<T>::infinity())) {
        if (!(now_ < T(now_ + found.searched_to))) {
          error_ = "the contact search of disc " + std::to_string(i) + " with the " + kWallNames[k] +
                   " wall made no progress at t = " + std::to_string(Traits::to_double(now_)) + " (gap " +
                   hexfloat(g.c0) + " + " + hexfloat(g.c1) + " t + " + hexfloat(g.c2) + " t^2 - " + hexfloat(g.amplitude) +
                   " sin(" + hexfloat(g.omega) + " t + phi), sin phi " + hexfloat(g.sin_phase) + ", cos phi " +
                   hexfloat(g.cos_phase) + "; searched to " + hexfloat(found.searched_to) + ")";
          wall_search_stuck_ = true;
        } else if (!recheck || found.searched_to < *recheck) {
          recheck = found.searched_to;
        }
      }
    }
    if (t && (!best || *t < *best)) {
      best = t;
      best_wall = k;
    }
  }
  if (recheck && (!best || *recheck < *best))
    queue_.set({now_ + *recheck, EventKind::disc_wall, wall_slot(i), kWallRecheck});
  else if (best) queue_.set({now_ + *best, EventKind::disc_wall, wall_slot(i), best_wall});
  else queue_.erase(wall_slot(i));
}

template <class T>
void Engine<T>::collect_edges(std::uint32_t i) {
  // Every certificate that reads disc i: edges at i, and edges opposite i in its faces.
  tds_.for_each_outgoing(i, [&](HalfEdge h) {
    touched_.push_back(edge_slot(h));
    touched_.push_back(edge_slot(triangulation::next(h)));
  });
}

template <class T>
bool Engine<T>::collect_edges_sorted(std::uint32_t i, std::uint32_t j) {
  // collect_edges(i), collect_edges(j), sorted and unique, as the plane's branch of
  // reschedule_discs collects them: its sets are the same (its comment says why) and
  // about a quarter smaller (no edge twice but in rare separating triangles, which
  // std::unique still removes), so sorting them is cheaper (~18 ids instead of ~24;
  // std::sort: an insertion sort measured dearer, the ids come far from sorted).
  // Needs edge ij when j != i (a collision's discs always have it); false (nothing
  // collected for sure) without it.
  touched_.clear();
  VertexId x1 = kInfinite, x2 = kInfinite;  // the apexes of edge ij, when j != i
  bool adjacent = j == i;
  tds_.for_each_outgoing(i, [&](HalfEdge h) {
    const HalfEdge k = triangulation::next(h);
    touched_.push_back(edge_slot(h));
    touched_.push_back(edge_slot(k));
    if (tds_.origin(k) == j) {
      x1 = tds_.target(k);
      adjacent = true;
    } else if (tds_.target(k) == j) {
      x2 = tds_.origin(k);
    }
  });
  if (!adjacent) return false;
  if (j != i) {
    tds_.for_each_outgoing(j, [&](HalfEdge h) {
      const HalfEdge k = triangulation::next(h);
      const VertexId x = tds_.origin(k), y = tds_.target(k);
      if (x != i && x != x1 && x != x2) touched_.push_back(edge_slot(h));
      if (x != i && y != i) touched_.push_back(edge_slot(k));
    });
  }
  std::sort(touched_.begin(), touched_.end());
  touched_.erase(std::unique(touched_.begin(), touched_.end()), touched_.end());
  return true;
}

template <class T>
void Engine<T>::reschedule_discs(std::uint32_t i, std::uint32_t j) {
  if (triangulated_ && !certified_ && !periodic_) {
    // Each edge once, without sorting: the edges at i and those opposite i in its faces
    // are all distinct (i's link is a cycle of distinct vertices), and so are j's. The
    // two sets share the edges that contain i and, for the two faces (i, j, x), the
    // edges j-x (opposite i there, and at j): j's side skips both kinds. The order of
    // the calls changes the heap's layout only, never its top (the queue's order is
    // total), so the event sequence is the one of sorted order. (A duplicate would only
    // schedule an edge twice, to the same event; none is ever missed.)
    // Each edge is read off the walk (its slot, twin and quadrilateral: touch_link), as
    // schedule_edge(slot) would derive them.
    touched_plane_.clear();
    VertexId x1 = kInfinite, x2 = kInfinite;  // the apexes of edge ij, when j != i
    touch_link(
        i, [](VertexId) { return false; }, [](VertexId, VertexId) { return false; },
        [&](VertexId x, VertexId y) {
          if (x == j) x1 = y;
          else if (y == j) x2 = x;
          prefetch_disc(x);  // i's neighbours: every certificate here reads some of them
        });
    if (j != i) {
      touch_link(
          j, [&](VertexId x) { return x == i || x == x1 || x == x2; },
          [&](VertexId x, VertexId y) { return x == i || y == i; }, [&](VertexId x, VertexId) { prefetch_disc(x); });
    }
    // Memory first (N = 1e5: the heap and the discs' arrays are beyond the caches): start
    // loading every queue entry these reschedules touch, so the loads overlap instead of
    // each schedule_edge waiting for its own. No effect on any result. Only from
    // kPrefetchNextFrom discs, as prefetch_next_event: below that everything stays in the caches.
    if (disc_.size() >= kPrefetchNextFrom)
    for (const TouchedEdge& e : touched_plane_) {
      queue_.prefetch(e.slot);
      queue_.prefetch_position(e.twin);  // schedule_edge erases the twin slot
    }
    schedule_touched_plane();
  } else if (triangulated_ && !periodic_ && collect_edges_sorted(i, j)) {
    schedule_touched_certified();
  } else if (triangulated_) {
    touched_.clear();
    collect_edges(i);
    if (j != i) collect_edges(j);
    std::sort(touched_.begin(), touched_.end());  // each edge once, in a fixed order
    touched_.erase(std::unique(touched_.begin(), touched_.end()), touched_.end());
    if (certified_) {
      schedule_touched_certified();
    } else {
      schedule_touched();  // the torus (the plane took the branch above)
    }
  } else {
    for (std::uint32_t s = 0; s < pairs_.size(); ++s)
      if (pairs_[s].first == i || pairs_[s].second == i || pairs_[s].first == j || pairs_[s].second == j)
        schedule_pair(s, pairs_[s].first, pairs_[s].second);
  }
  schedule_wall(i);
  if (j != i) schedule_wall(j);
}

template <class T>
HalfEdge Engine<T>::resolve_hull_event(HalfEdge h) const {
  using triangulation::next;
  using triangulation::prev;
  if (tds_.origin(h) == kInfinite || tds_.target(h) == kInfinite) return h;  // a spoke
  const HalfEdge f = tds_.apex(h) == kInfinite ? tds_.twin(h) : h;  // in the finite face (u, w, a)
  // An ear: a is a hull vertex next to u or w. Its hull-edge certificate orient(u, w, a)
  // is the spoke certificate of the middle vertex, and the spoke flip is the repair
  // (flipping the hull edge would give a a second edge to infinity).
  const bool w_middle = tds_.apex(tds_.twin(next(f))) == kInfinite;  // w -> a is a hull edge
  const bool u_middle = tds_.apex(tds_.twin(prev(f))) == kInfinite;  // a -> u is a hull edge
  if (!w_middle && !u_middle) return h;
  const VertexId middle = w_middle ? tds_.target(f) : tds_.origin(f);
  HalfEdge spoke = h;
  tds_.for_each_outgoing(middle, [&](HalfEdge k) {
    if (tds_.target(k) == kInfinite) spoke = k;
  });
  return spoke;
}

template <class T>
bool Engine<T>::apply_flip(HalfEdge h) {
  using triangulation::next;
  using triangulation::prev;
  const HalfEdge g = tds_.twin(h);
  const std::optional<T> diagonal_failure = std::exchange(diagonal_failure_, std::nullopt);
  flip_exact_.reset();
  // The new diagonal must not exist yet; it can only when the arithmetic has ordered
  // events inconsistently. Stop with a message rather than corrupt the structure.
  const VertexId pa = tds_.apex(h), pb = tds_.apex(g);
  const bool hull_flip = pa == kInfinite || pb == kInfinite || tds_.origin(h) == kInfinite || tds_.target(h) == kInfinite;
  bool exists = false;
  if (periodic_) {
    if (periodic_flip_joins_an_image(h)) return false;  // error_ says why
    exists = periodic_diagonal_exists(h);
  } else {
    exists = pa == pb;
    tds_.for_each_outgoing(pa, [&](HalfEdge k) { exists = exists || tds_.target(k) == pb; });
  }
  // A degenerate event (several certificates vanishing at once, e.g. a disc crossing a
  // permanently collinear chain): no flip repairs it, rebuild (degenerate_event.hpp).
  if (!periodic_ && (exists || flip_leaves_flat_face(h))) return error_.empty() && rebuild_after_degenerate_event(h);
  if (flip_exact_ && defer_flip_to_exact_failure(h)) return true;  // T's root came early (finding 15)
  if (exists) {
    error_ = "inconsistent flip of edge " + std::to_string(tds_.origin(h)) + "-" +
             std::to_string(tds_.target(h)) + " at t = " + std::to_string(Traits::to_double(now_)) +
             ": its other diagonal is already an edge (" + Traits::name() + " ordered two events wrongly)";
    return false;
  }
  const HalfEdge around[4] = {next(h), prev(h), next(g), prev(g)};
  queue_.erase(h);
  queue_.erase(g);
  for (HalfEdge k : around) {
    queue_.erase(k);
    queue_.erase(tds_.twin(k));
  }
  const HalfEdge diagonal = periodic_ ? triangulation::flip_periodic(tds_, cells_, h) : tds_.flip(h);
  // The new diagonal's certificate is the old one negated: it just became valid.
  schedule(diagonal, true);
  if (diagonal_failure) {
    // A flip at the clock decided exactly (drop_spurious_flip_at_clock, finding 13): the
    // diagonal's exact failure replaces T's event when T's is later by more than the window.
    const HalfEdge slot = edge_slot(diagonal);
    const T window = Traits::from_double(0x1p-20 * std::max(1.0, std::fabs(Traits::to_double(now_))));
    if (!queue_.contains(slot) || T(*diagonal_failure + window) < queue_.at(slot).time)
      queue_.set({*diagonal_failure, EventKind::flip, slot, 0});
  }
  if (!periodic_) {
    // The same four schedule_edge (or schedule_edge_certified) calls in this order, their
    // certificates batched.
    if (certified_) {
      touched_.assign({h, g, around[0], around[2]});
      schedule_touched_certified();
    } else {
      touched_plane_.clear();
      for (HalfEdge k : {h, g, around[0], around[2]}) touch_edge(k);
      schedule_touched_plane();
    }
  } else {
    schedule(h, false);
    schedule(g, false);
    schedule(around[0], false);
    schedule(around[2], false);
  }
  // A flip whose new faces were decided exactly (flip_leaves_flat_face): their certificates
  // take their exact failures when T's events come later (finding 14, degenerate_event.hpp);
  // so do those of a hull or spoke flip that leaves one of them due at once (finding 16).
  if (hull_flip && !flip_exact_ && !certified_ && !periodic_) hull_flip_leaves_an_imminent_event(diagonal);
  if (flip_exact_) return take_exact_failures_after_flip(diagonal);
  return true;
}

template <class T>
typename Engine<T>::LawT Engine<T>::law(std::uint32_t i, std::uint32_t j, bool wall) {
  if (model_.tc > 0) {
    // The TC model: elastic and frictionless when a partner had an impact within tc.
    const bool recent = now_ - last_impact_[i] < tc_ || (!wall && now_ - last_impact_[j] < tc_);
    last_impact_[i] = now_;
    if (!wall) last_impact_[j] = now_;
    if (recent) {
      ++tc_impacts_;
      return {T(1), T(0), T(0)};
    }
  }
  const std::uint32_t mi = disc_[i].material;
  const std::uint32_t mj = wall ? config_.walls[j].material : disc_[j].material;
  return laws_[static_cast<std::size_t>(mi) * materials_ + mj];
}

template <class T>
void Engine<T>::apply_collision(std::uint32_t i, std::uint32_t j) {
  disc_[i].motion.advance_to(now_, g_);
  disc_[j].motion.advance_to(now_, g_);
  Motion<T>& a = disc_[i].motion;
  Motion<T>& b = disc_[j].motion;
  const Vec2<T> d = periodic_ ? Vec2<T>{a.x - (b.x + image_.x), a.y - (b.y + image_.y)}
                               : Vec2<T>{a.x - b.x, a.y - b.y};
  {
    const double d2d = Traits::to_double(d.x * d.x + d.y * d.y);
    const double sd = Traits::to_double(radius(i) + radius(j));
    max_overlap_ = std::max(max_overlap_, sd - std::sqrt(d2d));
  }
  const LawT l = law(i, j, false);
  const T zero(0);
  const physics::Body<T> b1{{a.vx, a.vy}, model_.friction ? w_[i] : zero, m_[i], radius(i)};
  const physics::Body<T> b2{{b.vx, b.vy}, model_.friction ? w_[j] : zero, m_[j], radius(j)};
  const physics::Impact<T> out = physics::disc_disc_impact(b1, b2, d, physics::Law<T>{l.e, l.mu, l.beta0});
  if (!out.applied) return;  // receding by round-off: nothing to exchange
  if (impact_observer_)
    impact_observer_({now_, i, j, false, d, {a.x, a.y},
                      {m_[i] * (out.v1.x - a.vx), m_[i] * (out.v1.y - a.vy)}});
  a.vx = out.v1.x;
  a.vy = out.v1.y;
  b.vx = out.v2.x;
  b.vy = out.v2.y;
  if (model_.friction) {
    w_[i] = out.w1;
    w_[j] = out.w2;
  }
  if (model_.inelastic) dissipated_ += out.dissipated;
  if (out.sticking) ++sticking_impacts_;
  else if (l.mu > T(0)) ++sliding_impacts_;
}

template <class T>
void Engine<T>::apply_wall(std::uint32_t i, std::uint32_t wall) {
  disc_[i].motion.advance_to(now_, g_);
  Motion<T>& d = disc_[i].motion;
  const T off = wall_offset(wall, now_);
  const T gap = wall == 0 ? d.x - radius(i) - off : wall == 1 ? width_ + off - radius(i) - d.x
              : wall == 2 ? d.y - radius(i) - off : height_ + off - radius(i) - d.y;
  max_overlap_ = std::max(max_overlap_, -Traits::to_double(gap));
  const LawT l = law(i, wall, true);
  const T zero(0), one(1);
  static const int normals[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  const Vec2<T> n{T(normals[wall][0]), T(normals[wall][1])};
  const physics::Body<T> b{{d.vx, d.vy}, model_.friction ? w_[i] : zero, m_[i], radius(i)};
  const physics::WallImpact<T> out =
      physics::disc_wall_impact(b, n, wall_velocity(wall, now_), physics::Law<T>{l.e, l.mu, l.beta0});
  (void)one;
  if (!out.applied) return;
  if (impact_observer_)
    impact_observer_({now_, i, wall, true, {radius(i) * n.x, radius(i) * n.y}, {d.x, d.y},
                      {m_[i] * (out.v.x - d.vx), m_[i] * (out.v.y - d.vy)}});
  d.vx = out.v.x;
  d.vy = out.v.y;
  if (model_.friction) w_[i] = out.w;
  dissipated_ += out.dissipated;
  wall_work_ += out.wall_work;
  if (out.sticking) ++sticking_impacts_;
  else if (l.mu > T(0)) ++sliding_impacts_;
}

template <class T>
void Engine<T>::record(const Event<T>& e, std::uint32_t a, std::uint32_t b) {
  auto mix = [&](std::uint64_t v) {
    for (int k = 0; k < 8; ++k) {
      hash_ ^= (v >> (8 * k)) & 0xFFu;
      hash_ *= 1099511628211ull;  // FNV-1a prime
    }
  };
  mix(static_cast<std::uint64_t>(e.kind));
  mix((static_cast<std::uint64_t>(a) << 32) | b);
  mix(std::bit_cast<std::uint64_t>(Traits::to_double(e.time)));
  ++counts_.total;
  switch (e.kind) {
    case EventKind::flip: ++counts_.flip; break;
    case EventKind::hull: ++counts_.hull; break;
    case EventKind::disc_disc: ++counts_.disc_disc; break;
    case EventKind::disc_wall: ++counts_.disc_wall; break;
  }
}

template <class T>
bool Engine<T>::step(const T& until, const EventObserver<T>& observer) {
  if (certified_) return step_certified(until, observer);
  // A recheck is no event: the certificate's bound ran out, solve it exactly now.
  // So is a moving-wall search that ran out: search on from here.
  // Nor is a certificate event deferred past a tied impact, a flip at the clock that the
  // exact certificate refutes, or a hull event re-queued at its exact failure when the next
  // event lies within its T root's error and that failure comes later (degenerate_event.hpp).
  do {
    while (!wall_search_stuck_ && !queue_.empty() && !(until < queue_.top().time) &&
           ((queue_.top().kind == EventKind::flip && queue_.top().data != 0) ||
            (queue_.top().kind == EventKind::disc_wall && queue_.top().data == kWallRecheck))) {
      const Event<T> r = queue_.top();
      now_ = r.time;
      ++stamp_;
      ++rechecks_;
      if (r.kind == EventKind::flip) schedule_edge(r.slot, false, r.data - 1);
      else schedule_wall(r.slot - wall_slot0_);
    }
    if (wall_search_stuck_ || queue_.empty() || until < queue_.top().time) return false;
  } while (triangulated_ && !periodic_ &&
           (defer_past_impact(queue_.top()) ||
            (queue_.top().time == now_ && drop_spurious_flip_at_clock(queue_.top())) ||
            (queue_.top().kind == EventKind::hull && defer_hull_event_to_exact_failure(queue_.top()))));
  const Event<T> e = queue_.top();
  if (triangulated_ && !periodic_ && disc_.size() >= kPrefetchNextFrom) prefetch_next_event();
  same_time_events_ = e.time == now_ ? same_time_events_ + 1 : 0;
  if (same_time_events_ > 1000 + 100 * disc_.size()) {
    error_ = "event cycle: more than " + std::to_string(same_time_events_) +
             " events at the same time t = " + std::to_string(Traits::to_double(now_)) +
             " (the arithmetic of " + Traits::name() + " contradicts itself here)";
    return false;
  }
  now_ = e.time;
  ++stamp_;
  std::uint32_t a = 0, b = 0;
  if (!apply_event(e, a, b)) return false;
  record(e, a, b);
  if (observer) observer(*this, e);
  return true;
}

template <class T>
bool Engine<T>::apply_event(const Event<T>& e, std::uint32_t& a, std::uint32_t& b) {
  switch (e.kind) {
    case EventKind::flip:
    case EventKind::hull: {
      const HalfEdge h = e.kind == EventKind::hull ? resolve_hull_event(e.slot) : e.slot;
      a = tds_.origin(h);
      b = tds_.target(h);
      if (!apply_flip(h)) return false;
      break;
    }
    case EventKind::disc_disc:
      if (triangulated_) {
        a = tds_.origin(e.slot);
        b = tds_.target(e.slot);
        if (periodic_) image_ = cell_shift(triangulation::edge_offset(cells_, e.slot));
      } else {
        a = pairs_[e.slot].first;
        b = pairs_[e.slot].second;
      }
      queue_.erase(e.slot);
      apply_collision(a, b);
      ++stamp_;
      reschedule_discs(a, b);
      if (triangulated_ && !periodic_ && !repair_faces_after_impact(a, b)) return false;
      break;
    case EventKind::disc_wall:
      a = e.slot - wall_slot0_;
      b = e.data;
      queue_.erase(e.slot);
      apply_wall(a, b);
      ++stamp_;
      reschedule_discs(a, a);
      if (triangulated_ && !periodic_ && !repair_faces_after_impact(a, a)) return false;
      break;
  }
  return true;
}

template <class T>
StopReason Engine<T>::run(double until, std::uint64_t max_events, const EventObserver<T>& observer) {
  const T t_end = Traits::from_double(until);
  for (std::uint64_t k = 0; k < max_events; ++k) {
    if (!step(t_end, observer)) {
      if (!error_.empty()) return StopReason::error;
      if (now_ < t_end) {
        now_ = t_end;
        ++stamp_;
      }
      return queue_.empty() ? StopReason::no_more_events : StopReason::until_reached;
    }
  }
  return StopReason::max_events;
}

template <class T>
Ledger<T> Engine<T>::ledger() const {
  Ledger<T> l{T(0), rot_const_, T(0), dissipated_, wall_work_};
  for (std::uint32_t i = 0; i < disc_.size(); ++i) {
    const Vec2<T> p = position(i), v = velocity(i);
    l.kinetic += m_[i] * (v.x * v.x + v.y * v.y) / T(2);
    l.potential -= m_[i] * (g_.x * p.x + g_.y * p.y);
    if (model_.friction) l.rotational += m_[i] * radius(i) * radius(i) * w_[i] * w_[i] / T(4);
  }
  return l;
}

template <class T>
T Engine<T>::energy() const {
  return ledger().total();
}

template <class T>
Vec2<T> Engine<T>::momentum() const {
  Vec2<T> sum{T(0), T(0)};
  for (std::uint32_t i = 0; i < disc_.size(); ++i) {
    const Vec2<T> v = velocity(i);
    sum.x += m_[i] * v.x;
    sum.y += m_[i] * v.y;
  }
  return sum;
}

template <class T>
std::optional<T> Engine<T>::next_event_time() const {
  if (queue_.empty()) return std::nullopt;
  return queue_.top().time;
}

template <class T>
T Engine<T>::check_time() const {
  const std::optional<T> next = next_event_time();
  return next ? T(now_ + (*next - now_) / T(2)) : T(now_ + T(1));
}

template <class T>
std::vector<geometry::Disc<double>> Engine<T>::discs_as_double(const std::optional<T>& t) const {
  std::vector<geometry::Disc<double>> out(disc_.size());
  const T& at = t ? *t : now_;
  for (std::uint32_t i = 0; i < disc_.size(); ++i) {
    const Vec2<T> p = disc_[i].motion.position_at(at, g_);
    out[i] = {Traits::to_double(p.x), Traits::to_double(p.y), Traits::to_double(radius(i))};
  }
  return out;
}

template <class T>
std::vector<geometry::Disc<number::Rational>> Engine<T>::discs_exact(const std::optional<T>& t) const {
  // The exact trajectory of the state the engine holds: reference position, velocity and
  // time converted exactly, then moved to t in rational arithmetic (no rounding, so even
  // a motion far below the resolution of T's positions is seen).
  using R = number::Rational;
  const R at = Traits::to_rational(t ? *t : now_);
  const R gx = Traits::to_rational(g_.x), gy = Traits::to_rational(g_.y);
  std::vector<geometry::Disc<R>> out(disc_.size());
  for (std::uint32_t i = 0; i < disc_.size(); ++i) {
    const Motion<T>& m = disc_[i].motion;
    const R dt = at - Traits::to_rational(m.t_ref);
    const R half_dt2 = dt * dt / R(2);
    out[i] = {Traits::to_rational(m.x) + Traits::to_rational(m.vx) * dt + gx * half_dt2,
              Traits::to_rational(m.y) + Traits::to_rational(m.vy) * dt + gy * half_dt2,
              Traits::to_rational(radius(i))};
  }
  return out;
}

template <class T>
bool Engine<T>::triangulation_is_valid(std::ostream* out, const std::optional<T>& t) const {
  if (!triangulated_) return true;
  if (!events_at_edge_slots(out)) return false;
  if (periodic_) return periodic_triangulation_is_valid(out, t);
  const ExactGeometry geometry(discs_exact(t));
  return triangulation::is_valid(tds_, geometry, out);
}

template <class T>
bool Engine<T>::events_at_edge_slots(std::ostream* out) const {
  for (const Event<T>& e : queue_.heap()) {
    if (e.slot >= wall_slot0_ || e.slot == edge_slot(e.slot)) continue;
    if (out)
      *out << "the event of edge " << tds_.origin(e.slot) << "-" << tds_.target(e.slot) << " (" << to_string(e.kind)
           << ") sits at half-edge " << e.slot << ", not at its edge's slot " << edge_slot(e.slot);
    return false;
  }
  return true;
}

template <class T>
std::vector<std::pair<std::uint32_t, std::uint32_t>> Engine<T>::contact_edge_violations(
    double tolerance, const std::optional<T>& t) const {
  if (periodic_) return periodic_contact_edge_violations(tolerance, t);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bad;
  if (!triangulated_) return bad;
  std::unordered_set<std::uint64_t> edges;
  tds_.for_each_edge([&](HalfEdge h) {
    const VertexId u = tds_.origin(h), w = tds_.target(h);
    if (u != kInfinite && w != kInfinite)
      edges.insert((static_cast<std::uint64_t>(std::min(u, w)) << 32) | std::max(u, w));
  });
  const std::vector<geometry::Disc<double>> d = discs_as_double(t);
  const std::vector<geometry::Disc<number::Rational>> exact = discs_exact(t);
  std::vector<std::uint32_t> order(d.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return d[a].x < d[b].x; });
  double r_max = 0;
  for (const auto& c : d) r_max = std::max(r_max, c.r);
  const number::Rational factor = number::Rational(1) + number::Rational(tolerance);
  for (std::size_t s = 0; s < order.size(); ++s) {
    const std::uint32_t i = order[s];
    for (std::size_t t = s + 1; t < order.size(); ++t) {
      const std::uint32_t j = order[t];
      if (d[j].x - d[i].x > (d[i].r + r_max) * (1 + 2 * tolerance) + 1e-300) break;
      // Candidate by doubles (generously), then decided exactly:
      // |ci - cj|^2 <= ((ri + rj)(1 + tol))^2.
      const double dx = d[i].x - d[j].x, dy = d[i].y - d[j].y, s2 = (d[i].r + d[j].r) * (1 + 2 * tolerance);
      if (dx * dx + dy * dy > 1.0001 * s2 * s2) continue;
      const number::Rational ex = exact[i].x - exact[j].x, ey = exact[i].y - exact[j].y;
      const number::Rational reach = (exact[i].r + exact[j].r) * factor;
      if (ex * ex + ey * ey <= reach * reach &&
          !edges.count((static_cast<std::uint64_t>(std::min(i, j)) << 32) | std::max(i, j)))
        bad.emplace_back(std::min(i, j), std::max(i, j));
    }
  }
  return bad;
}

template <class T>
double Engine<T>::current_max_overlap(const std::optional<T>& t) const {
  if (periodic_) return periodic_max_overlap(t);
  const std::vector<geometry::Disc<double>> d = discs_as_double(t);
  double worst = 0;
  const T& at = t ? *t : now_;
  double off[4];
  for (std::uint32_t k = 0; k < 4; ++k) off[k] = Traits::to_double(wall_offset(k, at));
  const double w = config_.width, h = config_.height;
  for (const auto& c : d)
    worst = std::max({worst, c.r - c.x + off[0], c.x + c.r - w - off[1], c.r - c.y + off[2], c.y + c.r - h - off[3]});
  for (std::uint32_t i = 0; i < d.size(); ++i)
    for (std::uint32_t j = i + 1; j < d.size(); ++j) {
      const double dx = d[i].x - d[j].x, dy = d[i].y - d[j].y, s = d[i].r + d[j].r;
      const double dist2 = dx * dx + dy * dy;
      if (dist2 < s * s) worst = std::max(worst, s - std::sqrt(dist2));
    }
  return worst;
}

}  // namespace kinetri::kinetic

#include "kinetri/kinetic/periodic_impl.hpp"
#include "kinetri/kinetic/engine_certified.hpp"
#include "kinetri/kinetic/degenerate_event.hpp"
