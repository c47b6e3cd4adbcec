#include "verify/shadow_verifier_impl.hpp"

template class kinetri::verify::ShadowVerifier<kinetri::number::Float128>;
template kinetri::verify::VerifyReport kinetri::verify::verify_run<kinetri::number::Float128>(
    const kinetri::kinetic::EngineConfig&, const kinetri::verify::RunSpec&);
