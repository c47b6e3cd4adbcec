// The shadow verifier on the flat torus and on the cylinder (docs/verifier.md, "Periodic
// boundaries"): clean periodic runs hold every invariant (on every number type, and the
// shipped periodic scenes), the whole-state checks agree with brute force over every
// image, and faults planted across the seam (and, on the cylinder, at a wall and across
// the padded seam) are found and named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "kinetic/engine_scenes.hpp"
#include "kinetri/kinetic/engine_inspector.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/scene/reader.hpp"
#include "support/periodic_scenes.hpp"
#include "support/verify_support.hpp"
#include "verify/interval_shadow.hpp"
#include "verify/periodic_checks.hpp"
#include "verify/shadow_verifier.hpp"

namespace kinetri::verify {
namespace {

using kinetic::Engine;
using kinetic::EngineConfig;
using kinetic::Event;
using kinetic::EventKind;
using triangulation::Cell;
using Insp = kinetic::EngineInspector<double>;
constexpr double kForever = std::numeric_limits<double>::infinity();

using testing::broken_list;
using testing::earliest_real;
using testing::options;
using testing::verify;

/// The shared jittered lattice gas made periodic (tests/support/periodic_scenes.hpp) in the
/// unit box at speed 1: discs straddle the seams at t = 0.
EngineConfig periodic_gas(int n, double r_min, double r_max, std::uint64_t seed) {
  return kinetic::testing::periodic_gas(n, 1.0, r_min, r_max, 1.0, seed);
}

/// Whether slot h's certificate reads a shifted image (the engine's image_of).
bool across_seam(const Engine<double>& e, triangulation::HalfEdge h) {
  Cell q[4];
  triangulation::quad_cells(e.tds(), e.corner_cells(), h, q);
  return !(q[1] == Cell{}) || !(q[2] == Cell{}) || !(q[3] == Cell{});
}

struct SeamEvents {
  std::uint64_t flips = 0, collisions = 0;
};
/// The seam events of a plain run (the verified run is the same run: same event hash).
SeamEvents seam_events(const EngineConfig& c, std::uint64_t events, std::uint64_t* hash) {
  SeamEvents s;
  Engine<double> plain(c);
  plain.run(kForever, events, [&](const Engine<double>& e, const Event<double>& ev) {
    if (ev.kind == EventKind::disc_disc && !(triangulation::edge_offset(e.corner_cells(), ev.slot) == Cell{}))
      ++s.collisions;
    // After the flip the slot holds one of the new faces' edges; its cells changed too, so
    // count flips whose discs straddle (wrapped) or whose new quadrilateral is shifted.
    if (ev.kind == EventKind::flip && across_seam(e, ev.slot)) ++s.flips;
  });
  *hash = plain.event_hash();
  return s;
}

bool names(const VerifyReport& r, std::uint64_t event, const std::string& what, const std::string& also) {
  for (const Finding& f : r.worst)
    if (f.violation && (event == 0 || f.event == event) && f.what.find(what) != std::string::npos &&
        f.what.find(also) != std::string::npos)
      return true;
  return false;
}

TEST(PeriodicVerifier, CleanTorusGasHoldsEveryInvariantAndChangesNothing) {
  const EngineConfig c = periodic_gas(64, 0.02, 0.045, 3);
  std::uint64_t plain_hash = 0;
  const SeamEvents seam = seam_events(c, 3000, &plain_hash);
  EXPECT_GT(seam.collisions, 20u);
  EXPECT_GT(seam.flips, 20u);
  Engine<double> engine(c);
  ShadowVerifier<double> v(engine, options(100));
  v.run(kForever, 3000);
  const VerifyReport r = v.report();
  EXPECT_TRUE(r.broken().empty()) << broken_list(r);
  EXPECT_EQ(engine.event_hash(), plain_hash) << "the verifier changed the simulation";
  EXPECT_EQ(r.events_checked, 3000u);
  EXPECT_GT(r.predicates.checked, 10000u);
  EXPECT_GT(r.flip_roots.checked, 100u);
  EXPECT_GT(r.collision_times.checked, 300u);
  EXPECT_EQ(r.wall_times.checked, 0u);
  EXPECT_GE(r.oracle_checks, 30u);
  EXPECT_LT(r.flip_roots.max_rel_error, 1e-8);
  EXPECT_LT(r.collision_times.max_rel_error, 1e-10);
  EXPECT_LT(r.energy_balance_error, 1e-12);
}

TEST(PeriodicVerifier, EveryNumberTypeIsVerifiedOnTheTorus) {
  const EngineConfig c = periodic_gas(36, 0.04, 0.06, 5);
  const VerifyReport rd = verify<double>(c, 600, 100);
  EXPECT_TRUE(rd.broken().empty()) << broken_list(rd);
  const VerifyReport rl = verify<long double>(c, 600, 100);
  EXPECT_TRUE(rl.broken().empty()) << broken_list(rl);
  const VerifyReport rq = verify<number::Float128>(c, 300, 100);
  EXPECT_TRUE(rq.broken().empty()) << broken_list(rq);
  number::set_mpfr_bits(200);
  const VerifyReport rm = verify<number::Mpfr>(c, 300, 100);
  EXPECT_TRUE(rm.broken().empty()) << broken_list(rm);
  // Each type's roots are good to about its own precision, across the seam as inside.
  EXPECT_LT(rl.collision_times.max_rel_error, 1e-15);
  EXPECT_LT(rq.collision_times.max_rel_error, 1e-28);
  EXPECT_LT(rm.collision_times.max_rel_error, 1e-40);
  EXPECT_LT(rm.collision_times.max_rel_error, rd.collision_times.max_rel_error);
}

TEST(PeriodicVerifier, ShippedPeriodicScenesAreClean) {
  for (const char* name : {"periodic-gas-1024.json", "periodic-gas-1024-phi0.3.json"}) {
    const auto scene =
        scene::read_scene(std::filesystem::path(KINETRI_SOURCE_DIR) / "data" / "scenes" / name);
    ASSERT_TRUE(scene) << name << ": " << scene.error().format();
    const VerifyReport r = verify(kinetic::engine_config(scene.value()), 1500, 500);
    EXPECT_TRUE(r.broken().empty()) << name << broken_list(r);
    EXPECT_EQ(r.events_checked, 1500u) << name;
    EXPECT_GE(r.oracle_checks, 3u) << name;
  }
}

TEST(PeriodicChecks, OracleAgreesWithTheTorusAndSeesTheSeam) {
  Engine<double> e(periodic_gas(49, 0.03, 0.05, 7));
  e.run(kForever, 2000);  // discs drift out of the box: positions are unwrapped
  const auto d = e.discs_exact(e.check_time());
  const PeriodicOracleComparison cmp = compare_with_cgal_periodic(e.tds(), e.corner_cells(), d, 1.0, 1.0);
  EXPECT_TRUE(cmp.mismatched.empty());
  EXPECT_TRUE(cmp.missing.empty());
  EXPECT_TRUE(cmp.hidden.empty());
  EXPECT_EQ(cmp.cgal_edges, 3u * 49u);  // the central stars triangulate the torus
  EXPECT_EQ(cmp.uncertified, 0u);       // every CGAL face at a central copy is a periodic face
  EXPECT_GT(cmp.seam_edges, 5u);
  // The smallest scenes the engine builds: the band around the box may not do, all 3 x 3
  // copies do.
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Engine<double> small(periodic_gas(16, 0.08, 0.11, seed));
    small.run(kForever, 300);
    const auto d16 = small.discs_exact(small.check_time());
    const PeriodicOracleComparison s = compare_with_cgal_periodic(small.tds(), small.corner_cells(), d16, 1, 1);
    EXPECT_TRUE(s.mismatched.empty() && s.missing.empty() && s.hidden.empty()) << seed;
    EXPECT_EQ(s.uncertified, 0u) << seed;
    EXPECT_EQ(s.cgal_edges, 3u * 16u) << seed;
  }
  // One flip turns an edge illegal: CGAL lacks the new diagonal and has the old one.
  triangulation::Tds tds = e.tds();
  triangulation::Corners cells = e.corner_cells();
  triangulation::HalfEdge across = triangulation::kNoEdge;
  tds.for_each_edge([&](triangulation::HalfEdge h) {
    if (across != triangulation::kNoEdge) return;
    Cell q[4];
    triangulation::quad_cells(tds, cells, h, q);
    if (!(q[1] == Cell{}) || !(q[3] == Cell{})) across = h;
  });
  ASSERT_NE(across, triangulation::kNoEdge);
  triangulation::flip_periodic(tds, cells, across);
  const PeriodicOracleComparison bad = compare_with_cgal_periodic(tds, cells, d, 1.0, 1.0);
  EXPECT_EQ(bad.mismatched.size() + bad.degenerate_differences, 1u);
  EXPECT_EQ(bad.missing.size(), bad.mismatched.size());
}

TEST(PeriodicChecks, NearPairsAgreeWithBruteForceOverEveryImage) {
  Engine<double> e(periodic_gas(49, 0.03, 0.05, 9));
  e.run(kForever, 3000);
  const auto d = e.discs_exact(e.check_time());
  // A tolerance so wide that many pairs at every image are "near" and most are not edges.
  const double tol = 1.0;
  const PeriodicPairCheck got = check_periodic_pairs(e.tds(), e.corner_cells(), d, 1.0, 1.0, tol);
  const WrappedDiscs w = wrap_exact(d, number::Rational(1), number::Rational(1));
  const std::vector<PeriodicEdge> el = torus_edges(e.tds(), e.corner_cells(), w);
  const std::set<PeriodicEdge> edges(el.begin(), el.end());
  std::set<PeriodicEdge> near, violations;
  using R = number::Rational;
  for (std::uint32_t i = 0; i < d.size(); ++i)
    for (std::uint32_t j = i; j < d.size(); ++j)
      for (int ox = -2; ox <= 2; ++ox)
        for (int oy = -2; oy <= 2; ++oy) {
          const PeriodicEdge k = normalized_edge(i, j, Cell{ox, oy});
          if (i == j && (ox == 0 && oy == 0)) continue;
          const R dx = w.canonical[j].x + R(ox) - w.canonical[i].x;
          const R dy = w.canonical[j].y + R(oy) - w.canonical[i].y;
          const R reach = (d[i].r + d[j].r) * (R(1) + R(tol));
          if (dx * dx + dy * dy > reach * reach) continue;
          near.insert(k);
          if (!edges.count(k)) violations.insert(k);
        }
  EXPECT_EQ(got.near_pairs, near.size());
  EXPECT_EQ(std::set<PeriodicEdge>(got.contact_violations.begin(), got.contact_violations.end()), violations);
  EXPECT_EQ(got.contact_violations.size(), violations.size()) << "a pair reported twice";
  EXPECT_GT(got.near_pairs_across, 10u);
  EXPECT_TRUE(got.overlaps.empty());
  // At the real tolerance the state is clean.
  const PeriodicPairCheck clean = check_periodic_pairs(e.tds(), e.corner_cells(), d, 1.0, 1.0, 1e-9);
  EXPECT_TRUE(clean.contact_violations.empty());
}

// --- faults planted across the seam ---

/// After event 200, the first valid edge (a recheck pending: its certificate is positive)
/// whose slot `pick` accepts is made to fail now, as if the power test on the shifted
/// images had come out negative: a wrong sign, named at its event as across the seam.
template <class Pick>
void expect_turned_around_flip_named(const EngineConfig& c, Pick pick) {
  std::uint64_t planted = 0;
  FaultHook<double> hook = [&](Engine<double>& e, FaultPhase phase, std::uint64_t event) {
    if (phase != FaultPhase::after_step || event < 200 || planted) return;
    const auto& q = Insp::queue(e);
    for (std::uint32_t s = 0; s < q.slots() && !planted; ++s)
      if (q.contains(s) && q.at(s).kind == EventKind::flip && q.at(s).data != 0 && pick(e, s)) {
        Insp::set_event(e, {e.now(), EventKind::flip, s, 0});
        planted = event;
      }
  };
  const VerifyReport r = verify(c, 500, 100, hook);
  ASSERT_GT(planted, 0u);
  EXPECT_GE(r.predicates.wrong_sign, 1u);
  EXPECT_TRUE(names(r, planted, "wrong predicate sign", "across the seam")) << broken_list(r);
}

TEST(PeriodicVerifierFaults, SeamPredicateTurnedAroundIsAWrongSignAcrossTheSeam) {
  // A valid edge across the seam.
  expect_turned_around_flip_named(periodic_gas(49, 0.03, 0.05, 11), across_seam);
}

TEST(PeriodicVerifierFaults, SeamCollisionTimeMovedIsMeasuredAndNamed) {
  const EngineConfig c = periodic_gas(49, 0.03, 0.05, 13);
  std::uint64_t planted = 0;
  FaultHook<double> hook = [&](Engine<double>& e, FaultPhase phase, std::uint64_t event) {
    if (phase != FaultPhase::after_step || event < 100 || planted) return;
    // The next event, once it is a collision across the seam, moves later by 1e-4 of its
    // distance from now.
    const auto first = earliest_real(e, EventKind::disc_disc);
    const auto flip = earliest_real(e, EventKind::flip);
    if (!first || (flip && flip->time < first->time)) return;
    if (triangulation::edge_offset(e.corner_cells(), first->slot) == Cell{}) return;
    ASSERT_TRUE(Insp::set_event_time(e, first->slot, e.now() + (first->time - e.now()) * (1 + 1e-4)));
    planted = event;
  };
  const VerifyReport r = verify(c, 1500, 500, hook);
  ASSERT_GT(planted, 0u);
  EXPECT_GT(r.collision_times.max_rel_error, 1e-9);
  bool named = false;
  for (const Finding& f : r.worst)
    named = named || (f.event == planted + 1 && f.value > 1e-9 &&
                      f.what.find("across the seam") != std::string::npos);
  EXPECT_TRUE(named) << "the moved seam collision is not among the worst";
}

TEST(PeriodicVerifierFaults, SeamCollisionSwappedWithAFlipIsAnOrderInversion) {
  const EngineConfig c = periodic_gas(49, 0.03, 0.05, 17);
  std::uint64_t planted = 0;
  FaultHook<double> hook = [&](Engine<double>& e, FaultPhase phase, std::uint64_t event) {
    if (phase != FaultPhase::before_step || event < 100 || planted) return;
    const auto first = earliest_real(e, EventKind::disc_disc);
    if (!first || triangulation::edge_offset(e.corner_cells(), first->slot) == Cell{}) return;
    // The next seam collision trades times with the next flip after it.
    const auto& q = Insp::queue(e);
    std::optional<Event<double>> later;
    for (std::uint32_t s = 0; s < q.slots(); ++s) {
      if (!q.contains(s) || Insp::is_recheck(q.at(s)) || q.at(s).kind != EventKind::flip) continue;
      if (!(first->time < q.at(s).time)) continue;
      if (!later || q.at(s).time < later->time) later = q.at(s);
    }
    if (later && Insp::swap_event_times(e, first->slot, later->slot)) planted = event;
  };
  const VerifyReport r = verify(c, 1500, 500, hook);
  ASSERT_GT(planted, 0u);
  EXPECT_GE(r.order_inversions, 1u) << broken_list(r);
  EXPECT_TRUE(names(r, 0, "order inversion", "across the seam")) << broken_list(r);
}

/// From event 100, the earliest flip whose slot `pick` accepts is erased from the queue: a
/// missed flip, named as across the seam, and an illegal edge the state checks (every 5
/// events) see. The report, for the caller's further checks; call it through
/// ASSERT_NO_FATAL_FAILURE.
template <class Pick>
void expect_skipped_flip_missed_and_seen(const EngineConfig& c, std::uint64_t events, Pick pick,
                                         VerifyReport& r) {
  std::uint64_t planted = 0;
  std::uint32_t slot = 0;
  FaultHook<double> hook = [&](Engine<double>& e, FaultPhase phase, std::uint64_t event) {
    if (phase != FaultPhase::before_step || event < 100) return;
    if (!planted) {
      const auto flip = earliest_real(e, EventKind::flip);
      if (flip && pick(e, flip->slot) && Insp::erase_event(e, flip->slot)) {
        planted = event;
        slot = flip->slot;
      }
      return;
    }
    // The engine repairs a late flip as soon as another event reschedules the edge (its
    // certificate is negative then, so it flips at once): keep skipping it for a while,
    // so that the illegal edge lives through state checks.
    const auto& q = Insp::queue(e);
    if (event < planted + 40 && q.contains(slot) && q.at(slot).kind == EventKind::flip &&
        !Insp::is_recheck(q.at(slot)))
      Insp::erase_event(e, slot);
  };
  r = verify(c, events, 5, hook);
  ASSERT_GT(planted, 0u);
  EXPECT_GE(r.flip_roots.missed, 1u) << broken_list(r);
  EXPECT_TRUE(names(r, 0, "missed", "across the seam")) << broken_list(r);
  EXPECT_GE(r.oracle_mismatches, 1u) << broken_list(r);
  EXPECT_TRUE(names(r, 0, "torus triangulation is not valid", "")) << broken_list(r);
}

TEST(PeriodicVerifierFaults, SkippedSeamFlipIsMissedAndTheOracleSeesIt) {
  VerifyReport r;
  ASSERT_NO_FATAL_FAILURE(
      expect_skipped_flip_missed_and_seen(periodic_gas(49, 0.03, 0.05, 19), 600, across_seam, r));
  EXPECT_TRUE(names(r, 0, "3 x 3 periodic copies", "")) << broken_list(r);
}

TEST(PeriodicVerifierFaults, SkippedSeamCollisionIsAnOverlapAcrossTheSeam) {
  const EngineConfig c = periodic_gas(36, 0.04, 0.06, 23);
  std::uint64_t planted = 0;
  FaultHook<double> hook = [&](Engine<double>& e, FaultPhase phase, std::uint64_t event) {
    if (phase != FaultPhase::before_step || event < 100 || planted) return;
    // The next collision, once it joins two discs whose nearest images lie on either side
    // of the box's edge, is dropped: they pass into each other across the seam.
    const auto first = earliest_real(e, EventKind::disc_disc);
    if (!first) return;
    const auto d = e.discs_exact();
    const WrappedDiscs w = wrap_exact(d, number::Rational(1), number::Rational(1));
    const auto u = e.tds().origin(first->slot), v = e.tds().target(first->slot);
    const Cell o = triangulation::edge_offset(e.corner_cells(), first->slot) + w.cell[v] - w.cell[u];
    if (o == Cell{}) return;
    if (Insp::erase_event(e, first->slot)) planted = event;
  };
  const VerifyReport r = verify(c, 400, 1, hook);
  ASSERT_GT(planted, 0u);
  EXPECT_GE(r.collision_times.missed, 1u) << broken_list(r);
  EXPECT_GE(r.overlaps, 1u) << broken_list(r);
  EXPECT_TRUE(names(r, 0, "exact overlap", "across the seam")) << broken_list(r);
}

// --- the interval shadow (kinetri horizon) on the torus ---

TEST(PeriodicHorizon, FollowsCollisionsAcrossTheSeamAndMoreBitsGoFurther) {
  const EngineConfig c = periodic_gas(49, 0.03, 0.05, 29);
  HorizonReport r53, r113;
  ASSERT_NO_FATAL_FAILURE(testing::horizons_53_and_113(c, "periodic horizon", r53, r113));
  // Every collision before the horizon was recomputed, those across the seam included
  // (on the partner's shifted image: on the raw positions they would not even touch).
  std::uint64_t collisions = 0, across = 0;
  Engine<double> plain(c);
  plain.run(kForever, r53.horizon_event - 1, [&](const Engine<double>& e, const Event<double>& ev) {
    if (ev.kind != EventKind::disc_disc) return;
    ++collisions;
    if (!(triangulation::edge_offset(e.corner_cells(), ev.slot) == Cell{})) ++across;
  });
  EXPECT_EQ(r53.impacts, collisions);
  EXPECT_GT(across, 5u);
  // The double run stays within (its own rounding of) the enclosures of the exact times.
  EXPECT_LE(r53.worst_outside, 1e-12);
}

// --- the cylinder (periodic in one direction: the torus with the walled direction padded) ---

using kinetic::testing::Axis;
using kinetic::testing::cylinder_gas;

/// The configuration mirrored about the diagonal: periodic in the other direction, the
/// walls of one direction those of the other.
EngineConfig transposed(EngineConfig c) {
  std::swap(c.width, c.height);
  std::swap(c.gx, c.gy);
  std::swap(c.periodic_x, c.periodic_y);
  std::swap(c.walls[0], c.walls[2]);
  std::swap(c.walls[1], c.walls[3]);
  for (kinetic::DiscInit& d : c.discs) std::swap(d.x, d.y), std::swap(d.vx, d.vy);
  return c;
}

EngineConfig shipped_channel() {
  const auto scene = scene::read_scene(std::filesystem::path(KINETRI_SOURCE_DIR) / "data" / "scenes" /
                                       "periodic-x-channel.json");
  EXPECT_TRUE(scene) << scene.error().format();
  return kinetic::engine_config(scene.value());
}

/// The walled (padded) direction of a cylinder, as a lattice cell.
Cell padded_of(const EngineConfig& c) { return c.periodic_x ? Cell{0, 1} : Cell{1, 0}; }
bool along(const Cell& q, const Cell& pad) { return q.x * pad.x + q.y * pad.y != 0; }
/// Whether slot h's quadrilateral reads an image across the padded seam.
bool across_padded(const Engine<double>& e, triangulation::HalfEdge h, const Cell& pad) {
  Cell q[4];
  triangulation::quad_cells(e.tds(), e.corner_cells(), h, q);
  return along(q[1], pad) || along(q[2], pad) || along(q[3], pad);
}

struct CylinderEvents {
  std::uint64_t collisions_across = 0, collisions_across_pad = 0, flips_across_pad = 0, walls = 0;
};
/// The seam and wall events of a plain run (the verified run is the same run: same hash).
CylinderEvents cylinder_events(const EngineConfig& c, std::uint64_t events, std::uint64_t* hash) {
  CylinderEvents s;
  const Cell pad = padded_of(c);
  Engine<double> plain(c);
  plain.run(kForever, events, [&](const Engine<double>& e, const Event<double>& ev) {
    if (ev.kind == EventKind::disc_disc) {
      const Cell o = triangulation::edge_offset(e.corner_cells(), ev.slot);
      if (along(o, pad)) ++s.collisions_across_pad;
      else if (!(o == Cell{})) ++s.collisions_across;
    }
    if (ev.kind == EventKind::flip && across_padded(e, ev.slot, pad)) ++s.flips_across_pad;
    if (ev.kind == EventKind::disc_wall) ++s.walls;
  });
  *hash = plain.event_hash();
  return s;
}

void expect_clean_cylinder(const EngineConfig& c, std::uint64_t events, std::uint64_t oracle_every,
                           const std::string& name) {
  std::uint64_t plain_hash = 0;
  const CylinderEvents ev = cylinder_events(c, events, &plain_hash);
  EXPECT_GT(ev.collisions_across, 5u) << name;
  EXPECT_GT(ev.walls, 10u) << name;
  EXPECT_EQ(ev.collisions_across_pad, 0u) << name;
  std::printf("[%s] %llu events: %llu collisions across the seam, %llu flips across the padded seam, %llu "
              "wall impacts\n",
              name.c_str(), static_cast<unsigned long long>(events),
              static_cast<unsigned long long>(ev.collisions_across),
              static_cast<unsigned long long>(ev.flips_across_pad),
              static_cast<unsigned long long>(ev.walls));
  Engine<double> engine(c);
  ShadowVerifier<double> v(engine, options(oracle_every));
  v.run(kForever, events);
  const VerifyReport r = v.report();
  EXPECT_TRUE(r.broken().empty()) << name << broken_list(r);
  EXPECT_EQ(engine.event_hash(), plain_hash) << name << ": the verifier changed the simulation";
  EXPECT_EQ(r.events_checked, events) << name;
  EXPECT_TRUE(r.cylinder) << name;
  EXPECT_EQ(r.padded_seam_contacts, 0u) << name;
  EXPECT_GE(r.oracle_checks, events / oracle_every) << name;
  EXPECT_GT(r.collision_times.checked, 5u) << name;
  EXPECT_GT(r.wall_times.checked, 10u) << name;  // wall impacts' times, popped and checked
  EXPECT_LT(r.collision_times.max_rel_error, 1e-10) << name;
  EXPECT_LT(r.wall_times.max_rel_error, 1e-10) << name;
  EXPECT_LT(r.energy_balance_error, 1e-12) << name;
  EXPECT_NE(r.to_json().dump().find("padded_seam_contacts"), std::string::npos) << name;
  std::printf("[%s] verified: %llu wall times checked (%llu impacts), max errors: flips %g, contacts %g, "
              "walls %g; %llu state checks\n",
              name.c_str(), static_cast<unsigned long long>(r.wall_times.checked),
              static_cast<unsigned long long>(ev.walls), r.flip_roots.max_rel_error,
              r.collision_times.max_rel_error, r.wall_times.max_rel_error,
              static_cast<unsigned long long>(r.oracle_checks));
}

TEST(CylinderVerifier, ShippedChannelAndItsTransposeAreClean) {
  const EngineConfig c = shipped_channel();
  ASSERT_TRUE(c.periodic_x && !c.periodic_y);
  expect_clean_cylinder(c, 3000, 500, "periodic-x-channel");
  const EngineConfig t = transposed(c);
  ASSERT_TRUE(t.periodic_y && !t.periodic_x);
  expect_clean_cylinder(t, 3000, 500, "periodic-y-channel");
  // The torus's and the walled box's reports do not carry the cylinder's counter.
  EXPECT_EQ(verify(periodic_gas(36, 0.04, 0.06, 5), 50, 25).to_json().dump().find("padded_seam"),
            std::string::npos);
}

TEST(CylinderVerifier, SmallCylindersFlipAcrossThePaddedSeamAndAreClean) {
  // Few rows between the walls: the padded seam's edges flip often.
  expect_clean_cylinder(cylinder_gas(Axis::x, 8, 4, 1.6, 1.0, 0.04, 0.05, 1.0, 3), 3000, 50, "x 8 x 4");
  expect_clean_cylinder(cylinder_gas(Axis::y, 4, 8, 1.0, 1.6, 0.04, 0.05, 1.0, 4), 3000, 50, "y 4 x 8");
  std::uint64_t hash = 0;
  const EngineConfig small = cylinder_gas(Axis::x, 8, 4, 1.6, 1.0, 0.04, 0.05, 1.0, 3);
  EXPECT_GT(cylinder_events(small, 3000, &hash).flips_across_pad, 5u);
}

TEST(CylinderVerifier, GravityAndAShakenFloorAreVerified) {
  // A bed under gravity on an oscillating floor: the pad includes the amplitude, the
  // floor's contacts are checked against the certified (MPFI) enclosure.
  EngineConfig c = cylinder_gas(Axis::x, 8, 4, 1.6, 1.0, 0.04, 0.05, 1.0, 10);
  for (kinetic::DiscInit& d : c.discs) d.y = 0.1 + d.y * 0.85;
  c.gy = -9.81;
  c.walls[2].normal = {0.02, 20, 0};
  const VerifyReport r = verify(c, 3000, 50);
  EXPECT_TRUE(r.broken().empty()) << broken_list(r);
  EXPECT_EQ(r.padded_seam_contacts, 0u);
  EXPECT_GT(r.wall_times.checked, 10u);
  EXPECT_GT(r.wall_times.computed, r.wall_moving_unchecked);
  EXPECT_NE(r.wall_note.find("MPFI"), std::string::npos);
  EXPECT_LT(r.energy_balance_error, 1e-12);  // balanced by the floor's work
  // The transposed bed, gravity towards the left wall (static).
  EngineConfig t = transposed(cylinder_gas(Axis::x, 8, 4, 1.6, 1.0, 0.04, 0.05, 1.0, 11));
  t.gx = -2;
  const VerifyReport rt = verify(t, 3000, 100);
  EXPECT_TRUE(rt.broken().empty()) << broken_list(rt);
  EXPECT_GT(rt.wall_times.checked, 10u);
}

TEST(CylinderVerifier, EveryNumberTypeIsVerifiedOnTheCylinder) {
  const EngineConfig c = cylinder_gas(Axis::x, 8, 4, 1.6, 1.0, 0.04, 0.05, 1.0, 5);
  const VerifyReport rl = verify<long double>(c, 600, 100);
  EXPECT_TRUE(rl.broken().empty()) << broken_list(rl);
  const VerifyReport rq = verify<number::Float128>(c, 300, 100);
  EXPECT_TRUE(rq.broken().empty()) << broken_list(rq);
  number::set_mpfr_bits(200);
  const VerifyReport rm = verify<number::Mpfr>(transposed(c), 300, 100);
  EXPECT_TRUE(rm.broken().empty()) << broken_list(rm);
  EXPECT_GT(rl.wall_times.checked + rq.wall_times.checked + rm.wall_times.checked, 0u);
  EXPECT_LT(rl.collision_times.max_rel_error, 1e-15);
  EXPECT_LT(rq.collision_times.max_rel_error, 1e-28);
  EXPECT_LT(rm.collision_times.max_rel_error, 1e-40);
}

TEST(CylinderVerifier, TradeAndExtremesEntryPointAcceptsTheCylinder) {
  // verify_run is what `kinetri verify`, `trade` and `extremes` call.
  RunSpec spec;
  spec.max_events = 300;
  spec.options.oracle_every = 100;
  const VerifyReport r = verify_run<double>(shipped_channel(), spec);
  EXPECT_TRUE(r.broken().empty()) << broken_list(r);
  EXPECT_EQ(r.events_checked, 300u);
}

TEST(PeriodicChecks, CylinderWallsAndThePaddedSeamAreChecked) {
  const EngineConfig c = cylinder_gas(Axis::x, 8, 5, 1.6, 1.0, 0.04, 0.05, 1.0, 8);
  Engine<double> e(c);
  e.run(kForever, 1000);
  std::vector<RationalDisc> d = e.discs_exact(e.check_time());
  const double lx = e.period_x(), ly = e.period_y();
  ASSERT_GT(ly, 1.0);  // padded
  const CylinderWalls walls{Cell{0, 1}, number::Rational(0), number::Rational(1)};
  const PeriodicStateCheck clean = check_periodic_state(e.tds(), e.corner_cells(), d, lx, ly, 1e-9, &walls);
  EXPECT_EQ(clean.oracle_mismatches, 0u);
  EXPECT_EQ(clean.contact_edge_violations + clean.overlaps + clean.padded_seam_contacts, 0u);
  EXPECT_EQ(clean.oracle.cgal_edges, 3u * 40u);
  EXPECT_GT(clean.oracle.seam_edges, 10u);  // across both seams
  // The lowest disc is moved below the floor until it overlaps the image of the highest
  // across the padded seam: a wall overlap and a contact across the padded seam, both named.
  std::uint32_t lo = 0, hi = 0;
  for (std::uint32_t i = 0; i < d.size(); ++i) {
    if (d[i].y < d[lo].y) lo = i;
    if (d[i].y > d[hi].y) hi = i;
  }
  d[lo].x = d[hi].x;
  d[lo].y = d[hi].y - number::Rational(ly) + (d[lo].r + d[hi].r) * number::Rational(999) / 1000;
  const PeriodicStateCheck bad = check_periodic_state(e.tds(), e.corner_cells(), d, lx, ly, 1e-9, &walls);
  EXPECT_EQ(bad.padded_seam_contacts, 1u);
  EXPECT_GE(bad.wall_overlaps, 1u);
  EXPECT_GE(bad.overlaps, 2u);  // the wall and the image across the padded seam
  bool seam = false, wall = false;
  for (const auto& x : bad.named) {
    seam = seam || (x.kind == "padded_seam" && x.what.find("padded seam") != std::string::npos);
    wall = wall || (x.kind == "overlap" && x.what.find("bottom wall") != std::string::npos);
  }
  EXPECT_TRUE(seam);
  EXPECT_TRUE(wall);
  // The pair is the one moved, at the image across the padded seam.
  ASSERT_EQ(bad.pairs.padded_seam.size(), 1u);
  EXPECT_EQ(std::set<std::uint32_t>({bad.pairs.padded_seam[0].i, bad.pairs.padded_seam[0].j}),
            std::set<std::uint32_t>({lo, hi}));
}

// --- faults planted on the cylinder: across the periodic seam, at a wall, across the padded seam ---

TEST(CylinderVerifierFaults, SeamCollisionTimeMovedIsMeasuredAndNamed) {
  const EngineConfig c = cylinder_gas(Axis::x, 8, 4, 1.6, 1.0, 0.04, 0.05, 1.0, 13);
  std::uint64_t planted = 0;
  std::set<std::uint32_t> pair;
  FaultHook<double> hook = [&](Engine<double>& e, FaultPhase phase, std::uint64_t event) {
    if (phase != FaultPhase::after_step || event < 100 || planted) return;
    const auto first = earliest_real(e, EventKind::disc_disc);
    const auto flip = earliest_real(e, EventKind::flip);
    const auto wall = earliest_real(e, EventKind::disc_wall);
    if (!first || (flip && flip->time < first->time) || (wall && wall->time < first->time)) return;
    if (triangulation::edge_offset(e.corner_cells(), first->slot) == Cell{}) return;
    ASSERT_TRUE(Insp::set_event_time(e, first->slot, e.now() + (first->time - e.now()) * (1 + 1e-4)));
    planted = event;
    pair = {e.tds().origin(first->slot), e.tds().target(first->slot)};
  };
  const VerifyReport r = verify(c, 1500, 500, hook);
  ASSERT_GT(planted, 0u);
  EXPECT_GT(r.collision_times.max_rel_error, 1e-9);
  // Named when it is popped (later than planted + 1 when the move passes other events),
  // by its edge's two discs (then the quadrilateral's apexes).
  bool named = false;
  for (const Finding& f : r.worst)
    named = named || (f.event > planted && f.value > 1e-9 && f.kind == "disc_disc" &&
                      f.discs.size() >= 2 && std::set<std::uint32_t>({f.discs[0], f.discs[1]}) == pair &&
                      f.what.find("across the seam") != std::string::npos);
  std::string listed;
  for (const Finding& f : r.worst)
    listed += "\n  event " + std::to_string(f.event) + " " + f.kind + " " + std::to_string(f.value) + ": " +
              f.what;
  EXPECT_TRUE(named) << "the moved seam collision (planted at event " << planted
                     << ") is not among the worst:" << listed;
}

TEST(CylinderVerifierFaults, SkippedWallImpactIsMissedAndAnOverlapWithTheWall) {
  for (const bool px : {true, false}) {
    EngineConfig c = cylinder_gas(Axis::x, 8, 4, 1.6, 1.0, 0.04, 0.05, 1.0, 17);
    if (!px) c = transposed(c);
    std::uint64_t planted = 0;
    std::uint32_t slot = 0;
    FaultHook<double> hook = [&](Engine<double>& e, FaultPhase phase, std::uint64_t event) {
      if (phase != FaultPhase::before_step || event < 100) return;
      const auto& q = Insp::queue(e);
      if (!planted) {
        // The next event, once it is a wall impact, is dropped: the disc passes the wall.
        const auto wall = earliest_real(e, EventKind::disc_wall);
        if (!wall || !(wall->time == q.top().time) || !Insp::erase_event(e, wall->slot)) return;
        planted = event;
        slot = wall->slot;
        return;
      }
      // Rescheduled by its next collision the impact comes at once: keep dropping it for a
      // while, so that the disc is past the wall at state checks.
      if (event < planted + 20 && q.contains(slot) && !Insp::is_recheck(q.at(slot)))
        Insp::erase_event(e, slot);
    };
    const VerifyReport r = verify(c, 400, 1, hook);
    ASSERT_GT(planted, 0u) << px;
    EXPECT_GE(r.wall_times.missed, 1u) << px << broken_list(r);
    EXPECT_GE(r.overlaps, 1u) << px << broken_list(r);
    EXPECT_TRUE(names(r, 0, "exact overlap with the", " wall")) << px << broken_list(r);
    EXPECT_TRUE(names(r, 0, px ? "bottom" : "left", "") || names(r, 0, px ? "top" : "right", ""))
        << px << broken_list(r);
  }
}

TEST(CylinderVerifierFaults, PaddedSeamPredicateTurnedAroundIsAWrongSignAcrossTheSeam) {
  // A valid edge across the padded seam.
  const EngineConfig c = cylinder_gas(Axis::x, 8, 4, 1.6, 1.0, 0.04, 0.05, 1.0, 19);
  const Cell pad = padded_of(c);
  expect_turned_around_flip_named(
      c, [&](const Engine<double>& e, std::uint32_t s) { return across_padded(e, s, pad); });
}

TEST(CylinderVerifierFaults, SkippedPaddedSeamFlipIsMissedAndTheOracleSeesIt) {
  const EngineConfig c = cylinder_gas(Axis::x, 8, 4, 1.6, 1.0, 0.04, 0.05, 1.0, 23);
  const Cell pad = padded_of(c);
  VerifyReport r;
  expect_skipped_flip_missed_and_seen(
      c, 800, [&](const Engine<double>& e, std::uint32_t s) { return across_padded(e, s, pad); }, r);
}

// --- the interval shadow (kinetri horizon) on the cylinder ---

TEST(CylinderHorizon, FollowsCollisionsAcrossTheSeamAndWallImpacts) {
  for (const bool px : {true, false}) {
    EngineConfig c = cylinder_gas(Axis::x, 8, 4, 1.6, 1.0, 0.04, 0.05, 1.0, 29);
    if (!px) c = transposed(c);
    HorizonRunSpec spec;
    spec.max_events = 400000;
    const HorizonReport r = horizon_run(c, spec);
    ASSERT_TRUE(r.reached) << px << ": no horizon in " << r.events << " events";
    std::printf("cylinder horizon (periodic in %s): t = %g s after %llu impacts (%s)\n", px ? "x" : "y",
                r.horizon_time, static_cast<unsigned long long>(r.impacts), r.horizon_reason.c_str());
    // Every impact before the horizon was recomputed: collisions across the seam (on the
    // partner's image) and impacts on both walls.
    std::uint64_t impacts = 0, across = 0, walls = 0;
    Engine<double> plain(c);
    plain.run(kForever, r.horizon_event - 1, [&](const Engine<double>& e, const Event<double>& ev) {
      if (ev.kind == EventKind::disc_wall) ++impacts, ++walls;
      if (ev.kind != EventKind::disc_disc) return;
      ++impacts;
      if (!(triangulation::edge_offset(e.corner_cells(), ev.slot) == Cell{})) ++across;
    });
    EXPECT_EQ(r.impacts, impacts) << px;
    EXPECT_GT(across, 5u) << px;
    EXPECT_GT(walls, 5u) << px;
    EXPECT_LE(r.worst_outside, 1e-12) << px;
  }
}

}  // namespace
}  // namespace kinetri::verify
