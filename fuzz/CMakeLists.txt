# libFuzzer targets (clang only): one per input surface. Each body is a function
# kinetri_fuzz_<name>(data, size) in <name>.cpp; LLVMFuzzerTestOneInput wraps it only here
# (KINETRI_LIBFUZZER), so tests/fuzz replays the same bodies in the ordinary gcc build.
# For coverage-guided fuzzing of the libraries themselves, configure the whole build with
# -fsanitize=address,undefined -fsanitize=fuzzer-no-link (.ci/fuzz does; docs/fuzzing.md).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "KINETRI_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

# The sanitizers next to libFuzzer: ASan + UBSan for CI (the default), UBSan alone for long
# campaigns (.ci/fuzz's FUZZ_SANITIZERS; docs/fuzzing.md "Measured throughput" has the cost).
set(KINETRI_FUZZ_SANITIZERS "address,undefined" CACHE STRING "sanitizers of the fuzz targets, e.g. undefined")
set(KINETRI_FUZZ_TARGETS fuzz_triangulation_updates fuzz_predicates fuzz_roots fuzz_scene)
foreach(name ${KINETRI_FUZZ_TARGETS})
  add_executable(${name} ${name}.cpp)
  target_compile_definitions(${name} PRIVATE KINETRI_LIBFUZZER=1)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,${KINETRI_FUZZ_SANITIZERS}
                         -fno-sanitize-recover=undefined -g)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${KINETRI_FUZZ_SANITIZERS})
  target_link_libraries(${name} PRIVATE kinetri_verify kinetri_core kinetri_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
