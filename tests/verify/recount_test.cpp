// Independent recount: on extreme cases where double breaks invariants, a naive checker
// written here from the definitions (GMP rationals, every certificate of every slot
// solved by CGAL's algebraic kernel at every popped event, no filter, no dyadic
// arithmetic, no shadow schedule) counts the same violations the verifier reports:
// wrong signs, exact events the run let pass (order inversions + missed), false recheck
// bounds and spurious events. None is silent.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <variant>

#include "kinetri/kinetic/engine_inspector.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/polynomial/certificates.hpp"
#include "kinetri/scene/reader.hpp"
#include "verify/exact_roots.hpp"
#include "verify/shadow_verifier.hpp"

namespace kinetri::verify {
namespace {

using kinetic::Engine;
using kinetic::EventKind;
using R = number::Rational;
using RPoly = polynomial::Polynomial<R>;
using Insp = kinetic::EngineInspector<double>;
using triangulation::HalfEdge;
using triangulation::kInfinite;

/// An exact time: nullopt is never; else a rational or an algebraic number.
using Time = std::optional<std::variant<R, ExactRoot>>;

int cmp(const Time& a, const Time& b) {
  if (!a || !b) return (!a) - (!b);
  if (a->index() == 0 && b->index() == 0) {
    const R &x = std::get<0>(*a), &y = std::get<0>(*b);
    return x < y ? -1 : (y < x ? 1 : 0);
  }
  if (a->index() == 0) return -compare(std::get<1>(*b), std::get<0>(*a));
  if (b->index() == 0) return compare(std::get<1>(*a), std::get<0>(*b));
  return compare(std::get<1>(*a), std::get<1>(*b));
}

/// p(t - t0): the certificate in absolute time.
RPoly shift(const RPoly& p, const R& t0) {
  RPoly out;
  RPoly power = RPoly::constant(R(1));
  const RPoly x = RPoly::linear(-t0, R(1));
  for (int k = 0; k <= p.degree(); ++k) {
    out = out + p[k] * power;
    if (k < p.degree()) power = power * x;
  }
  return out;
}

enum class Sem { first_failure, turning, contact, wall };
struct Comp {
  EventKind kind;
  std::uint32_t data;
  Sem sem;
  RPoly p;  // in s = t - now
};

struct Naive {
  Engine<double>& e;
  R now;

  polynomial::MovingDisc<R> disc(triangulation::VertexId v) const {
    const auto& m = Insp::motions(e)[v];
    const auto& g = Insp::gravity(e);
    const R dt = now - R(m.t_ref);
    return {R(m.x) + R(m.vx) * dt + R(g.x) * dt * dt / 2, R(m.y) + R(m.vy) * dt + R(g.y) * dt * dt / 2,
            R(m.vx) + R(g.x) * dt, R(m.vy) + R(g.y) * dt, R(Insp::radii(e)[v])};
  }
  bool live(std::uint32_t s) const {
    if (s >= Insp::wall_slot0(e)) return true;
    const auto& tds = e.tds();
    return tds.face_alive(triangulation::face_of(s)) && s < tds.twin(s);
  }
  std::vector<Comp> comps(std::uint32_t s, bool flipped) const {
    std::vector<Comp> out;
    const Sem cs = flipped ? Sem::turning : Sem::first_failure;
    if (s >= Insp::wall_slot0(e)) {
      const auto d = disc(s - Insp::wall_slot0(e));
      const R gx(Insp::gravity(e).x), gy(Insp::gravity(e).y), w(Insp::width(e)), h(Insp::height(e));
      out.push_back({EventKind::disc_wall, 0, Sem::wall, RPoly{d.x - d.r, d.vx, gx / 2}});
      out.push_back({EventKind::disc_wall, 1, Sem::wall, RPoly{w - d.r - d.x, -d.vx, -gx / 2}});
      out.push_back({EventKind::disc_wall, 2, Sem::wall, RPoly{d.y - d.r, d.vy, gy / 2}});
      out.push_back({EventKind::disc_wall, 3, Sem::wall, RPoly{h - d.r - d.y, -d.vy, -gy / 2}});
      return out;
    }
    const auto& tds = e.tds();
    const auto u = tds.origin(s), w = tds.target(s), a = tds.apex(s), b = tds.apex(tds.twin(s));
    if (u == kInfinite || w == kInfinite) {
      const auto x = u == kInfinite ? w : u, p = u == kInfinite ? a : b, q = u == kInfinite ? b : a;
      out.push_back({EventKind::hull, 0, cs, polynomial::orient_polynomial(disc(p), disc(x), disc(q))});
      return out;
    }
    if (a == kInfinite)
      out.push_back({EventKind::hull, 0, cs, polynomial::orient_polynomial(disc(w), disc(u), disc(b))});
    else if (b == kInfinite)
      out.push_back({EventKind::hull, 0, cs, polynomial::orient_polynomial(disc(u), disc(w), disc(a))});
    else
      out.push_back(
          {EventKind::flip, 0, cs, -polynomial::power_polynomial(disc(u), disc(w), disc(a), disc(b))});
    out.push_back({EventKind::disc_disc, 0, Sem::contact, polynomial::contact_polynomial(disc(u), disc(w))});
    return out;
  }
  /// Whether the component fires now, exactly (the predicate the queue shows).
  static bool fires_now(const Comp& c) {
    const R zero(0);
    switch (c.sem) {
      case Sem::first_failure: return !c.p.is_zero() && polynomial::sign_after(c.p, zero) == Sign::negative;
      case Sem::contact: return c.p[1] < 0 && c.p[0] <= 0;
      case Sem::wall:
        return !c.p.is_zero() && !(c.p[0] > 0) &&
               polynomial::sign_after(c.p.derivative(), zero) == Sign::negative;
      case Sem::turning: return false;
    }
    return false;
  }
  Time when(const Comp& c) const {
    const R zero(0);
    Sem sem = c.sem;
    if (c.p.is_zero()) return std::nullopt;
    if (sem == Sem::wall) {
      if (c.p[0] > 0)
        sem = Sem::first_failure;
      else if (polynomial::sign_after(c.p.derivative(), zero) == Sign::negative)
        return R(now);
      else
        sem = Sem::turning;
    }
    if (sem == Sem::turning && polynomial::sign_after(c.p, zero) == Sign::positive) sem = Sem::first_failure;
    const RPoly abs = shift(c.p, now);
    if (sem == Sem::first_failure) {
      if (polynomial::sign_after(c.p, zero) == Sign::negative) return R(now);
      auto r = exact_first_failure(abs, now, std::nullopt);
      if (!r) return std::nullopt;
      return r->lower() == r->upper() ? Time(r->lower()) : Time(*r);
    }
    if (sem == Sem::contact) {
      if (!(c.p[1] < 0)) return std::nullopt;
      if (c.p[0] <= 0) return R(now);
      const R disc = c.p[1] * c.p[1] - 4 * c.p[2] * c.p[0];
      if (disc < 0) return std::nullopt;
      if (disc == 0) return R(now - c.p[1] / (2 * c.p[2]));
      for (const auto& [root, m] : exact_real_roots(abs))
        if (compare(root, now) > 0) return root.lower() == root.upper() ? Time(root.lower()) : Time(root);
      return std::nullopt;
    }
    int sign = -1;
    bool valid = false;
    for (const auto& [root, m] : exact_real_roots(abs)) {
      if (compare(root, now) <= 0 || m % 2 == 0) continue;
      sign = -sign;
      if (sign > 0)
        valid = true;
      else if (valid)
        return root.lower() == root.upper() ? Time(root.lower()) : Time(root);
    }
    return std::nullopt;
  }
  /// The slot's exact event: the earliest component (ties to the first) and its time.
  std::pair<int, Time> event(const std::vector<Comp>& cs) const {
    int best = -1;
    Time t;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const Time x = when(cs[i]);
      if (x && (best < 0 || cmp(x, t) < 0)) {
        best = static_cast<int>(i);
        t = x;
      }
    }
    return {best, t};
  }
};

struct Counts {
  std::uint64_t wrong_signs = 0, passed = 0, false_rechecks = 0, spurious = 0;
};

Counts recount(const kinetic::EngineConfig& config, std::uint64_t events) {
  Engine<double> e(config);
  Counts out;
  std::map<std::uint32_t, Time> passed;  // the exact event already counted as passed
  // Each live slot's components and exact event, computed when it was (re)scheduled: the
  // exact times the schedule must respect until the slot is rescheduled.
  struct Scheduled {
    R now;
    std::vector<Comp> comps;
    int first;
    Time time;
  };
  std::map<std::uint32_t, Scheduled> sched;
  const auto check = [&](std::uint32_t s, bool flipped) {
    Naive n{e, R(e.now())};
    passed.erase(s);
    sched.erase(s);
    if (!n.live(s)) return;
    const std::vector<Comp> cs = n.comps(s, flipped);
    const auto [first, time] = n.event(cs);
    sched[s] = {n.now, cs, first, time};
    const auto& q = Insp::queue(e);
    int queued = -1;
    bool at_now = false, recheck = false;
    if (q.contains(s)) {
      const auto& ev = q.at(s);
      recheck = Insp::is_recheck(ev);
      at_now = ev.time == e.now();
      if (!recheck)
        for (std::size_t i = 0; i < cs.size(); ++i)
          if (cs[i].kind == ev.kind && (ev.kind != EventKind::disc_wall || cs[i].data == ev.data))
            queued = static_cast<int>(i);
      if (recheck && ev.time > e.now()) {
        const auto [x, t] = n.event(cs);
        if (x >= 0 && cmp(t, Time(R(ev.time))) < 0) ++out.false_rechecks;
      }
    }
    for (std::size_t i = 0; i < cs.size(); ++i) {
      if (cs[i].sem == Sem::turning) continue;
      if (at_now && !recheck && queued >= 0 && static_cast<int>(i) > queued) continue;
      const bool engine_now = at_now && !recheck && queued == static_cast<int>(i);
      if (engine_now != Naive::fires_now(cs[i])) ++out.wrong_signs;
    }
  };
  std::vector<std::uint32_t> log;
  const auto checked_step = [&](auto&& act, std::uint32_t flipped_hint_a, std::uint32_t flipped_hint_b) {
    log.clear();
    Insp::set_log(e, &log);
    act();
    Insp::set_log(e, nullptr);
    std::sort(log.begin(), log.end());
    log.erase(std::unique(log.begin(), log.end()), log.end());
    std::uint32_t flipped = 0xFFFFFFFFu;
    if (flipped_hint_a != 0xFFFFFFFFu)
      e.tds().for_each_outgoing(flipped_hint_a, [&](HalfEdge h) {
        if (e.tds().target(h) == flipped_hint_b) flipped = Insp::edge_slot(e, h);
      });
    for (std::uint32_t s : log) check(s, s == flipped);
  };
  // The initial schedule.
  for (std::uint32_t s = 0; s < Insp::queue(e).slots(); ++s) check(s, false);
  const double until = std::numeric_limits<double>::infinity();
  std::uint64_t done = 0;
  while (done < events && e.error().empty()) {
    if (Insp::recheck_due(e, until)) {
      checked_step([&] { Insp::process_recheck(e); }, 0xFFFFFFFFu, 0);
      continue;
    }
    const auto& q = Insp::queue(e);
    if (q.empty()) break;
    const auto ev = q.top();
    // The popped component's own exact time, and every live slot's exact event before it.
    Time tp;
    bool found = false;
    if (const auto it = sched.find(ev.slot); it != sched.end()) {
      const Naive at{e, it->second.now};
      for (const Comp& c : it->second.comps)
        if (c.kind == ev.kind && (ev.kind != EventKind::disc_wall || c.data == ev.data)) {
          tp = at.when(c);
          found = true;
        }
    }
    if (!found || !tp) ++out.spurious;
    const Time ref = tp ? tp : Time(R(ev.time));
    for (const auto& [s, x] : sched) {
      if (s == ev.slot || x.first < 0 || cmp(x.time, ref) >= 0) continue;
      // Counted once: a passed event stays passed until its slot is rescheduled.
      if (passed.count(s)) continue;
      passed[s] = x.time;
      ++out.passed;
    }
    std::uint32_t pa = 0xFFFFFFFFu, pb = 0;
    if (ev.kind == EventKind::flip || ev.kind == EventKind::hull) {
      const HalfEdge f = ev.kind == EventKind::hull ? Insp::resolve_hull_event(e, ev.slot) : ev.slot;
      pa = e.tds().apex(f);
      pb = e.tds().apex(e.tds().twin(f));
    }
    bool ok = true;
    checked_step([&] { ok = e.step(until); }, pa, pb);
    if (!ok) break;
    ++done;
  }
  return out;
}

class Recount : public ::testing::TestWithParam<const char*> {};

TEST_P(Recount, VerifierCountsMatchANaiveRecount) {
  const std::filesystem::path file =
      std::filesystem::path(KINETRI_SOURCE_DIR) / "data" / "extremes" / GetParam();
  auto scene = scene::read_scene(file);
  ASSERT_TRUE(scene.ok());
  const kinetic::EngineConfig config = kinetic::engine_config(scene.value());
  const std::uint64_t events = 250;
  const Counts naive = recount(config, events);
  Engine<double> engine(config);
  VerifyOptions o;
  o.oracle_every = 0;
  ShadowVerifier<double> v(engine, o);
  v.run(std::numeric_limits<double>::infinity(), events);
  const VerifyReport r = v.report();
  EXPECT_EQ(r.predicates.wrong_sign, naive.wrong_signs);
  EXPECT_EQ(r.order_inversions + r.flip_roots.missed + r.collision_times.missed + r.wall_times.missed,
            naive.passed + naive.false_rechecks);
  EXPECT_EQ(r.flip_roots.spurious + r.collision_times.spurious + r.wall_times.spurious, naive.spurious);
  // These cases do break invariants in double: the counts are not trivially zero.
  EXPECT_GT(naive.wrong_signs + naive.passed + naive.false_rechecks + naive.spurious, 0u);
  std::printf(
      "%s: %llu wrong signs, %llu passed, %llu false rechecks, %llu spurious\n", GetParam(),
      static_cast<unsigned long long>(naive.wrong_signs), static_cast<unsigned long long>(naive.passed),
      static_cast<unsigned long long>(naive.false_rechecks), static_cast<unsigned long long>(naive.spurious));
}

INSTANTIATE_TEST_SUITE_P(Extremes, Recount,
                         ::testing::Values("symmetric-break.json", "grazing.json", "collinear-moment.json"));

}  // namespace
}  // namespace kinetri::verify
