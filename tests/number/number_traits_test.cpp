#include "kinetri/number/number_traits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace kinetri::number {
namespace {

template <class T>
class NumberTraitsTest : public ::testing::Test {};

using AllTypes = ::testing::Types<double, long double, Float128, Mpfr, Rational, Interval>;
TYPED_TEST_SUITE(NumberTraitsTest, AllTypes);

TYPED_TEST(NumberTraitsTest, ConversionFromDoubleIsExact) {
  using Tr = NumberTraits<TypeParam>;
  set_mpfr_bits(256);
  for (double d : {0.0, -0.0, 1.0, 0.1, -3.5e-300, 1e300, std::numeric_limits<double>::denorm_min(),
                   std::nextafter(1.0, 2.0)}) {
    const TypeParam x = Tr::from_double(d);
    EXPECT_EQ(Tr::to_double(x), d) << Tr::name();
  }
}

TYPED_TEST(NumberTraitsTest, SignAndCompare) {
  using Tr = NumberTraits<TypeParam>;
  const TypeParam a = Tr::from_double(-2.0), b = Tr::from_double(3.0), z = Tr::from_double(0.0);
  EXPECT_EQ(Tr::sign(a), Sign::negative);
  EXPECT_EQ(Tr::sign(b), Sign::positive);
  EXPECT_EQ(Tr::sign(z), Sign::zero);
  EXPECT_EQ(Tr::compare(a, b), -1);
  EXPECT_EQ(Tr::compare(b, a), 1);
  EXPECT_FALSE(Tr::name().empty());
}

TEST(NumberTraits, ExactnessFlags) {
  EXPECT_TRUE(NumberTraits<Rational>::is_exact);
  EXPECT_FALSE(NumberTraits<double>::is_exact);
  EXPECT_TRUE(NumberTraits<Interval>::is_interval);
}

TEST(NumberTraits, MpfrPrecisionIsAtLeastRequested) {
  for (unsigned bits : {64u, 128u, 256u, 1000u}) {
    const unsigned got = set_mpfr_bits(bits);
    EXPECT_GE(got, bits);
    EXPECT_LE(got, bits + 8);
    EXPECT_EQ(NumberTraits<Mpfr>::name(), "mpfr-" + std::to_string(got));
  }
  set_mpfr_bits(256);
}

TEST(NumberTraits, RationalArithmeticIsExact) {
  const Rational third = Rational(1) / Rational(3);
  EXPECT_EQ(third * Rational(3), Rational(1));
  // 0.1 as a double is not 1/10: the conversion keeps the double's value.
  EXPECT_NE(NumberTraits<Rational>::from_double(0.1), Rational(1) / Rational(10));
}

TEST(NumberTraits, IntervalSignThrowsWhenUncertain) {
  set_mpfr_bits(64);
  const Interval x = Interval(1) / Interval(3) - Interval(0.3333333333333333);  // straddles? no: tiny positive
  const Interval wide(-1.0, 1.0);
  EXPECT_THROW(NumberTraits<Interval>::sign(wide), UncertainSign);
  EXPECT_NO_THROW(NumberTraits<Interval>::sign(Interval(2.0)));
  (void)x;
  set_mpfr_bits(256);
}

}  // namespace
}  // namespace kinetri::number
