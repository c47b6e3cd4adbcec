// Fuzzing finding 2 (docs/fuzzing.md): seven discs, three of them (2, 4, 5) exactly on the
// line y = x - 800 units and moving along it, and a cluster of hull and flip events at
// t = 1.38067 whose computed times differ in the last bits. Before, mpfr-256 saw "face
// (4, 2, 5) is not counterclockwise" inside the cluster and double "edge inf-4 (apices 2,
// 1) is illegal: the hull is not convex there". After every event the triangulation must be
// valid and regular at check_time (exact predicates) and every touching pair an edge
// (tolerance 0), in double, long double, mpfr-256 and certified mode, up to a time past the
// cluster.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>

#include "kinetri/kinetic/engine.hpp"

namespace kinetri::kinetic {
namespace {

// The scene as the finding gives it (hex values; the fuzz input
// data/fuzz/fuzz_triangulation_updates/finding2_collinear_triple_hull_cluster decodes to
// exactly these discs, fuzz/finding2_input.py). Unit 2^-19: disc 0 at (3190, 3190), 1 the
// 3-4-5 toucher of 0 nudged one ulp in x, 3 and 6 full-precision neighbours of 0, 4 of 2
// and 5 of 4, the last two on 2's line of slope 1 and moving along it.
EngineConfig finding2() {
  EngineConfig c;
  c.width = 0x1.d4002d1p-8;
  c.height = 0x1.d44bed0fb44p-8;
  c.restitution = 1;
  c.discs = {{0x1.8ecp-8, 0x1.8ecp-8, 0x1.2fp-12, 1, -0x1.4p-12, -0x1.ap-13},
             {0x1.825ffffffffffp-8, 0x1.7e4p-8, 0x1.bp-16, 2, 0x1.cp-12, 0},
             {0x1.49cp-8, 0x1.17cp-8, 0x1p-16, 3, -0x1.7p-11, -0x1.7p-11},
             {0x1.b4544p-8, 0x1.b49fffffb44p-8, 0x1.7abed1p-12, 1, -0x1p-16, -0x1p-16},
             {0x1.4bbffffffcp-8, 0x1.19bffffffcp-8, 0x1.3fffp-16, 2, -0x1p-16, -0x1p-16},
             {0x1.4e3ffdfff7p-8, 0x1.1c3ffdfff7p-8, 0x1.8ffd8001p-16, 3, -0x1p-16, -0x1p-16},
             {0x1.68ep-8, 0x1.68ep-8, 0x1.2fp-14, 1, 0, 0}};
  return c;
}

// The cluster the finding was seen in.
constexpr double kCluster = 1.38067;

struct Outcome {
  std::uint64_t events = 0, checked = 0, violations = 0, in_cluster = 0;
  std::string first;
  double end = 0;
};

// Runs up to `max_events` events or to `until`, checking exactly after each one (skipped
// only when check_time() == now, as the fuzzer does).
template <class T>
void expect_finding2_clean(bool certified, std::uint64_t max_events, double until) {
  EngineConfig c = finding2();
  c.certified = certified;
  const std::string name = number::NumberTraits<T>::name() + (certified ? " (certified)" : "");
  Engine<T> engine(c);
  ASSERT_TRUE(engine.has_triangulation()) << name;
  Outcome o;
  const auto check = [&](const Engine<T>& e) {
    const T t = e.check_time();
    if (!(t > e.now())) return;  // a cluster of events at one clock: checked after it
    ++o.checked;
    std::ostringstream out;
    bool ok = e.tds().is_valid(&out) && e.triangulation_is_valid(&out, t);
    if (ok && !e.contact_edge_violations(0, t).empty()) out << "a touching pair is no edge", ok = false;
    if (!ok && o.violations++ == 0)
      o.first = "after event " + std::to_string(o.events) + " (t = " +
                std::to_string(number::NumberTraits<T>::to_double(e.now())) + "): " + out.str();
  };
  check(engine);
  engine.run(until, max_events, [&](const Engine<T>& e, const Event<T>&) {
    ++o.events;
    const double now = number::NumberTraits<T>::to_double(e.now());
    if (now > kCluster - 1e-4 && now < kCluster + 1e-4) ++o.in_cluster;
    check(e);
  });
  o.end = number::NumberTraits<T>::to_double(engine.now());
  EXPECT_EQ(engine.error(), "") << name;
  EXPECT_GT(o.end, kCluster + 1e-3) << name << ": the run ends before the cluster";
  EXPECT_GE(o.in_cluster, 1u) << name << ": no event at the cluster's instant t = 1.38067";
  EXPECT_GT(o.checked, o.events / 2) << name;
  EXPECT_EQ(o.violations, 0u) << name << ", first " << o.first;
  std::printf("[finding2] %s: %llu events to t = %.6f, %llu in the cluster, %llu checked, %llu rebuilds\n",
              name.c_str(), (unsigned long long)o.events, o.end, (unsigned long long)o.in_cluster,
              (unsigned long long)o.checked, (unsigned long long)engine.degenerate_rebuilds());
}

// 400 events (t = 61 in double; the cluster is event 9 or 10).
constexpr std::uint64_t kEvents = 400;
constexpr double kUntil = 1e9;

TEST(Finding2, CollinearTripleHullClusterDouble) { expect_finding2_clean<double>(false, kEvents, kUntil); }
TEST(Finding2, CollinearTripleHullClusterLongDouble) {
  expect_finding2_clean<long double>(false, kEvents, kUntil);
}
TEST(Finding2, CollinearTripleHullClusterMpfr256) {
  number::set_mpfr_bits(256);
  expect_finding2_clean<number::Mpfr>(false, kEvents, kUntil);
}
TEST(Finding2, CollinearTripleHullClusterCertified) { expect_finding2_clean<double>(true, kEvents, kUntil); }

}  // namespace
}  // namespace kinetri::kinetic
