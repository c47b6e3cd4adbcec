// Engine<T>'s certified mode (EngineConfig::certified; T = double, refused otherwise):
// the scheduling and event selection of the plain engine with every decision taken
// exactly for the state the engine holds. Included at the end of engine_impl.hpp. The
// design and its proofs: docs/certified.md. In short:
//  * every scheduled event carries an enclosure [Event::time, upper_[slot]] of its exact
//    time; the heap orders by the lower end, and a lower end is never later than the exact
//    time of any event, so advancing the clock to the top's lower end skips nothing;
//  * a pop compares the top with every event whose lower end is <= the top's upper end,
//    exactly when their enclosures overlap (Sturm sequences over rationals);
//  * a certificate the double filter cannot decide (a sign within its error bound, roots
//    it cannot separate, a touch) is scheduled from exact arithmetic instead.
#pragma once

#include <limits>
#include <stdexcept>
#include <type_traits>

namespace kinetri::kinetic {

// Always inlined, as moving(): GCC kept it a call (about 70 lookups an event, most of
// them cache hits, where the call costs more than the lookup).
template <class T>
[[gnu::always_inline]] inline const certified::CertDisc& Engine<T>::cmoving(VertexId v) const {
  if constexpr (std::is_same_v<T, double>) {
    if (ccache_stamp_[v] != stamp_) {
      certified::cert_disc_into(ccache_[v], motion(v), radius(v), now_, g_);
      ccache_stamp_[v] = stamp_;
    }
    return ccache_[v];
  } else {
    (void)v;
    throw std::logic_error("certified mode runs on double only");
  }
}

namespace detail {
/// Whether b is an odd permutation of a (n distinct ids; false if not a permutation).
inline bool odd_permutation(const triangulation::VertexId* a, const triangulation::VertexId* b, int n) {
  int pos[4];
  for (int i = 0; i < n; ++i) {
    pos[i] = -1;
    for (int j = 0; j < n; ++j)
      if (b[i] == a[j]) pos[i] = j;
    if (pos[i] < 0) return false;
  }
  int inversions = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) inversions += pos[i] > pos[j];
  return inversions % 2 == 1;
}

/// The exact time f (relative to the double `at`) as a double at or below it: f refined to
/// a quarter of an ulp first, so the result is F rounded down up to that refinement.
inline double exact_time_rounded_down(polynomial::ExactTime f, double at) {
  const number::Rational r(at);
  if (!f.is_point) {
    const double approx = std::fabs(polynomial::round_down(r + f.lo));
    const double ulp = std::nextafter(approx, std::numeric_limits<double>::infinity()) - approx;
    polynomial::refine(f, number::Rational(ulp) / 4);
  }
  return polynomial::enclose(f, r).first;
}
}  // namespace detail

// Always inlined (about 8 calls an event, from the batch and the walls).
template <class T>
inline bool Engine<T>::set_relative(std::uint32_t slot, EventKind kind, std::uint32_t data, double lo, double hi) {
  if constexpr (std::is_same_v<T, double>) {
    if (!beyond_event(lo)) return false;
    // now + lo rounded, then one double down (below the exact sum) and not before now.
    const double t_lo = lo == 0 ? now_ : std::max(now_, certified::next_down(now_ + lo));
    const double t_hi = hi == 0 ? now_ : certified::next_up(now_ + hi);
    queue_.set({t_lo, kind, slot, data});
    upper_[slot] = t_hi;
    origin_[slot] = now_;
    return true;
  } else {
    (void)slot, (void)kind, (void)data, (void)lo, (void)hi;
    return false;
  }
}

// Always inlined: a call per scheduled edge (its four ids go through memory) cost more
// than these few branches.
template <class T>
[[gnu::always_inline]] inline EventKind Engine<T>::edge_certificate(HalfEdge slot, VertexId d[4]) const {
  const HalfEdge tw = tds_.twin(slot);
  const VertexId u = tds_.origin(slot), w = tds_.target(slot);
  const VertexId a = tds_.apex(slot), b = tds_.apex(tw);
  if (u == kInfinite || w == kInfinite) {
    // schedule_edge's spoke: orient(p, x, q).
    d[0] = u == kInfinite ? a : b;
    d[1] = u == kInfinite ? w : u;
    d[2] = u == kInfinite ? b : a;
    d[3] = kInfinite;
    return EventKind::hull;
  }
  if (a == kInfinite || b == kInfinite) {
    d[0] = b == kInfinite ? u : w;
    d[1] = b == kInfinite ? w : u;
    d[2] = b == kInfinite ? a : b;
    d[3] = kInfinite;
    return EventKind::hull;
  }
  d[0] = u;
  d[1] = w;
  d[2] = a;
  d[3] = b;
  return EventKind::flip;
}

template <class T>
void Engine<T>::schedule_edge_certified(HalfEdge h, bool just_flipped, std::uint32_t rechecks_left) {
  schedule_edge_certified_impl<false>(h, just_flipped, rechecks_left, nullptr, nullptr);
}

// kBatched: an interior edge of schedule_touched_certified's batch on the plane, rescheduled
// with just_flipped = false and rechecks_left = kRechecks (dd unused: its discs are
// edge_certificate's again, cheaper here than stored for every batched edge), pre
// certified_bounds_avx2's record of it (fields 4 apart: the power ball, its tentative
// bound, the contact), the same doubles as the scalar calls. The decisions are the scalar
// ones, statement for statement; only what the record holds is not recomputed, and the
// ball is read only where the certificate is solved (most edges get a recheck).
template <class T>
template <bool kBatched>
void Engine<T>::schedule_edge_certified_impl(HalfEdge h, bool just_flipped, std::uint32_t rechecks_left,
                                             const double* pre, const VertexId* dd) {
  if constexpr (std::is_same_v<T, double>) {
    using certified::Failure;
    using certified::Outcome;
    namespace pc = polynomial::certified;
    const double inf = std::numeric_limits<double>::infinity();
    const HalfEdge slot = edge_slot(h);
    // No erase of the twin's event: only an edge's slot holds one (schedule_edge says why).
    VertexId d[4];
    EventKind kind = EventKind::flip;
    kind = edge_certificate(slot, d);  // batched: flip, the discs the kernel read
    (void)dd;
    begin_slot(slot, just_flipped);
    // The new diagonal of a flip whose certificate was proven positive up to now: its own
    // certificate (the old one negated) is negative now, exactly.
    const int size = kind == EventKind::flip ? 4 : 3;
    const bool negative_now = just_flipped && diagonal_negative_ && size == popped_size_ &&
                              detail::odd_permutation(popped_, d, size);
    bool proven = false;
    // first_failure_time's rules, on the certified answers.
    const auto failure_of = [&](const certified::Ball& c) -> Failure {
      const Sign s0 = negative_now ? Sign::negative : pc::sign_at(c, 0.0);
      if (s0 == Sign::positive) {
        proven = true;
        return pc::first_failure(c);
      }
      if (s0 == Sign::negative)
        return just_flipped ? pc::failure_after_turning_valid(c, negative_now) : Failure{Outcome::root, 0, 0};
      return Failure{};
    };
    // On the torus, the quadrilateral's images (periodic_impl.hpp; no contact across a
    // cylinder's padded seam). The batch runs on the plane only.
    [[maybe_unused]] triangulation::Cell q[kBatched ? 1 : 4];
    [[maybe_unused]] certified::CertDisc im[kBatched ? 1 : 4];
    bool padded_seam = false;
    if constexpr (!kBatched) padded_seam = periodic_ && certificate_cells(slot, q);
    const auto disc = [&](int k) -> const certified::CertDisc& {
      if constexpr (kBatched) return cmoving(d[k]);
      else return periodic_ && !(q[k] == triangulation::Cell{}) ? cimage(d[k], q[k], im[k]) : cmoving(d[k]);
    };
    // The first three discs: looked up once (scalar), or where needed (batched: the record
    // holds what they are needed for).
    const certified::CertDisc* cd[3] = {nullptr, nullptr, nullptr};
    if constexpr (!kBatched) {
      cd[0] = &disc(0);
      cd[1] = &disc(1);
      cd[2] = &disc(2);
    }
    const auto cdisc = [&](int k) -> const certified::CertDisc& {
      if constexpr (kBatched) return disc(k);
      else return *cd[k];
    };
    // A finite edge's discs are d[0], d[1] (in some order; the contact is symmetric).
    Failure contact{Outcome::none};
    if constexpr (kBatched) {
      const double code = pre[4 * 11];
      if (code == detail::kContactScalar) contact = certified::contact(cdisc(0), cdisc(1));
      else if (code == detail::kContactNone) contact = Failure{Outcome::none};
      else if (code == detail::kContactRoot) contact = Failure{Outcome::root, pre[4 * 12], pre[4 * 13]};
      else contact = Failure{};
    } else {
      if (tds_.origin(slot) != kInfinite && tds_.target(slot) != kInfinite && !padded_seam)
        contact = certified::contact(cdisc(0), cdisc(1));
    }
    // The certificate's ball: computed now (scalar), read from the record where needed
    // (batched).
    const auto ball = [&]() -> certified::Ball {
      if constexpr (kBatched) return detail::certified_batch_ball(pre);
      else
        return kind == EventKind::hull ? certified::orient_ball(cdisc(0), cdisc(1), cdisc(2))
                                       : certified::power_ball(cdisc(0), cdisc(1), cdisc(2), disc(3));
    };
    // Initialised from ball() itself (scalar; no zeroed Ball assigned over).
    [[maybe_unused]] const certified::Ball c_scalar = [&] {
      if constexpr (kBatched) return certified::Ball{};
      else return ball();
    }();
    Failure cert;
    double recheck = -1;  // >= 0: the certificate certainly has no failure on [0, recheck]
    if (kind == EventKind::flip && rechecks_left > 0) {
      // A tentative bound instead of a solve (most flip certificates are replaced before
      // they fail). Unlike the plain engine, also for a just-flipped certificate: once it
      // has turned positive (within rounding of now) it is an ordinary one.
      double bound = 0;
      if constexpr (kBatched) {
        bound = pre[4 * 10];  // !just_flipped: s0 is positive
      } else {
        const certified::Ball& c = c_scalar;
        const Sign s0 = !just_flipped ? Sign::positive : negative_now ? Sign::negative : pc::sign_at(c, 0.0);
        if (s0 == Sign::positive) {
          bound = certified::no_root_before(c);
        } else if (s0 == Sign::negative) {
          double turned = 0;
          bound = pc::positive_after_turn_until(c, negative_now, turned);
          // The recheck must come after the turn: then the certificate is valid there.
          if (bound > 0 && !(certified::next_down(now_ + bound) > certified::next_up(now_ + turned))) bound = 0;
        }
      }
      if (bound > 0) recheck = bound;
    }
    if (recheck >= 0) {
      if (contact.outcome == Outcome::uncertain) {
        ++cstats_.exact_contact;
        return schedule_exact(slot, just_flipped);
      }
      if (contact.outcome == Outcome::root && contact.hi <= recheck) {
        if (!set_relative(slot, EventKind::disc_disc, 0, contact.lo, contact.hi)) {
          ++cstats_.exact_near_event;
          return schedule_exact(slot, just_flipped);
        }
        ++cstats_.filtered;
        return;
      }
      if ((contact.outcome == Outcome::root && contact.lo < recheck) || !beyond_event(recheck)) {
        // The contact may come before or after the bound, or the bound is not beyond the
        // event being applied: solve the certificate now.
        recheck = -1;
      } else if (recheck == inf) {
        cert = Failure{Outcome::none};  // no coefficient can be negative: it never fails
      } else {
        ++cstats_.filtered;
        // A recheck (not an event), no later than now + recheck.
        queue_.set({std::max(now_, certified::next_down(now_ + recheck)), EventKind::flip, slot, rechecks_left});
        upper_[slot] = inf;
        return;
      }
    }
    if (recheck < 0) {
      const certified::Ball c_batched = [&] {
        if constexpr (kBatched) return ball();
        else return certified::Ball{};
      }();
      const certified::Ball& c = kBatched ? c_batched : c_scalar;
      cert = failure_of(c);
      if (cert.outcome == Outcome::uncertain && kind == EventKind::flip) {
        // Co-moving discs: the exact certificate has lower degree than the bound can see.
        if (const std::optional<certified::Ball> lower =
                certified::power_ball_comoving(cdisc(0), cdisc(1), cdisc(2), disc(3)))
          cert = failure_of(*lower);
      } else if (cert.outcome == Outcome::uncertain) {
        // A hull certificate whose t^2 coefficient is exactly 0 (velocities equal and exact
        // along an axis): linear, which the degree-2 bound cannot see.
        if (const std::optional<certified::Ball> lower = certified::orient_ball_still(cdisc(0), cdisc(1), cdisc(2))) {
          cert = failure_of(*lower);
          if (cert.outcome != Outcome::uncertain) ++cstats_.still_hulls;
        }
      }
    }
    if (cert.outcome == Outcome::uncertain || contact.outcome == Outcome::uncertain) {
      ++(contact.outcome == Outcome::uncertain ? cstats_.exact_contact : cstats_.exact_certificate);
      return schedule_exact(slot, just_flipped);
    }
    const bool has_contact = contact.outcome == Outcome::root, has_cert = cert.outcome == Outcome::root;
    // The plain rule: the contact when it is strictly earlier, else the certificate.
    if (!has_contact && !has_cert) {
      ++cstats_.filtered;
      queue_.erase(slot);
    } else if (has_contact && (!has_cert || contact.hi < cert.lo)) {
      if (!set_relative(slot, EventKind::disc_disc, 0, contact.lo, contact.hi)) {
        ++cstats_.exact_near_event;
        return schedule_exact(slot, just_flipped);
      }
      ++cstats_.filtered;
    } else if (has_cert && (!has_contact || cert.hi <= contact.lo)) {
      if (!set_relative(slot, kind, 0, cert.lo, cert.hi)) {
        ++cstats_.exact_near_event;
        return schedule_exact(slot, just_flipped);
      }
      ++cstats_.filtered;
      // first_failure proved the certificate positive on [0, lo] (the flip at lo then
      // leaves the new diagonal's certificate negative).
      if (proven && cert.lo > 0) flags_[slot] |= kProven;
    } else {
      ++cstats_.exact_overlap;
      schedule_exact(slot, just_flipped);
    }
  } else {
    (void)h, (void)just_flipped, (void)rechecks_left, (void)pre, (void)dd;
  }
}

template <class T>
void Engine<T>::schedule_touched_certified() {
#ifdef KINETRI_POWER_AVX2
  if constexpr (std::is_same_v<T, double>) {
    if (detail::have_avx2() && !periodic_) {
      // First every interior edge's four discs (cmoving: the cached states the scalar calls
      // would read, refreshed now instead of on the way), then the balls, bounds and
      // contacts four edges at a time, then schedule_edge_certified's decisions edge by edge
      // in touched_'s order. Nothing the kernel reads changes in between (no disc moves, the
      // clock and the triangulation stay), so each edge gets the doubles its scalar call
      // would compute and the queue sees the same calls in the same order. Hull edges and
      // spokes keep the scalar call.
      // The scratch vectors only grow (a resize to a varying size value-initialises, a
      // memset, whatever it grew by on every call; every entry read below is written first).
      const std::size_t n = touched_.size();
      if (batch_index_.size() < n) batch_index_.resize(n);
      if (cbatch_discs_.size() < 4 * n) cbatch_discs_.resize(4 * n);
      if (cbatch_ids_.size() < n) cbatch_ids_.resize(n);
      std::uint32_t m = 0;
      for (std::size_t e = 0; e < n; ++e) {
        VertexId d[4];
        const HalfEdge slot = edge_slot(touched_[e]);
        if (edge_certificate(slot, d) != EventKind::flip) {
          batch_index_[e] = kNotBatched;
          continue;
        }
        const certified::CertDisc** out = &cbatch_discs_[4 * m];
        for (int k = 0; k < 4; ++k) out[k] = &cmoving(d[k]);
        cbatch_ids_[m] = slot;
        batch_index_[e] = m++;
      }
      if (cbatch_out_.size() < detail::certified_batch_size(m)) cbatch_out_.resize(detail::certified_batch_size(m));
      if (m > 0) detail::certified_bounds_avx2(cbatch_discs_.data(), m, cbatch_out_.data());
      const double inf = std::numeric_limits<double>::infinity();
      for (std::size_t e = 0; e < n; ++e) {
        const std::uint32_t k = batch_index_[e];
        if (k == kNotBatched) {
          schedule_edge_certified(touched_[e], false, kRechecks);
          continue;
        }
        const double* r = &cbatch_out_[detail::certified_batch_index(k, 0)];
        // The two outcomes of most edges, taken here as schedule_edge_certified_impl<true>
        // takes them (its statements in its order, for its just_flipped = false and
        // rechecks_left = kRechecks > 0): a tentative bound (pre[40] > 0) with no contact
        // before it (a recheck), or a contact enclosed by the bound (a disc_disc event).
        // Everything else (a solve, an uncertain or scalar contact, an exact fallback)
        // goes to the function.
        const double bound = r[4 * 10], code = r[4 * 11], c_lo = r[4 * 12], c_hi = r[4 * 13];
        if (bound > 0) {
          if (code == detail::kContactRoot && c_hi <= bound) {
            if (beyond_event(c_lo)) {  // set_relative then succeeds
              const HalfEdge slot = cbatch_ids_[k];
              begin_slot(slot, false);
              set_relative(slot, EventKind::disc_disc, 0, c_lo, c_hi);
              ++cstats_.filtered;
              continue;
            }
          } else if ((code == detail::kContactNone || (code == detail::kContactRoot && !(c_lo < bound))) &&
                     beyond_event(bound) && bound != inf) {
            const HalfEdge slot = cbatch_ids_[k];
            begin_slot(slot, false);
            ++cstats_.filtered;
            queue_.set({std::max(now_, certified::next_down(now_ + bound)), EventKind::flip, slot, kRechecks});
            upper_[slot] = inf;
            continue;
          }
        }
        schedule_edge_certified_impl<true>(touched_[e], false, kRechecks, r, nullptr);
      }
      return;
    }
  }
#endif
  for (HalfEdge h : touched_) schedule_edge_certified(h, false, kRechecks);
}

template <class T>
void Engine<T>::schedule_pair_certified(std::uint32_t slot, std::uint32_t i, std::uint32_t j) {
  if constexpr (std::is_same_v<T, double>) {
    begin_slot(slot, false);
    const certified::Failure f = certified::contact(cmoving(i), cmoving(j));
    if (f.outcome == certified::Outcome::uncertain) {
      ++cstats_.exact_contact;
      return schedule_exact(slot, false);
    }
    if (f.outcome == certified::Outcome::none) {
      queue_.erase(slot);
    } else if (!set_relative(slot, EventKind::disc_disc, 0, f.lo, f.hi)) {
      ++cstats_.exact_near_event;
      return schedule_exact(slot, false);
    }
    ++cstats_.filtered;
  } else {
    (void)slot, (void)i, (void)j;
  }
}

template <class T>
void Engine<T>::schedule_wall_certified(std::uint32_t i) {
  if constexpr (std::is_same_v<T, double>) {
    using certified::Failure;
    using certified::Outcome;
    const double inf = std::numeric_limits<double>::infinity();
    const std::uint32_t slot = wall_slot(i);
    begin_slot(slot, false);
    const certified::CertDisc& cd = cmoving(i);
    const Moving& d = cd.m;
    // Static walls: certified. Moving walls: the plain search (a transcendental root, not
    // certified; counted), kept as a point so that the exact path can include it.
    Failure best{Outcome::none};
    std::uint32_t best_wall = 0;
    bool uncertain = false;
    double moving_t = inf, recheck = inf;
    std::uint32_t moving_k = 0;
    const double half = 0.5;
    for (std::uint32_t k = wall_k0_; k < wall_k1_; ++k) {  // the walls that exist (a cylinder has two)
      if (amp_[k] == 0 || omega_[k] == 0) {  // A = 0 or f = 0: a static wall (the scene format's rule)
        const Failure f = certified::static_wall(cd, k, config_.width, config_.height, g_);
        if (f.outcome == Outcome::uncertain) uncertain = true;
        if (f.outcome != Outcome::root) continue;
        // In wall order, a later wall replaces the best only when strictly earlier.
        if (best.outcome == Outcome::none || f.hi < best.lo) {
          best = f;
          best_wall = k;
        } else if (!(best.hi <= f.lo)) {
          uncertain = true;
        }
        continue;
      }
      const double toward = k % 2 == 0 ? 1.0 : -1.0;
      // The gap to wall k (only a moving wall needs it; the static ones are done above).
      const double gap[3] = {k == 0   ? d.p.x - d.r
                             : k == 1 ? width_ - d.r - d.p.x
                             : k == 2 ? d.p.y - d.r
                                      : height_ - d.r - d.p.y,
                             k == 0 ? d.v.x : k == 1 ? -d.v.x : k == 2 ? d.v.y : -d.v.y,
                             k == 0 ? g_.x * half : k == 1 ? -g_.x * half : k == 2 ? g_.y * half : -g_.y * half};
      std::optional<double> t;
      const double theta = omega_[k] * now_ + phase_[k];
      const physics::WallGap<double> g{gap[0], gap[1],       gap[2],       amp_[k],
                                       omega_[k],  toward * std::sin(theta), toward * std::cos(theta)};
      // As the plain engine: while the free flight stays beyond the wall's reach no contact
      // can happen (a closed form); recheck then instead of searching now.
      const double clear = physics::no_wall_contact_before(g);
      if (now_ < now_ + clear) {
        if (clear < recheck) recheck = clear;
        continue;
      }
      const physics::WallSearch<double> found = physics::first_wall_contact(g, wall_horizon_);
      t = found.contact;
      if (!t && found.searched_to < recheck) {
        if (!(now_ < now_ + found.searched_to)) {
          // As the plain engine: a search that cannot move the clock would recheck for ever.
          error_ = "the contact search of disc " + std::to_string(i) + " with the " + kWallNames[k] +
                   " wall made no progress at t = " + std::to_string(now_) + " (certified mode)";
          wall_search_stuck_ = true;
        }
        recheck = found.searched_to;
      }
      if (t && *t < moving_t) {
        moving_t = *t;
        moving_k = k;
      }
    }
    moving_wall_[i] = {moving_t < inf ? now_ + moving_t : inf, moving_k};
    if (moving_t < inf) {
      ++cstats_.uncertified_walls;
      // The moving wall's contact, a point, against the static walls' best.
      if (best.outcome == Outcome::none || moving_t < best.lo) {
        best = Failure{Outcome::root, moving_t, moving_t};
        best_wall = moving_k;
      } else if (!(best.hi < moving_t)) {
        uncertain = true;
      }
    }
    if (uncertain) {
      ++cstats_.exact_wall;
      return schedule_exact(slot, false);
    }
    if (recheck < inf && (best.outcome == Outcome::none || recheck <= best.hi)) {
      // The search ran out first (or within the best's enclosure): search on from there,
      // or from the best's lower end, whichever comes first.
      const double at = best.outcome == Outcome::none ? recheck : std::min(recheck, best.lo);
      if (!beyond_event(at)) {
        ++cstats_.exact_near_event;
        return schedule_exact(slot, false);
      }
      queue_.set({std::max(now_, certified::next_down(now_ + at)), EventKind::disc_wall, slot, kWallRecheck});
      upper_[slot] = inf;
    } else if (best.outcome == Outcome::root) {
      if (best.lo == best.hi && best.lo > 0) {
        // A moving-wall point: scheduled as the plain engine would.
        if (!beyond_event(best.lo)) {
          ++cstats_.exact_near_event;
          return schedule_exact(slot, false);
        }
        queue_.set({now_ + best.lo, EventKind::disc_wall, slot, best_wall});
        upper_[slot] = now_ + best.lo;
      } else if (!set_relative(slot, EventKind::disc_wall, best_wall, best.lo, best.hi)) {
        ++cstats_.exact_near_event;
        return schedule_exact(slot, false);
      }
    } else {
      queue_.erase(slot);
    }
    ++cstats_.filtered;
  } else {
    (void)i;
  }
}

template <class T>
std::optional<typename Engine<T>::ExactEvent> Engine<T>::exact_event(std::uint32_t slot, bool just_flipped) const {
  if constexpr (std::is_same_v<T, double>) {
    const number::Rational now(now_);
    if (flags_[slot] & kExact) {
      ExactEvent e = *slot_exact_[slot];
      e.time = polynomial::shifted(e.time, -now);
      return e;
    }
    return exact_event_from(slot, just_flipped, polynomial::ExactTime::point(number::Rational(origin_[slot]) - now));
  } else {
    (void)slot, (void)just_flipped;
    return std::nullopt;
  }
}

template <class T>
std::optional<typename Engine<T>::ExactEvent> Engine<T>::exact_event_from(std::uint32_t slot, bool just_flipped,
                                                                          const polynomial::ExactTime& t0) const {
  if constexpr (std::is_same_v<T, double>) {
    using number::Rational;
    using polynomial::ExactTime;
    const Rational now(now_), gx(g_.x), gy(g_.y);
    const auto X = [&](VertexId v) { return certified::exact_moving(motion(v), radius(v), now, gx, gy); };
    if (slot >= wall_slot0_) {
      const std::uint32_t i = slot - wall_slot0_;
      const polynomial::MovingDisc<Rational> d = X(i);
      std::optional<ExactEvent> best;
      for (std::uint32_t k = wall_k0_; k < wall_k1_; ++k) {
        std::optional<ExactTime> t;
        ExactTime from = t0;
        if (amp_[k] == 0 || omega_[k] == 0) t = certified::exact_static_wall(d, k, config_.width, config_.height, gx, gy, from);
        else if (moving_wall_[i].wall == k && moving_wall_[i].time < std::numeric_limits<double>::infinity())
          t = ExactTime::point(Rational(moving_wall_[i].time) - now);
        if (t && (!best || polynomial::compare(*t, best->time) < 0)) best = ExactEvent{EventKind::disc_wall, k, *t};
      }
      return best;
    }
    if (!triangulated_) {
      ExactTime from = t0;
      std::optional<ExactTime> t = certified::exact_contact(X(pairs_[slot].first), X(pairs_[slot].second), from);
      if (!t) return std::nullopt;
      return ExactEvent{EventKind::disc_disc, 0, *t};
    }
    VertexId v[4];
    const EventKind kind = edge_certificate(slot, v);
    triangulation::Cell q[4];  // the torus's images (all 0 otherwise), exactly shifted
    const bool padded_seam = certificate_cells(slot, q);
    const auto XI = [&](int k) {
      polynomial::MovingDisc<Rational> m = X(v[k]);
      shift_exact(m, q[k]);
      return m;
    };
    polynomial::RationalPolynomial c;
    if (kind == EventKind::hull) {
      c = polynomial::orient_polynomial(X(v[0]), X(v[1]), X(v[2]));
    } else {
      c = -polynomial::power_polynomial(XI(0), XI(1), XI(2), XI(3));
    }
    ExactTime from = t0;
    std::optional<ExactTime> fail = polynomial::exact_failure_after(c, from, just_flipped);
    const VertexId u = tds_.origin(slot), w = tds_.target(slot);
    std::optional<ExactTime> touch;
    if (u != kInfinite && w != kInfinite && !padded_seam) {
      ExactTime from_contact = t0;
      polynomial::MovingDisc<Rational> xw = X(w);
      shift_exact(xw, q[1]);  // w = v[1] on the torus
      touch = certified::exact_contact(X(u), xw, from_contact);
    }
    if (touch && (!fail || polynomial::compare(*touch, *fail) < 0)) return ExactEvent{EventKind::disc_disc, 0, *touch};
    if (fail) return ExactEvent{kind, 0, *fail};
    return std::nullopt;
  } else {
    (void)slot, (void)just_flipped, (void)t0;
    return std::nullopt;
  }
}

template <class T>
polynomial::ExactTime* Engine<T>::event_time_exact() {
  if constexpr (std::is_same_v<T, double>) {
    using number::Rational;
    using polynomial::ExactTime;
    if (event_exact_) return &*event_exact_;
    const Rational now(now_), gx(g_.x), gy(g_.y);
    const Processed& p = processed_;
    std::optional<ExactTime> t;
    if (p.exact) {
      t = polynomial::shifted(p.exact->time, -now);
    } else {
      ExactTime from = ExactTime::point(Rational(p.origin) - now);
      if (p.kind == EventKind::flip || p.kind == EventKind::hull) {
        // Flips change no motion: the certificate from the current state.
        const auto X = [&](int k) {  // on the torus, the images the flip's certificate had
          polynomial::MovingDisc<Rational> m = certified::exact_moving(motion(p.d[k]), radius(p.d[k]), now, gx, gy);
          shift_exact(m, p.q[k]);
          return m;
        };
        const polynomial::RationalPolynomial c =
            p.kind == EventKind::hull ? polynomial::orient_polynomial(X(0), X(1), X(2))
                                      : -polynomial::power_polynomial(X(0), X(1), X(2), X(3));
        t = polynomial::exact_failure_after(c, from, p.just_flipped);
      } else if (p.kind == EventKind::disc_disc) {
        polynomial::MovingDisc<Rational> mj = certified::exact_moving(p.mj, radius(p.j), now, gx, gy);
        shift_exact(mj, p.q[1]);  // the partner's image on the torus
        t = certified::exact_contact(certified::exact_moving(p.mi, radius(p.i), now, gx, gy), mj, from);
      } else if (amp_[p.data] == 0 || omega_[p.data] == 0) {
        t = certified::exact_static_wall(certified::exact_moving(p.mi, radius(p.i), now, gx, gy), p.data, config_.width,
                                         config_.height, gx, gy, from);
      } else {
        t = ExactTime::point(Rational(p.time) - now);  // a moving wall's point (not certified)
      }
    }
    if (!t) {
      error_ = "certified mode: the event being applied has no exact time (a bug in the certified filter)";
      return nullptr;
    }
    event_exact_ = *t;
    return &*event_exact_;
  } else {
    return nullptr;
  }
}

template <class T>
void Engine<T>::schedule_exact(std::uint32_t slot, bool just_flipped) {
  if constexpr (std::is_same_v<T, double>) {
    using number::Rational;
    ++cstats_.exact_slots;
    begin_slot(slot, just_flipped);
    const Rational now(now_);
    std::optional<ExactEvent> ev;
    if (event_w_ > 0) {
      // Decided from the exact time of the event being applied; kept, since it cannot be
      // recomputed from a double origin later.
      polynomial::ExactTime* origin = event_time_exact();
      if (!origin) return;
      ev = exact_event_from(slot, just_flipped, *origin);
      if (ev) {
        slot_exact_[slot] = std::make_shared<const ExactEvent>(
            ExactEvent{ev->kind, ev->data, polynomial::shifted(ev->time, now)});
        flags_[slot] |= kExact;
      }
    } else {
      ev = exact_event_from(slot, just_flipped, polynomial::ExactTime::point(Rational(0)));
    }
    if (!ev) {
      queue_.erase(slot);
      return;
    }
    // An event exactly at the applied event's time F (a contact it closes now, a
    // certificate it fails now) keeps that event's clock as its lower end: F is in
    // [now_, event_upper_]. A refined lower end would move the clock on to about F while
    // the discs the event set moving advance, into their touching neighbours (Newton's
    // cradle struck at a clock below F: the chain's next disc overlapped by v (F - now_)).
    const bool at_event_time = event_w_ > 0 && polynomial::compare(ev->time, *event_time_exact()) == 0;
    if (!ev->time.is_point) {
      // Tight: about a quarter of an ulp of the absolute time.
      const double approx = std::fabs(polynomial::round_down(now + ev->time.lo));
      const double ulp = std::nextafter(approx, std::numeric_limits<double>::infinity()) - approx;
      polynomial::refine(ev->time, Rational(ulp) / 4);
    }
    const auto [lo, hi] = polynomial::enclose(ev->time, now);
    queue_.set({at_event_time ? now_ : std::max(lo, now_), ev->kind, slot, ev->data});
    upper_[slot] = hi;
  } else {
    (void)slot, (void)just_flipped;
  }
}

template <class T>
polynomial::ExactTime* Engine<T>::exact_time(std::uint32_t slot) {
  for (CachedExact& c : exact_cache_)
    if (c.slot == slot) return c.event ? &c.event->time : nullptr;
  const Event<T>& e = queue_.at(slot);
  exact_cache_.push_back({slot, exact_event(slot, (flags_[slot] & kJustFlipped) != 0)});
  CachedExact& c = exact_cache_.back();
  if (!c.event || c.event->kind != e.kind || (e.kind == EventKind::disc_wall && c.event->data != e.data)) {
    // The filter's answer contradicts the exact one: a bug in the filter; say so and stop.
    error_ = "certified mode: slot " + std::to_string(slot) + " was scheduled as " + to_string(e.kind) +
             " at t = " + std::to_string(Traits::to_double(e.time)) + " but its exact event differs";
    c.event.reset();
    return nullptr;
  }
  return &c.event->time;
}

template <class T>
int Engine<T>::exact_order(std::uint32_t x, std::uint32_t y) {
  if constexpr (std::is_same_v<T, double>) {
    const Event<T>& ex = queue_.at(x);
    const Event<T>& ey = queue_.at(y);
    // Two point enclosures are exact times already.
    if (ex.time == upper_[x] && ey.time == upper_[y]) return ex.time < ey.time ? -1 : (ey.time < ex.time ? 1 : 0);
    // The same orientation certificate on two holders (an ear's hull edge and the spoke of
    // its middle vertex): equal polynomials, equal times.
    if (triangulated_ && x < wall_slot0_ && y < wall_slot0_ && ex.kind == EventKind::hull &&
        ey.kind == EventKind::hull && !(flags_[x] & kJustFlipped) && !(flags_[y] & kJustFlipped) &&
        origin_[x] == origin_[y]) {
      VertexId a[4], b[4];
      edge_certificate(x, a);
      edge_certificate(y, b);
      for (int r = 0; r < 3; ++r)
        if (a[0] == b[r] && a[1] == b[(r + 1) % 3] && a[2] == b[(r + 2) % 3]) {
          ++cstats_.known_ties;
          return 0;
        }
    }
    polynomial::ExactTime* tx = exact_time(x);
    polynomial::ExactTime* ty = exact_time(y);
    if (!tx || !ty) return 0;
    ++cstats_.exact_orders;
    return polynomial::compare(*tx, *ty);
  } else {
    (void)x, (void)y;
    return 0;
  }
}

template <class T>
int Engine<T>::choose_certified(const T& until, std::uint32_t& chosen_out) {
  if constexpr (std::is_same_v<T, double>) {
    {
      // Exact times are cached relative to now_ for one choice only: a cache left by the
      // previous step (an observer such as the shadow verifier calls this before step)
      // would compare stale times and choose another event than step then applies. (Cleared
      // only when not empty: an empty deque's clear still costs a call, on every pop.)
      if (!exact_cache_.empty()) exact_cache_.clear();
      if (!error_.empty() || queue_.empty()) return 0;
      const Event<T> top = queue_.top();
      // Every event's exact time is >= every lower end, so nothing happens before top.time.
      if (until < top.time) return 0;
      const bool flip_recheck = top.kind == EventKind::flip && top.data != 0;
      const bool wall_recheck = top.kind == EventKind::disc_wall && top.data == kWallRecheck;
      if (flip_recheck || wall_recheck) {
        // No event: the certificate's bound ran out; solve it from there.
        now_ = std::max(now_, top.time);
        ++stamp_;
        ++rechecks_;
        if (!exact_cache_.empty()) exact_cache_.clear();
        // Its semantics from its origin (after turning valid for an edge created by a flip:
        // the same answer from any later time, since no failure came before).
        if (flip_recheck) schedule_edge_certified(top.slot, (flags_[top.slot] & kJustFlipped) != 0, top.data - 1);
        else schedule_wall(top.slot - wall_slot0_);
        return 1;
      }
      // Events that may come before top: those whose lower end is <= top's upper end.
      candidates_.clear();
      {
        // Depth-first over the heap: a node later than the bound has no earlier descendant.
        const std::vector<Event<T>>& heap = queue_.heap();
        const double bound = upper_[top.slot];
        scratch_.assign(1, 0);
        while (!scratch_.empty()) {
          const std::uint32_t i = scratch_.back();
          scratch_.pop_back();
          if (bound < heap[i].time) continue;
          if (heap[i].slot != top.slot) candidates_.push_back(heap[i].slot);
          for (std::uint32_t k = 1; k <= EventQueue<T>::kArity; ++k)
            if (EventQueue<T>::kArity * i + k < heap.size()) scratch_.push_back(EventQueue<T>::kArity * i + k);
        }
      }
      std::uint32_t chosen = top.slot;
      if (!candidates_.empty()) {
        ++cstats_.close_calls;
        bool restart = false;
        for (const std::uint32_t c : candidates_) {
          const Event<T>& ce = queue_.at(c);
          if (ce.kind == EventKind::flip && ce.data != 0) {
            // A tentative bound inside top's enclosure: solve that certificate now (from
            // now_, before every event) and look again.
            exact_cache_.clear();
            schedule_edge_certified(c, (flags_[c] & kJustFlipped) != 0, 0);
            restart = true;
            break;
          }
        }
        if (restart) return 1;
        for (const std::uint32_t c : candidates_) {
          const Event<T>& ce = queue_.at(c);
          if (ce.kind == EventKind::disc_wall && ce.data == kWallRecheck) {
            // A moving-wall search that ran out at ce.time: first if no later than top.
            polynomial::ExactTime* tt = exact_time(top.slot);
            if (!tt) return 0;
            if (polynomial::compare(*tt, number::Rational(ce.time) - number::Rational(now_)) >= 0) {
              now_ = std::max(now_, ce.time);
              ++stamp_;
              ++rechecks_;
              exact_cache_.clear();
              schedule_wall(c - wall_slot0_);
              restart = true;
              break;
            }
            continue;
          }
          const Event<T>& be = queue_.at(chosen);
          if (upper_[chosen] < ce.time) continue;  // chosen certainly first
          if (upper_[c] < be.time) {                // c certainly first
            chosen = c;
            continue;
          }
          const int o = exact_order(chosen, c);
          if (!error_.empty()) return 0;
          if (o > 0 || (o == 0 && (ce.kind < be.kind || (ce.kind == be.kind && ce.slot < be.slot)))) chosen = c;
        }
        if (restart) return 1;
      }
      chosen_out = chosen;
      return 2;
    }
  } else {
    (void)until, (void)chosen_out;
    return 0;
  }
}

template <class T>
bool Engine<T>::step_certified(const T& until, const EventObserver<T>& observer) {
  if constexpr (std::is_same_v<T, double>) {
    if (!exact_cache_.empty()) exact_cache_.clear();
    std::uint32_t chosen = 0;
    for (;;) {
      const int r = choose_certified(until, chosen);
      if (r == 0) return false;
      if (r == 2) break;
    }
    {
      Event<T> e = queue_.at(chosen);
      if (upper_[chosen] - e.time > certified::kTightening * std::max(1.0, std::fabs(upper_[chosen]))) {
        // A wide enclosure (an ill-conditioned root, or the semi-static bound's slack):
        // the event would happen early by up to its width; tighten it exactly (only
        // events actually processed pay this).
        polynomial::ExactTime* t = exact_time(chosen);
        if (!t) return false;
        const number::Rational now(now_);
        if (!t->is_point) {
          const double approx = std::fabs(polynomial::round_down(now + t->lo));
          const double ulp = std::nextafter(approx, std::numeric_limits<double>::infinity()) - approx;
          polynomial::refine(*t, number::Rational(ulp) / 4);
        }
        const auto [lo, hi] = polynomial::enclose(*t, now);
        e.time = std::max(e.time, lo);
        upper_[chosen] = std::min(upper_[chosen], hi);
        ++cstats_.tightened;
      }
      if (until < upper_[chosen]) {
        // Does it happen by `until`? Exactly.
        ++cstats_.exact_until;
        polynomial::ExactTime* t = exact_time(chosen);
        if (!t) return false;
        if (polynomial::compare(*t, number::Rational(until) - number::Rational(now_)) > 0) return false;
      }
      same_time_events_ = e.time == now_ ? same_time_events_ + 1 : 0;
      if (same_time_events_ > 1000 + 100 * size()) {
        error_ = "event cycle: more than " + std::to_string(same_time_events_) +
                 " events at the same time t = " + std::to_string(now_) + " (certified mode)";
        return false;
      }
      now_ = std::max(now_, e.time);
      ++stamp_;
      std::uint32_t a = 0, b = 0;
      diagonal_negative_ = (e.kind == EventKind::flip || e.kind == EventKind::hull) && (flags_[e.slot] & kProven);
      if (diagonal_negative_) popped_size_ = edge_certificate(e.slot, popped_) == EventKind::flip ? 4 : 3;
      // What the holders this event reschedules may need: its exact time, computed on
      // demand from the state before the event.
      event_upper_ = upper_[chosen];
      event_w_ = 0;
      if (event_upper_ > now_) {
        event_w_ = certified::next_up(event_upper_ - now_);
        Processed& p = processed_;
        p.kind = e.kind;
        p.slot = chosen;
        p.data = e.data;
        p.origin = origin_[chosen];
        p.time = e.time;
        p.just_flipped = (flags_[chosen] & kJustFlipped) != 0;
        if (flags_[chosen] & kExact) p.exact = slot_exact_[chosen];
        if (e.kind == EventKind::flip || e.kind == EventKind::hull) {
          edge_certificate(chosen, p.d);
          certificate_cells(chosen, p.q);
        } else if (e.kind == EventKind::disc_disc) {
          p.i = triangulated_ ? tds_.origin(chosen) : pairs_[chosen].first;
          p.j = triangulated_ ? tds_.target(chosen) : pairs_[chosen].second;
          p.q[1] = periodic_ ? triangulation::edge_offset(cells_, chosen) : triangulation::Cell{};
          p.mi = motion(p.i);
          p.mj = motion(p.j);
        } else {
          p.i = chosen - wall_slot0_;
          p.mi = motion(p.i);
        }
      }
      const std::uint64_t rebuilds = degenerate_rebuilds_;
      const bool applied = apply_event(e, a, b);
      diagonal_negative_ = false;
      if (applied && error_.empty() && event_w_ > 0 && (e.kind == EventKind::flip || e.kind == EventKind::hull) &&
          rebuilds == degenerate_rebuilds_ && !queue_.empty()) {
        // The flip is applied at the clock lo, up to the enclosure's width before its exact
        // time F, and the triangulation it leaves is that of just after F: before F its new
        // edge is illegal (its certificate is the old one negated). The state is queried
        // at check_time(), halfway to the next event's lower end; when that comes before F
        // the query sees the flip before it happened. It does when the next event lies
        // closer to F than the enclosure's width and has a tight lower end: a holder this
        // flip rescheduled whose exact event follows F within a rounding-sized time
        // (fuzzing finding 9 (b): disc 1 crossing the line of the co-moving discs 2 and 4,
        // with 0 off that line by the rounding of an earlier impact: the spoke event of 2 at
        // F, enclosure 4.8e-10 s wide, then the flip of 4-2 1.2e-13 s after F, decided
        // exactly from F with a quarter-ulp enclosure; the query 1.2e-10 s before F). So
        // then the clock moves on to F rounded down, as after a rebuild (findings 5 (b),
        // (e)): every queued exact time is >= F, so nothing is skipped. The test is one
        // comparison, and the exact time is computed only when the query would lie within
        // the event's enclosure and before F.
        const double query = now_ + (queue_.top().time - now_) / 2;  // check_time()'s arithmetic
        if (query < event_upper_) {
          polynomial::ExactTime* f = event_time_exact();
          if (!f) return false;
          if (polynomial::compare(*f, number::Rational(query) - number::Rational(now_)) >= 0) {
            const double lo = detail::exact_time_rounded_down(*f, now_);
            if (now_ < lo) {
              now_ = lo;
              ++stamp_;
            }
          }
        }
      }
      if (event_w_ > 0) {
        event_w_ = 0;
        event_exact_.reset();
        processed_.exact.reset();
      }
      event_upper_ = now_;
      if (!applied || !error_.empty()) return false;
      record(e, a, b);
      if (observer) observer(*this, e);
      return true;
    }
  } else {
    (void)until, (void)observer;
    return false;
  }
}

}  // namespace kinetri::kinetic
