#include "verify/shadow_verifier_impl.hpp"

template class kinetri::verify::ShadowVerifier<kinetri::number::Mpfr>;
template kinetri::verify::VerifyReport kinetri::verify::verify_run<kinetri::number::Mpfr>(
    const kinetri::kinetic::EngineConfig&, const kinetri::verify::RunSpec&);
