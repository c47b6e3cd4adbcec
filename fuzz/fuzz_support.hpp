// Shared by the fuzz bodies: a byte reader that never fails (missing bytes read as 0, so
// every input decodes) and the failure report. A failed check prints its message and
// aborts under libFuzzer (KINETRI_LIBFUZZER); in the gcc corpus replay it throws
// FuzzFailure so the test can name the corpus file that failed.
#pragma once

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

namespace kinetri::fuzz {

struct FuzzFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] inline void fail(const std::string& what) {
#ifdef KINETRI_LIBFUZZER
  std::fprintf(stderr, "\nKINETRI FUZZ FAILURE: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
#else
  throw FuzzFailure(what);
#endif
}

/// Sequential reader over the fuzzer's bytes.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  std::size_t left() const { return n_ - i_; }
  bool empty() const { return i_ >= n_; }
  std::uint8_t u8() { return i_ < n_ ? p_[i_++] : 0; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() { return u16() | (static_cast<std::uint32_t>(u16()) << 16); }
  std::uint64_t u64() { return u32() | (static_cast<std::uint64_t>(u32()) << 32); }
  /// An integer in [lo, hi] (hi - lo < 2^16).
  int range(int lo, int hi) {
    const unsigned span = static_cast<unsigned>(hi - lo + 1);
    return lo + static_cast<int>((span <= 256 ? u8() : u16()) % span);
  }
  /// Any finite double, from its bit pattern (NaN and infinities become their payload's
  /// finite neighbour, so subnormals and 1e308 stay reachable).
  double finite_double() {
    std::uint64_t bits = u64();
    double d = std::bit_cast<double>(bits);
    if (!std::isfinite(d)) d = std::bit_cast<double>(bits & ~(std::uint64_t{1} << 62));
    return d;
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_, i_ = 0;
};

/// Formats a double so that it reads back bit for bit.
inline std::string hex(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

}  // namespace kinetri::fuzz

/// Checks a condition; on failure reports the streamed message (with file and line).
#define KINETRI_FUZZ_CHECK(cond, msg)                                              \
  do {                                                                             \
    if (!(cond)) {                                                                 \
      std::ostringstream kinetri_fuzz_os_;                                         \
      kinetri_fuzz_os_ << __FILE__ << ":" << __LINE__ << ": " #cond ": " << msg;   \
      ::kinetri::fuzz::fail(kinetri_fuzz_os_.str());                               \
    }                                                                              \
  } while (0)

/// The libFuzzer entry points, only in the fuzzer build. Initialization moves GMP's
/// allocations to a pool (fuzz/gmp_pool.hpp: under ASan they were most of an execution).
#ifdef KINETRI_LIBFUZZER
#include "fuzz/gmp_pool.hpp"
#define KINETRI_FUZZ_ENTRY(body)                                                     \
  extern "C" int LLVMFuzzerInitialize(int*, char***) {                               \
    ::kinetri::fuzz::gmp_pool::install();                                            \
    return 0;                                                                        \
  }                                                                                  \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    return body(data, size);                                                         \
  }
#else
#define KINETRI_FUZZ_ENTRY(body)
#endif
