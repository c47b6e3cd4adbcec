#include "kinetri/number/types.hpp"

#include <stdexcept>

namespace kinetri::number {

unsigned set_mpfr_bits(unsigned bits) {
  if (bits < 2) throw std::invalid_argument("mpfr precision must be at least 2 bits");
  unsigned d10 = 1;
  while (bmp::detail::digits10_2_2(d10) < bits) ++d10;
  Mpfr::default_precision(d10);
  Interval::default_precision(d10);
  return mpfr_bits();
}

unsigned mpfr_bits() {
  return static_cast<unsigned>(bmp::detail::digits10_2_2(Mpfr::default_precision()));
}

}  // namespace kinetri::number
