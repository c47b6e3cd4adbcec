// Explicit instantiations of the wall-contact search for the floating number types.
#include "kinetri/physics/wall_roots.hpp"

namespace kinetri::physics {

#define KINETRI_PHYSICS_WALL_ROOTS_INSTANTIATE(T)                                              \
  template WallSearch<T> first_wall_contact<T>(const WallGap<T>&, const T&, WallSearchStats&); \
  template T no_wall_contact_before<T>(const WallGap<T>&);
KINETRI_PHYSICS_WALL_ROOTS_INSTANTIATE(double)
KINETRI_PHYSICS_WALL_ROOTS_INSTANTIATE(long double)
KINETRI_PHYSICS_WALL_ROOTS_INSTANTIATE(number::Float128)
KINETRI_PHYSICS_WALL_ROOTS_INSTANTIATE(number::Mpfr)
#undef KINETRI_PHYSICS_WALL_ROOTS_INSTANTIATE

}  // namespace kinetri::physics
