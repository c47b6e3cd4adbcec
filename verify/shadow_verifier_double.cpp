#include "verify/shadow_verifier_impl.hpp"

template class kinetri::verify::ShadowVerifier<double>;
template kinetri::verify::VerifyReport kinetri::verify::verify_run<double>(
    const kinetri::kinetic::EngineConfig&, const kinetri::verify::RunSpec&);
