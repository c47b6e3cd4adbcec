#include "kinetri/number/number_traits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <concepts>
#include <string>
#include <type_traits>
#include <limits>

namespace kinetri::number {
namespace {

// What generic code may rely on, checked at compile time for every supported type. (A
// type *without* a specialization cannot be tested here: the primary template's
// static_assert fires on instantiation, which gtest cannot observe; the requires-expression
// below is the positive half of that contract.)
template <class T>
concept HasNumberTraits = requires(const T& a, double d) {
  { NumberTraits<T>::name() } -> std::convertible_to<std::string>;
  { NumberTraits<T>::is_exact } -> std::convertible_to<bool>;
  { NumberTraits<T>::is_interval } -> std::convertible_to<bool>;
  { NumberTraits<T>::has_sqrt } -> std::convertible_to<bool>;
  { NumberTraits<T>::sign(a) } -> std::same_as<Sign>;
  { NumberTraits<T>::compare(a, a) } -> std::same_as<int>;
  { NumberTraits<T>::from_double(d) } -> std::same_as<T>;
  { NumberTraits<T>::to_double(a) } -> std::same_as<double>;
  { NumberTraits<T>::abs(a) } -> std::convertible_to<T>;
  { NumberTraits<T>::is_finite(a) } -> std::same_as<bool>;
  { a + a } -> std::convertible_to<T>;
  { a - a } -> std::convertible_to<T>;
  { a * a } -> std::convertible_to<T>;
};
static_assert(HasNumberTraits<double>);
static_assert(HasNumberTraits<long double>);
static_assert(HasNumberTraits<Float128>);
static_assert(HasNumberTraits<Mpfr>);
static_assert(HasNumberTraits<Rational>);
static_assert(HasNumberTraits<Interval>);
// Expression templates are off (types.hpp): a product is a value of the type itself.
static_assert(std::is_same_v<decltype(Rational() * Rational()), Rational>);
static_assert(std::is_same_v<decltype(Mpfr() * Mpfr()), Mpfr>);
static_assert(std::is_same_v<decltype(Interval() * Interval()), Interval>);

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

TYPED_TEST(NumberTraitsTest, AbsAndFiniteness) {
  using Tr = NumberTraits<TypeParam>;
  set_mpfr_bits(256);
  EXPECT_EQ(Tr::to_double(Tr::abs(Tr::from_double(-2.5))), 2.5);
  EXPECT_TRUE(Tr::is_finite(Tr::from_double(1e300)));
  // Sign of a tiny difference that double itself would round to zero: 1 + 2^-60 - 1.
  const TypeParam one = Tr::from_double(1.0), tiny = Tr::from_double(0x1p-60);
  const Sign s = Tr::sign(TypeParam((one + tiny) - one));
  if constexpr (std::is_same_v<TypeParam, double>) {
    EXPECT_EQ(s, Sign::zero);  // 53 bits: the sum rounds back to 1
  } else if constexpr (std::is_same_v<TypeParam, long double>) {
    EXPECT_EQ(s, Sign::positive);  // x87 64-bit significand keeps 2^-60
  } else {
    EXPECT_EQ(s, Sign::positive);
  }
}

TEST(NumberTraits, RationalToDoubleRoundsToNearest) {
  EXPECT_EQ(NumberTraits<Rational>::to_double(Rational(1) / Rational(3)), 1.0 / 3.0);
  EXPECT_EQ(NumberTraits<Rational>::to_double(Rational(2) / Rational(3)), 2.0 / 3.0);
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
