// Engine instantiated for long double, in its own translation unit.
#include "kinetri/kinetic/engine_impl.hpp"

template class kinetri::kinetic::Engine<long double>;
