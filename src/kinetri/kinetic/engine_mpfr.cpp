// Engine instantiated for number::Mpfr, in its own translation unit.
#include "kinetri/kinetic/engine_impl.hpp"

template class kinetri::kinetic::Engine<kinetri::number::Mpfr>;
