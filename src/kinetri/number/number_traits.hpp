// NumberTraits<T>: what kinetri needs to know about each number type it runs on. One
// specialization per type below; the primary template refuses to compile, naming the fix
// (the approach of Eigen's NumTraits). Arithmetic code uses only +, -, *, / and these.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>

#include <boost/math/constants/constants.hpp>

#include "kinetri/number/sign.hpp"
#include "kinetri/number/types.hpp"

namespace kinetri::number {

template <class T>
inline constexpr bool dependent_false = false;

template <class T>
struct NumberTraits {
  static_assert(dependent_false<T>,
                "kinetri::number::NumberTraits<T> is not specialized for this type: add a "
                "specialization in src/kinetri/number/number_traits.hpp (name, is_exact, "
                "sign, from_double, to_double, ...)");
};

/// Exact conversions of binary floating-point values to rationals (number_traits.cpp).
Rational exact_rational(double x);
Rational exact_rational(long double x);
Rational exact_rational(const Float128& x);
Rational exact_rational(const Mpfr& x);

/// Members shared by the native IEEE types.
template <class T>
struct IeeeTraits {
  static constexpr bool is_exact = false;
  static constexpr bool is_interval = false;
  static constexpr bool has_sqrt = true;
  static Sign sign(const T& x) { return x > 0 ? Sign::positive : x < 0 ? Sign::negative : Sign::zero; }
  static int compare(const T& a, const T& b) { return a < b ? -1 : (b < a ? 1 : 0); }
  static T from_double(double d) { return T(d); }  // exact: every double is a T
  /// Exact value as a rational (every binary float is a dyadic rational).
  static Rational to_rational(const T& x) { return exact_rational(x); }
  static double to_double(const T& x) { return static_cast<double>(x); }
  static T sqrt(const T& x) { using std::sqrt; return sqrt(x); }
  static T abs(const T& x) { using std::abs; return abs(x); }
  static bool is_finite(const T& x) { using std::isfinite; return isfinite(x); }
  /// The C library's sin and cos (glibc: within 1-2 ulps for every finite argument,
  /// with exact argument reduction); pi correctly rounded.
  static T sin(const T& x) { using std::sin; return sin(x); }
  static T cos(const T& x) { using std::cos; return cos(x); }
  static T pi() { return std::numbers::pi_v<T>; }
};

template <>
struct NumberTraits<double> : IeeeTraits<double> {
  static std::string name() { return "double"; }
  static constexpr int digits = 53;
};

template <>
struct NumberTraits<long double> : IeeeTraits<long double> {
  static std::string name() { return "long-double"; }
  static constexpr int digits = std::numeric_limits<long double>::digits;
};

template <>
struct NumberTraits<Float128> {
  static std::string name() { return "float128"; }
  static constexpr int digits = 113;
  static constexpr bool is_exact = false;
  static constexpr bool is_interval = false;
  static constexpr bool has_sqrt = true;
  static Sign sign(const Float128& x) { return x > 0 ? Sign::positive : x < 0 ? Sign::negative : Sign::zero; }
  static int compare(const Float128& a, const Float128& b) { return a < b ? -1 : (b < a ? 1 : 0); }
  static Float128 from_double(double d) { return Float128(d); }
  static Rational to_rational(const Float128& x) { return exact_rational(x); }
  static double to_double(const Float128& x) { return x.convert_to<double>(); }
  static Float128 sqrt(const Float128& x) { return boost::multiprecision::sqrt(x); }
  static Float128 abs(const Float128& x) { return boost::multiprecision::abs(x); }
  static bool is_finite(const Float128& x) { return boost::multiprecision::isfinite(x); }
  /// libquadmath's sinq and cosq; pi correctly rounded (Boost.Math's constant).
  static Float128 sin(const Float128& x) { return boost::multiprecision::sin(x); }
  static Float128 cos(const Float128& x) { return boost::multiprecision::cos(x); }
  static Float128 pi() { return boost::math::constants::pi<Float128>(); }
};

template <>
struct NumberTraits<Mpfr> {
  static std::string name() { return "mpfr-" + std::to_string(mpfr_bits()); }
  static int digits() { return static_cast<int>(mpfr_bits()); }
  static constexpr bool is_exact = false;
  static constexpr bool is_interval = false;
  static constexpr bool has_sqrt = true;
  static Sign sign(const Mpfr& x) { int s = x.sign(); return s > 0 ? Sign::positive : s < 0 ? Sign::negative : Sign::zero; }
  static int compare(const Mpfr& a, const Mpfr& b) { int c = a.compare(b); return (c > 0) - (c < 0); }
  /// Exact as long as the precision is at least 53 bits (set_mpfr_bits enforces nothing:
  /// a lower precision is a user's deliberate experiment and rounds here).
  static Mpfr from_double(double d) { return Mpfr(d); }
  static Rational to_rational(const Mpfr& x) { return exact_rational(x); }
  static double to_double(const Mpfr& x) { return x.convert_to<double>(); }
  static Mpfr sqrt(const Mpfr& x) { return boost::multiprecision::sqrt(x); }
  static Mpfr abs(const Mpfr& x) { return boost::multiprecision::abs(x); }
  static bool is_finite(const Mpfr& x) { return boost::multiprecision::isfinite(x); }
  /// MPFR's correctly rounded sin, cos and pi at the current precision.
  static Mpfr sin(const Mpfr& x) { return boost::multiprecision::sin(x); }
  static Mpfr cos(const Mpfr& x) { return boost::multiprecision::cos(x); }
  static Mpfr pi() {
    Mpfr r;
    mpfr_const_pi(r.backend().data(), MPFR_RNDN);
    return r;
  }
};

template <>
struct NumberTraits<Rational> {
  static std::string name() { return "rational"; }
  static constexpr bool is_exact = true;
  static constexpr bool is_interval = false;
  static constexpr bool has_sqrt = false;  // roots of certificates go to the algebraic kernel
  static Sign sign(const Rational& x) { int s = x.sign(); return s > 0 ? Sign::positive : s < 0 ? Sign::negative : Sign::zero; }
  static int compare(const Rational& a, const Rational& b) { int c = a.compare(b); return (c > 0) - (c < 0); }
  static Rational from_double(double d) { return Rational(d); }  // exact: GMP converts bit for bit
  static Rational to_rational(const Rational& x) { return x; }
  static double to_double(const Rational& x) { return x.convert_to<double>(); }
  static Rational abs(const Rational& x) { return boost::multiprecision::abs(x); }
  static bool is_finite(const Rational&) { return true; }
};

template <>
struct NumberTraits<Interval> {
  static std::string name() { return "interval-" + std::to_string(mpfr_bits()); }
  static constexpr bool is_exact = false;
  static constexpr bool is_interval = true;
  static constexpr bool has_sqrt = true;
  /// The sign when the interval decides it; throws UncertainSign when 0 is inside and the
  /// interval is not the point {0}.
  static Sign sign(const Interval& x) {
    if (boost::multiprecision::lower(x) > 0) return Sign::positive;
    if (boost::multiprecision::upper(x) < 0) return Sign::negative;
    if (boost::multiprecision::lower(x) == 0 && boost::multiprecision::upper(x) == 0) return Sign::zero;
    throw UncertainSign();
  }
  static int compare(const Interval& a, const Interval& b) { return to_int(sign(a - b)); }
  static Interval from_double(double d) { return Interval(d); }
  static double to_double(const Interval& x) { return boost::multiprecision::median(x).convert_to<double>(); }
  static Interval sqrt(const Interval& x) { return boost::multiprecision::sqrt(x); }
  static Interval abs(const Interval& x) { return boost::multiprecision::abs(x); }
  static bool is_finite(const Interval& x) {
    return boost::multiprecision::isfinite(boost::multiprecision::lower(x)) &&
           boost::multiprecision::isfinite(boost::multiprecision::upper(x));
  }
  /// MPFI's enclosures of sin, cos and pi at the current precision.
  static Interval sin(const Interval& x) { return boost::multiprecision::sin(x); }
  static Interval cos(const Interval& x) { return boost::multiprecision::cos(x); }
  static Interval pi() {
    Interval r;
    mpfi_const_pi(r.backend().data());
    return r;
  }
};

/// Shorthands for generic code.
template <class T> Sign sign_of(const T& x) { return NumberTraits<T>::sign(x); }
template <class T> T from_double(double d) { return NumberTraits<T>::from_double(d); }
template <class T> double to_double(const T& x) { return NumberTraits<T>::to_double(x); }

}  // namespace kinetri::number
