// One instantiation of the root finders per floating number type, so that the engine's
// translation units compile them once (see the extern declarations in roots.hpp).
#include "kinetri/polynomial/roots.hpp"

namespace kinetri::polynomial {

#define KINETRI_POLYNOMIAL_ROOTS_INSTANTIATE(T)                                              \
  template std::optional<T> first_failure<T>(const Polynomial<T>&, const T&,                 \
                                             const std::optional<T>&);                       \
  template std::optional<T> collision_time<T>(const T&, const T&, const T&, const T&,        \
                                              const T&);
KINETRI_POLYNOMIAL_ROOTS_INSTANTIATE(double)
KINETRI_POLYNOMIAL_ROOTS_INSTANTIATE(long double)
KINETRI_POLYNOMIAL_ROOTS_INSTANTIATE(number::Float128)
KINETRI_POLYNOMIAL_ROOTS_INSTANTIATE(number::Mpfr)
#undef KINETRI_POLYNOMIAL_ROOTS_INSTANTIATE

}  // namespace kinetri::polynomial
