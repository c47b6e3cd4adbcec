#include "verify/shadow_verifier_impl.hpp"

template class kinetri::verify::ShadowVerifier<long double>;
template kinetri::verify::VerifyReport kinetri::verify::verify_run<long double>(
    const kinetri::kinetic::EngineConfig&, const kinetri::verify::RunSpec&);
