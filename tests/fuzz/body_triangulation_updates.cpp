// The fuzz_triangulation_updates body (fuzz/fuzz_triangulation_updates.cpp) compiled into the test binary, without its
// libFuzzer entry point, so the corpus replay runs exactly the fuzzer's checks.
#include "fuzz/fuzz_triangulation_updates.cpp"
