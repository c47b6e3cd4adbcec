// Engine instantiated for number::Float128, in its own translation unit.
#include "kinetri/kinetic/engine_impl.hpp"

template class kinetri::kinetic::Engine<kinetri::number::Float128>;
