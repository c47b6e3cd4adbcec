# kinetri: event-driven disc simulation on a kinetic regular triangulation, generic on
# its number type. Targets: kinetri_core (library), kinetri_verify (exact oracles, CGAL),
# kinetri (the command), kinetri_tests (GoogleTest + RapidCheck), benchmarks and fuzzers
# behind options.
cmake_minimum_required(VERSION 3.22)
project(kinetri VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# GNU extensions stay on: Boost's float128 needs __float128, which -std=c++20 hides.
set(CMAKE_CXX_EXTENSIONS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

option(KINETRI_BUILD_TESTS "Build the tests" ON)
option(KINETRI_BUILD_BENCHMARKS "Build Google Benchmark programs (tests/bench)" ON)
option(KINETRI_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

# Eigen before CGAL: CGAL's own FindEigen3 gives no Eigen3::Eigen target.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
find_library(GMP_LIB gmp REQUIRED)
find_library(GMPXX_LIB gmpxx REQUIRED)
find_library(MPFR_LIB mpfr REQUIRED)
find_library(MPFI_LIB mpfi REQUIRED)

add_library(kinetri_warnings INTERFACE)
target_compile_options(kinetri_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-psabi)

# --- core library: everything under src/kinetri except the command (cli/) ---
file(GLOB_RECURSE KINETRI_CORE_SOURCES CONFIGURE_DEPENDS src/kinetri/*.cpp)
list(FILTER KINETRI_CORE_SOURCES EXCLUDE REGEX ".*/src/kinetri/cli/.*")
add_library(kinetri_core STATIC ${KINETRI_CORE_SOURCES})
add_library(kinetri::core ALIAS kinetri_core)
# The AVX-512 flip kernel and face filter: each lane must round every multiply and add on its own, as the
# scalar code does, and avx512f enables FMA, into which GCC contracts vector a * b + c
# (src/kinetri/kinetic/flip_batch_avx512.cpp, face_batch_avx512.cpp; the target flags are their
# functions' attributes).
# GCC 12 warns (maybe-)uninitialized in its own avx512fintrin.h (_mm512_undefined_pd's `__Y = __Y`,
# GCC bug 105593): a false positive, silenced for this file alone.
set_source_files_properties(src/kinetri/kinetic/flip_batch_avx512.cpp src/kinetri/kinetic/face_batch_avx512.cpp PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized;-Wno-uninitialized>")
target_include_directories(kinetri_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kinetri_core
  PUBLIC Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json
         ${MPFI_LIB} ${MPFR_LIB} ${GMPXX_LIB} ${GMP_LIB} quadmath
  PRIVATE kinetri_warnings)

# --- verify library: exact oracles (CGAL, algebraic kernel); heavy headers stay here ---
file(GLOB_RECURSE KINETRI_VERIFY_SOURCES CONFIGURE_DEPENDS verify/*.cpp)
add_library(kinetri_verify STATIC ${KINETRI_VERIFY_SOURCES})
add_library(kinetri::verify ALIAS kinetri_verify)
target_include_directories(kinetri_verify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(kinetri_verify PUBLIC CGAL_USE_MPFI)
target_link_libraries(kinetri_verify PUBLIC kinetri_core CGAL::CGAL PRIVATE kinetri_warnings)

# --- the command ---
file(GLOB KINETRI_CLI_SOURCES CONFIGURE_DEPENDS src/kinetri/cli/*.cpp)
add_executable(kinetri ${KINETRI_CLI_SOURCES})
target_link_libraries(kinetri PRIVATE kinetri_verify kinetri_core CLI11::CLI11 kinetri_warnings)

if(KINETRI_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(rapidcheck REQUIRED)
  include(GoogleTest)
  file(GLOB_RECURSE KINETRI_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  list(FILTER KINETRI_TEST_SOURCES EXCLUDE REGEX ".*/tests/bench/.*")
  # Developers may build a subset of the tests, e.g. -DKINETRI_TEST_ONLY=tests/kinetic/
  set(KINETRI_TEST_ONLY "" CACHE STRING "Regex: build only the test sources matching it")
  if(KINETRI_TEST_ONLY)
    list(FILTER KINETRI_TEST_SOURCES INCLUDE REGEX "${KINETRI_TEST_ONLY}")
  endif()
  add_executable(kinetri_tests ${KINETRI_TEST_SOURCES})
  target_include_directories(kinetri_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_compile_definitions(kinetri_tests PRIVATE
    KINETRI_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    KINETRI_BINARY="$<TARGET_FILE:kinetri>")
  target_link_libraries(kinetri_tests PRIVATE kinetri_verify kinetri_core
    rapidcheck rapidcheck_gtest GTest::gtest GTest::gtest_main kinetri_warnings)
  add_dependencies(kinetri_tests kinetri)
  gtest_discover_tests(kinetri_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()

if(KINETRI_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB KINETRI_BENCH_SOURCES CONFIGURE_DEPENDS tests/bench/*.cpp)
  foreach(src ${KINETRI_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE kinetri_verify kinetri_core benchmark::benchmark kinetri_warnings)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  endforeach()
endif()

if(KINETRI_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# --- MPI for `kinetri campaign` (docs/campaigns.md): ranks split a campaign's cases ---
option(KINETRI_MPI "Build kinetri campaign with MPI (run it under mpirun to split cases over ranks)" OFF)
if(KINETRI_MPI)
  # Only the C API is used (from C++): the deprecated MPI C++ bindings are not needed.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(kinetri PRIVATE MPI::MPI_CXX)
  target_compile_definitions(kinetri PRIVATE KINETRI_WITH_MPI=1)
  if(TARGET kinetri_tests)
    # The campaign test compares an mpirun campaign with a single-process one when the
    # launcher exists.
    if(MPIEXEC_EXECUTABLE)
      target_compile_definitions(kinetri_tests PRIVATE KINETRI_MPIEXEC="${MPIEXEC_EXECUTABLE}")
    else()
      message(WARNING "KINETRI_MPI is ON but no mpiexec was found: the MPI campaign test is not built")
    endif()
  endif()
endif()
