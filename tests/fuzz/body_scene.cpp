// The fuzz_scene body (fuzz/fuzz_scene.cpp) compiled into the test binary, without its
// libFuzzer entry point, so the corpus replay runs exactly the fuzzer's checks.
#include "fuzz/fuzz_scene.cpp"
