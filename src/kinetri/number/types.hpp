// The number types kinetri is instantiated on, as aliases. Expression templates are off:
// generic code writes `auto x = a * b` and must get a value, not a lazy expression.
#pragma once

#include <boost/multiprecision/float128.hpp>
#include <boost/multiprecision/gmp.hpp>
#include <boost/multiprecision/mpfi.hpp>
#include <boost/multiprecision/mpfr.hpp>

namespace kinetri::number {

namespace bmp = boost::multiprecision;

using Float128 = bmp::float128;
/// MPFR float whose precision is set at run time (`set_mpfr_bits`), CLI name `mpfr-BITS`.
using Mpfr = bmp::number<bmp::mpfr_float_backend<0>, bmp::et_off>;
/// Exact rational (GMP mpq).
using Rational = bmp::number<bmp::gmp_rational, bmp::et_off>;
/// MPFI interval; its precision follows the same run-time setting as Mpfr.
using Interval = bmp::number<bmp::mpfi_float_backend<0>, bmp::et_off>;

/// Sets the working precision, in bits, of Mpfr and Interval values created after the
/// call. Boost counts precision in decimal digits; we pick the fewest digits whose
/// binary precision is at least `bits`, and return the binary precision obtained.
unsigned set_mpfr_bits(unsigned bits);
/// Binary precision (bits) that a newly created Mpfr value gets.
unsigned mpfr_bits();

}  // namespace kinetri::number
