// The batched face filter (kinetic/face_batch.hpp: the faces at a disc four at a time in the
// lanes of AVX2 vectors, or eight at a time in AVX-512 lanes (face_batch_avx512.cpp) where the
// CPU has it, as repair_faces_after_impact's scan runs it after every impact) against the
// scalar filter the engine runs otherwise, both kernels alike: the discs' filter values bit for bit
// against face_filter_disc_of, and the decision, for rings of random and adversarial discs
// (NaNs, infinities, huge and subnormal values, zeros of both signs, nearly flat faces, faces
// not counted), against face_filter_ccw of every counted face. A different decision would
// change which impacts the engine decides exactly, and its event sequence with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "kinetri/kinetic/face_batch.hpp"
#include "kinetri/kinetic/flip_batch.hpp"  // detail::have_avx512
#include "support/adversarial_doubles.hpp"

namespace kinetri::kinetic {
namespace {

#ifdef KINETRI_POWER_AVX2

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

struct Disc {
  Vec2<double> p;
  Motion<double> mo;
};

/// The scalar scan's decision: every counted face (base, ring k, ring k + 1) proven.
bool scalar_all_proven(const FaceFilterDisc& base, const std::vector<Disc>& ring, std::size_t n,
                       std::uint64_t faces, double now, const Vec2<double>& g, int* proven, int* refuted) {
  bool all = true;
  for (std::size_t k = 0; k < n; ++k) {
    if (!(faces >> k & 1)) continue;
    const FaceFilterDisc q = face_filter_disc_of(ring[k].p, ring[k].mo, now, g);
    const FaceFilterDisc r = face_filter_disc_of(ring[k + 1].p, ring[k + 1].mo, now, g);
    if (face_filter_ccw(base, q, r)) ++*proven;
    else ++*refuted, all = false;
  }
  return all;
}

/// Faces a vector: the AVX2 filter's four, the AVX-512 filter's eight.
enum class Lanes { kFour = 4, kEight = 8 };

bool batch_all_proven(const FaceFilterDisc& base, const std::vector<Disc>& ring, std::size_t n, std::uint64_t faces,
                      double now, const Vec2<double>& g, Lanes lanes) {
  // Entries 0..n, then the padding the kernel reads (up to L ceil((n + 1) / L) - 1, L its
  // lanes): the padding points at a disc whose values would refute any face, ignored all
  // the same.
  static const Disc poison = {{std::numeric_limits<double>::quiet_NaN(), 0}, {0, 0, 0, 0, 0}};
  const std::size_t L = static_cast<std::size_t>(lanes);
  const std::size_t size = L * ((n + L) / L);
  std::vector<const Vec2<double>*> p(size, &poison.p);
  std::vector<const Motion<double>*> mo(size, &poison.mo);
  for (std::size_t k = 0; k <= n; ++k) p[k] = &ring[k].p, mo[k] = &ring[k].mo;
  return lanes == Lanes::kFour ? detail::faces_proven_ccw_avx2(base, p.data(), mo.data(), n, faces, now, g)
                               : detail::faces_proven_ccw_avx512(base, mo.data(), n, faces, now, g);
}

/// The AVX-512 filter computes the positions from the motions (Motion::position_at at now,
/// as the engine's are): a ring for it has p = mo.position_at(now, g). Fifteen discs in 16
/// keep the position the ring drew (nearly flat faces and all: a motion with x, y there and
/// t_ref = now, whose position at now is x, y, a zero perhaps of the other sign, unless vx,
/// vy or g is not finite), the sixteenth takes its motion's.
void positions_from_motions(std::vector<Disc>& ring, std::size_t n, double now, const Vec2<double>& g,
                            test::AdversarialDoubles& gen) {
  for (std::size_t k = 0; k < n; ++k) {
    Disc& d = ring[k];
    if (gen.below(16) != 0) d.mo = {d.p.x, d.p.y, d.mo.vx, d.mo.vy, now};
    d.p = d.mo.position_at(now, g);
  }
  if (ring.size() > n) ring[n] = ring[0];
}

bool same_double(double a, double b) { return bits(a) == bits(b) || (std::isnan(a) && std::isnan(b)); }

#define KINETRI_SKIP_WITHOUT(lanes)                                                                  \
  do {                                                                                             \
    if (!detail::have_avx2()) GTEST_SKIP() << "this CPU has no AVX2: the engine runs the scalar path"; \
    if ((lanes) == Lanes::kEight && !detail::have_avx512())                                        \
      GTEST_SKIP() << "this CPU has no AVX-512 F/DQ/VL: the engine runs the AVX2 filter, not tested here"; \
  } while (false)

void check_disc_values(Lanes lanes, std::uint64_t seed) {
  test::AdversarialDoubles gen(seed);
  const int L = static_cast<int>(lanes);
  for (int trial = 0; trial < 200000; ++trial) {
    Disc d[8];
    for (auto& e : d) {
      e.p = {gen.mixed(), gen.mixed()};
      e.mo = {gen.mixed(), gen.mixed(), gen.mixed(), gen.mixed(), gen.mixed()};
    }
    if (trial % 5 == 0) d[L - 1] = d[0];
    const double now = gen.mixed();
    const Vec2<double> g = {gen.mixed(), gen.mixed()};
    const Vec2<double>* p[8];
    const Motion<double>* mo[8];
    for (int l = 0; l < 8; ++l) p[l] = &d[l].p, mo[l] = &d[l].mo;
    alignas(64) double x[8], y[8], m[8];
    if (lanes == Lanes::kFour) {
      detail::face_discs_x4(p, mo, now, g, x, y, m);
    } else {
      // Positions from the motions: Motion::position_at's (a NaN as a NaN), then m bit for bit.
      detail::face_discs_x8(mo, now, g, x, y, m);
      for (int l = 0; l < L; ++l) {
        const Vec2<double> at = d[l].mo.position_at(now, g);
        ASSERT_TRUE(same_double(x[l], at.x)) << "trial " << trial << ", lane " << l << ": " << x[l] << " vs " << at.x;
        ASSERT_TRUE(same_double(y[l], at.y)) << "trial " << trial << ", lane " << l << ": " << y[l] << " vs " << at.y;
        x[l] = at.x, y[l] = at.y, d[l].p = at;
      }
    }
    for (int l = 0; l < L; ++l) {
      const FaceFilterDisc want = face_filter_disc_of(d[l].p, d[l].mo, now, g);
      ASSERT_EQ(bits(x[l]), bits(want.x)) << "trial " << trial << ", lane " << l;
      ASSERT_EQ(bits(y[l]), bits(want.y)) << "trial " << trial << ", lane " << l;
      ASSERT_EQ(bits(m[l]), bits(want.m)) << "trial " << trial << ", lane " << l << ": " << m[l] << " vs " << want.m;
    }
  }
}

TEST(FaceBatch, DiscValuesAreFaceFilterDiscOfBitForBit) {
  KINETRI_SKIP_WITHOUT(Lanes::kFour);
  check_disc_values(Lanes::kFour, 31);
}

TEST(FaceBatch, DiscValuesAreFaceFilterDiscOfBitForBitInEightLanes) {
  KINETRI_SKIP_WITHOUT(Lanes::kEight);
  check_disc_values(Lanes::kEight, 34);
}

// Rings as the engine meets them: a base disc and 3..kFaceBatchMax neighbours around it at
// one scale (the faces counterclockwise and proven), with perturbations that make faces
// nearly flat (a neighbour moved onto the line of the base and the next one, by a few ulps
// or exactly), clockwise, at the filter's margin (huge motions: eps large) and adversarial
// values in any field; faces at the infinite vertex not counted (a hull disc's ring). Every
// ring size 1..kFaceBatchMax, every fifth trial (hundreds of rings each).
void check_rings(Lanes lanes, std::uint64_t seed) {
  test::AdversarialDoubles gen(seed);
  std::mt19937_64& rng = gen.rng();
  std::uniform_real_distribution<double> unit(-1, 1), angle(0, 2 * std::acos(-1.0));
  int rings = 0, proven_rings = 0, refuted_rings = 0, proven = 0, refuted = 0, lone_refuted = 0;
  for (int trial = 0; trial < 60000; ++trial) {
    const std::size_t n = trial % 5 == 0 ? 1 + static_cast<std::size_t>(trial / 5) % detail::kFaceBatchMax
                                         : 3 + static_cast<std::size_t>(gen.below(12));
    const double scale = std::ldexp(1.0, gen.below(60) - 30);
    const double cx = unit(rng) * scale * 8, cy = unit(rng) * scale * 8;
    const double now = trial % 3 == 0 ? 0.0 : std::fabs(unit(rng)) * 100;
    const Vec2<double> g = trial % 2 ? Vec2<double>{0, -9.81} : Vec2<double>{unit(rng), unit(rng)};
    const auto disc_at = [&](double x, double y) {
      Disc d;
      d.p = {x, y};
      const double dt = std::fabs(unit(rng)) * now;
      d.mo = {x + unit(rng) * scale, y + unit(rng) * scale, unit(rng) * scale, unit(rng) * scale, now - dt};
      return d;
    };
    const Disc base_disc = disc_at(cx, cy);
    // Neighbours at increasing angles: counterclockwise faces.
    std::vector<double> a(n);
    for (auto& t : a) t = angle(rng);
    std::sort(a.begin(), a.end());
    std::vector<Disc> ring;
    for (std::size_t k = 0; k < n; ++k) {
      const double rad = scale * (0.5 + std::fabs(unit(rng)));
      ring.push_back(disc_at(cx + rad * std::cos(a[k]), cy + rad * std::sin(a[k])));
    }
    ring.push_back(ring[0]);
    std::uint64_t faces = (std::uint64_t{1} << n) - 1;
    // Perturbations, several per ring now and then.
    const int perturbations = gen.below(4);
    for (int s = 0; s < perturbations; ++s) {
      const std::size_t k = static_cast<std::size_t>(gen.below(static_cast<int>(n)));
      Disc& d = ring[k];
      switch (gen.below(8)) {
        case 0: {  // onto the line of the base and the next neighbour, plus a few ulps
          const Disc& o = ring[(k + 1) % n];
          const double t = unit(rng);
          d.p = {cx + t * (o.p.x - cx), cy + t * (o.p.y - cy)};
          for (int u = gen.below(4); u > 0; --u) d.p.x = std::nextafter(d.p.x, unit(rng) > 0 ? 1e300 : -1e300);
          break;
        }
        case 1:  // the base itself (a zero-area face)
          d.p = base_disc.p;
          break;
        case 2:  // swapped with the next: clockwise faces
          std::swap(d.p, ring[k + 1].p);
          break;
        case 3:  // a huge motion: the margin grows past the determinant
          d.mo.vx = std::ldexp(unit(rng), gen.below(80));
          break;
        case 4:  // an adversarial position coordinate
          (gen.below(2) ? d.p.x : d.p.y) = gen.mixed();
          break;
        case 5: {  // an adversarial motion field
          double* f[5] = {&d.mo.x, &d.mo.y, &d.mo.vx, &d.mo.vy, &d.mo.t_ref};
          *f[gen.below(5)] = gen.mixed();
          break;
        }
        case 6:  // a face not counted (at the infinite vertex: the entry is then the base's disc)
          faces &= ~(std::uint64_t{1} << k);
          if (gen.below(2) == 0) {
            d = base_disc;
            if (k > 0) faces &= ~(std::uint64_t{1} << (k - 1));
          }
          break;
        default:  // the two faces around it nearly flat at a tiny scale (subnormal differences)
          d.p = {std::nextafter(cx, 1e300), cy};
          break;
      }
      if (k == 0) ring[n] = ring[0];
    }
    if (lanes == Lanes::kEight) positions_from_motions(ring, n, now, g, gen);
    Disc base_copy = base_disc;
    if (trial % 97 == 0) base_copy.p.x = gen.mixed();
    const FaceFilterDisc base = face_filter_disc_of(base_copy.p, base_copy.mo, now, g);
    int pr = 0, rf = 0;
    const bool want = scalar_all_proven(base, ring, n, faces, now, g, &pr, &rf);
    const bool got = batch_all_proven(base, ring, n, faces, now, g, lanes);
    ASSERT_EQ(got, want) << "trial " << trial << ", n " << n << ", faces " << std::hex << faces;
    // Each refuted face alone: the lane that refutes must be the face's own.
    if (rf > 0)
      for (std::size_t k = 0; k < n; ++k)
        if (faces >> k & 1) {
          int p1 = 0, r1 = 0;
          const std::uint64_t one = std::uint64_t{1} << k;
          const bool w1 = scalar_all_proven(base, ring, n, one, now, g, &p1, &r1);
          ASSERT_EQ(batch_all_proven(base, ring, n, one, now, g, lanes), w1) << "trial " << trial << ", face " << k;
          lone_refuted += !w1;
        }
    ++rings;
    proven += pr;
    refuted += rf;
    ++(want ? proven_rings : refuted_rings);
  }
  std::printf("%d rings (%d proven, %d not), %d faces proven, %d not (%d checked alone)\n", rings, proven_rings,
              refuted_rings, proven, refuted, lone_refuted);
  EXPECT_GT(proven_rings, rings / 10);
  EXPECT_GT(refuted_rings, rings / 10);
  EXPECT_GT(lone_refuted, 1000);
}

TEST(FaceBatch, DecisionIsTheScalarFiltersOnEveryRing) {
  KINETRI_SKIP_WITHOUT(Lanes::kFour);
  check_rings(Lanes::kFour, 32);
}

TEST(FaceBatch, DecisionIsTheScalarFiltersOnEveryRingInEightLanes) {
  KINETRI_SKIP_WITHOUT(Lanes::kEight);
  check_rings(Lanes::kEight, 35);
}

// Single faces from adversarial values in every field of all three discs: the decision
// lane by lane (a one-face ring, the face in every lane position of a ring of four faces, or
// eight in AVX-512 lanes).
void check_lanes(Lanes lanes, std::uint64_t seed) {
  const std::size_t L = static_cast<std::size_t>(lanes);
  test::AdversarialDoubles gen(seed);
  int proven = 0, refuted = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    const auto draw = [&]() {
      // Mostly moderate values (faces that can be proven), adversarial ones now and then.
      const test::Mix mix = trial % 4 == 0 ? test::Mix{} : test::Mix{.special = 0, .zero = 1, .negative_zero = 1, .narrow = 40, .wide = 0, .narrow_lo = -4, .narrow_hi = 4};
      Disc d;
      d.p = {gen.mixed(mix), gen.mixed(mix)};
      d.mo = {gen.mixed(mix), gen.mixed(mix), gen.mixed(mix), gen.mixed(mix), gen.mixed(mix)};
      return d;
    };
    const double now = gen.mixed(), gx = gen.mixed(), gy = gen.mixed();
    const Vec2<double> g = trial % 2 ? Vec2<double>{gx, gy} : Vec2<double>{0, -1};
    const double t = trial % 2 ? now : 0.0;
    const Disc b = draw();
    std::vector<Disc> ring(L + 1);
    for (auto& d : ring) d = draw();
    if (lanes == Lanes::kEight) {
      positions_from_motions(ring, L + 1, t, g, gen);  // every entry its own (no closing copy)
    }
    const FaceFilterDisc base = face_filter_disc_of(b.p, b.mo, t, g);
    for (std::size_t k = 0; k < L; ++k) {
      int p1 = 0, r1 = 0;
      const bool want = scalar_all_proven(base, ring, L, std::uint64_t{1} << k, t, g, &p1, &r1);
      ASSERT_EQ(batch_all_proven(base, ring, L, std::uint64_t{1} << k, t, g, lanes), want)
          << "trial " << trial << ", lane " << k;
      ++(want ? proven : refuted);
    }
  }
  std::printf("%d faces proven, %d not\n", proven, refuted);
  EXPECT_GT(proven, 50000);
  EXPECT_GT(refuted, 50000);
}

TEST(FaceBatch, DecisionOnAdversarialFacesInEveryLane) {
  KINETRI_SKIP_WITHOUT(Lanes::kFour);
  check_lanes(Lanes::kFour, 33);
}

TEST(FaceBatch, DecisionOnAdversarialFacesInEveryLaneOfEight) {
  KINETRI_SKIP_WITHOUT(Lanes::kEight);
  check_lanes(Lanes::kEight, 36);
}

#endif  // (without KINETRI_POWER_AVX2 there is no kernel: the engine runs the scalar path)

}  // namespace
}  // namespace kinetri::kinetic
