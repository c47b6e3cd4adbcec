// The fuzz_roots body (fuzz/fuzz_roots.cpp) compiled into the test binary, without its
// libFuzzer entry point, so the corpus replay runs exactly the fuzzer's checks.
#include "fuzz/fuzz_roots.cpp"
