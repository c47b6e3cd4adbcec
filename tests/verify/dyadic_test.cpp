// The exact layer under the verifier: dyadic conversions of every number type, Descartes'
// rule on intervals, and the slot checks on hand-made certificates with known roots.
#include "verify/dyadic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "verify/filter.hpp"
#include "verify/slot_check.hpp"

namespace kinetri::verify {
namespace {

using kinetic::EventKind;

TEST(Dyadic, ConversionsAreExactForEveryNumberType) {
  number::set_mpfr_bits(300);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 200; ++k) {
    const double d = u(rng) * std::ldexp(1.0, static_cast<int>(rng() % 200) - 100);
    EXPECT_EQ(to_rational(to_dyadic(d)), number::Rational(d));
    const long double ld = static_cast<long double>(d) / 3;
    EXPECT_EQ(to_rational(to_dyadic(ld)), number::exact_rational(ld));
    const number::Float128 f = number::Float128(d) / 7;
    EXPECT_EQ(to_rational(to_dyadic(f)), number::exact_rational(f));
    const number::Mpfr m = number::Mpfr(d) / 11;
    EXPECT_EQ(to_rational(to_dyadic(m)), number::exact_rational(m)) << "negative and positive alike";
  }
}

DyPoly from_roots(std::initializer_list<double> roots, double lead = 1) {
  DyPoly p{Dyadic(lead)};
  for (double r : roots) p = p * DyPoly{Dyadic(-r), Dyadic(1.0)};
  return p;
}

TEST(Dyadic, DescartesCountsOnIntervals) {
  const DyPoly p = from_roots({0.25, 0.5, 3.0, -1.0});
  EXPECT_EQ(descartes_variations(p, Dyadic(0.0), Dyadic(0.125)), 0);
  EXPECT_EQ(descartes_variations(p, Dyadic(0.375), Dyadic(0.625)), 1);
  EXPECT_EQ(descartes_variations(p, Dyadic(1.0), Dyadic(2.0)), 0);
  EXPECT_EQ(descartes_variations_from(p, Dyadic(1.0)), 1);
  EXPECT_EQ(descartes_variations_from(p, Dyadic(4.0)), 0);
  // Parity: the count has the parity of the number of roots in the interval.
  EXPECT_EQ(descartes_variations(p, Dyadic(0.0), Dyadic(4.0)) % 2, 1);
  // The shift to absolute time moves the roots by t0.
  const auto a = to_absolute_time(p, Dyadic(10.0));
  EXPECT_EQ(a(number::Rational(10.25)), 0);
  EXPECT_EQ(a(number::Rational(13)), 0);
}

Component cert(const DyPoly& p, Mode mode = Mode::first_failure, EventKind kind = EventKind::flip) {
  Component c;
  c.kind = kind;
  c.mode = mode;
  c.poly = p;
  return c;
}

Claim event_at(double t, EventKind kind = EventKind::flip, double unit = 0x1p-52) {
  Claim c;
  c.type = Claim::Type::event;
  c.kind = kind;
  c.t = Dyadic(t);
  c.unit = Dyadic(unit);
  return c;
}

TEST(SlotCheck, RootWithinAnUlpIsProvedWithoutTheKernel) {
  // (s - 0.3)(s - 2)(s^2 + 1): valid now, fails at s = 0.3 (a double near it).
  const DyPoly p = from_roots({0.3, 2.0}) * DyPoly{Dyadic(1.0), Dyadic(0.0), Dyadic(1.0)};
  const SlotVerdict v = check_slot({cert(p)}, Dyadic(0.0), event_at(0.3));
  EXPECT_TRUE(v.root_checked);
  EXPECT_FALSE(v.used_kernel);
  EXPECT_LT(v.rel_error, 1e-16);
  EXPECT_EQ(v.missed_class, -1);
  EXPECT_EQ(v.wrong_signs, 0);
  // A root off by a part in 1e9 is measured (by the kernel or by signs), to 25%.
  const SlotVerdict w = check_slot({cert(p)}, Dyadic(0.0), event_at(0.3 * (1 + 1e-9)));
  EXPECT_TRUE(w.root_checked);
  EXPECT_GT(w.rel_error, 0.99e-9);
  EXPECT_LT(w.rel_error, 1.3e-9);
}

TEST(SlotCheck, FirstRootNotALaterOne) {
  // Roots at 0.5 and 0.75: claiming 0.75 is a disagreement (the first failure is 0.5).
  const DyPoly p = from_roots({0.5, 0.75, 4.0}) * DyPoly{Dyadic(-1.0)};
  const SlotVerdict v = check_slot({cert(p)}, Dyadic(0.0), event_at(4.0));
  EXPECT_TRUE(v.used_kernel);
  EXPECT_EQ(v.disagreement_class, -1);  // the same component, its root far off: an error
  EXPECT_GT(v.rel_error, 0.8);
  ASSERT_TRUE(v.exists);
  EXPECT_LE(v.lo.to_double(), 0.5);
  EXPECT_GE(v.hi.to_double(), 0.5);
}

TEST(SlotCheck, RecheckBoundsAreChecked) {
  const DyPoly p = from_roots({0.5, 2.0});  // valid until 0.5
  Claim ok;
  ok.type = Claim::Type::recheck;
  ok.t = Dyadic(0.25);
  ok.unit = Dyadic(0x1p-54);
  EXPECT_EQ(check_slot({cert(p)}, Dyadic(0.0), ok).missed_class, -1);
  Claim bad = ok;
  bad.t = Dyadic(0.75);  // a root at 0.5 before the "no root before" bound
  EXPECT_EQ(check_slot({cert(p)}, Dyadic(0.0), bad).missed_class, 0);
}

TEST(SlotCheck, FailsNowDecisionsAreComparedWithTheExactSign) {
  // p(0) = 0 exactly, p' < 0: it fails now. A queue that says "later" has a wrong sign.
  const DyPoly p{Dyadic(0.0), Dyadic(-1.0), Dyadic(1.0)};
  EXPECT_EQ(check_slot({cert(p)}, Dyadic(0.0), event_at(1e-3)).wrong_signs, 1);
  EXPECT_EQ(check_slot({cert(p)}, Dyadic(0.0), event_at(0.0)).wrong_signs, 0);
  // p(0) = 0, p' > 0: valid just after now; "fails now" is the wrong sign.
  const DyPoly q{Dyadic(0.0), Dyadic(1.0), Dyadic(-1.0)};
  EXPECT_EQ(check_slot({cert(q)}, Dyadic(0.0), event_at(0.0)).wrong_signs, 1);
  EXPECT_EQ(check_slot({cert(q)}, Dyadic(0.0), event_at(1.0)).wrong_signs, 0);
}

TEST(SlotCheck, ContactsAndGrazes) {
  // Approaching head on: |d + dv s|^2 - sigma^2 with d = 1, dv = -1, sigma = 0.5: s = 0.5.
  Component contact;
  contact.kind = EventKind::disc_disc;
  contact.mode = Mode::contact;
  contact.poly = DyPoly{Dyadic(0.75), Dyadic(-2.0), Dyadic(1.0)};
  const SlotVerdict v = check_slot({contact}, Dyadic(0.0), event_at(0.5, EventKind::disc_disc));
  EXPECT_TRUE(v.root_checked);
  EXPECT_LT(v.rel_error, 1e-16);
  // A graze (discriminant exactly 0) is a contact at its touching time.
  contact.poly = DyPoly{Dyadic(1.0), Dyadic(-2.0), Dyadic(1.0)};
  Claim none;
  const SlotVerdict g = check_slot({contact}, Dyadic(0.0), none);
  EXPECT_EQ(g.disagreement_class, 1) << "the engine found no contact; exactly there is a touch at s = 1";
  ASSERT_TRUE(g.exact);
  EXPECT_EQ(g.exact->compare(number::Rational(1)), 0);
}

TEST(Filter, AgreesWithTheExactPathOnRandomCertificates) {
  // The filter may give up, never answer differently.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  int decided = 0;
  for (int k = 0; k < 2000; ++k) {
    double c[5];
    for (double& x : c) x = u(rng) * std::ldexp(1.0, static_cast<int>(rng() % 20) - 10);
    if (k % 7 == 0) c[0] = 0;
    AeComponent a;
    a.mode = Mode::first_failure;
    a.poly = AePoly{Ae(c[0]), Ae(c[1]), Ae(c[2]), Ae(c[3]), Ae(c[4])};
    Component e = cert(DyPoly{Dyadic(c[0]), Dyadic(c[1]), Dyadic(c[2]), Dyadic(c[3]), Dyadic(c[4])});
    const double b = std::fabs(u(rng));
    for (int type : {0, 2}) {
      Claim claim;
      claim.type = type == 0 ? Claim::Type::none : Claim::Type::recheck;
      claim.t = Dyadic(b);
      claim.unit = Dyadic(0x1p-53);
      const FilterOutcome f = filter_slot({a}, type, -1, Ae(b), false);
      const SlotVerdict x = check_slot({e}, Dyadic(0.0), claim);
      EXPECT_EQ(f.decided ? f.wrong_signs : x.wrong_signs, x.wrong_signs);
      if (f.decided) {
        ++decided;
        // A claim the filter proved holds exactly.
        EXPECT_EQ(x.missed_class, -1);
        EXPECT_EQ(x.disagreement_class, -1);
      }
    }
  }
  EXPECT_GT(decided, 500);
}

}  // namespace
}  // namespace kinetri::verify
