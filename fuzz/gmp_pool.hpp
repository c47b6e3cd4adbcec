// GMP's (and so MPFR's, Boost's and CGAL's) limb buffers from a free-list pool instead of
// malloc, in the libFuzzer build only (KINETRI_FUZZ_ENTRY installs it).
//
// Why: the exact fallbacks of the predicates allocate per operation (mpq_init two blocks,
// mpz_mul and mpq_set_d reallocs): ~5,000 GMP allocations of an execution of
// fuzz_triangulation_updates against ~600 operator new (callgrind of the gcc body,
// docs/fuzzing.md "Measured throughput"). Under ASan each malloc records a 30-frame stack in
// the stack depot, fills the block, and each free goes through the 256 MB quarantine, whose
// fresh pages fault: most of an execution's cost. libgmp is not instrumented, so ASan checks
// no access to a limb buffer anyway (only our code's accesses to the mpq/mpz structs, which
// stay on the instrumented stack and heap); LeakSanitizer still sees every leaked number
// (its struct is on the instrumented heap). A freed block is poisoned until reused, so an
// instrumented access to it is still reported (without the quarantine's delay).
//
// Layout: one reserved (MAP_NORESERVE) arena cut into one region per size class (16-byte
// steps up to 512 bytes), so a block's class follows from its address and GMP's size
// arguments are not trusted. A block outside the arena (larger sizes, a full region, or a
// number allocated by a static initializer before install()) goes to malloc/realloc/free.
// Single-threaded, like libFuzzer's callback (-jobs, -workers and -fork run processes).
// KINETRI_FUZZ_GMP_MALLOC (set to any value) keeps GMP on malloc, e.g. to compare or to have
// LeakSanitizer and the quarantine see GMP's blocks.
#pragma once

#include <gmp.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#include <sanitizer/asan_interface.h>
#endif
#endif
#ifndef ASAN_POISON_MEMORY_REGION
#define ASAN_POISON_MEMORY_REGION(addr, size) ((void)(addr), (void)(size))
#define ASAN_UNPOISON_MEMORY_REGION(addr, size) ((void)(addr), (void)(size))
#endif

namespace kinetri::fuzz::gmp_pool {

constexpr std::size_t kStep = 16;                          // malloc's alignment
constexpr std::size_t kClasses = 32;                       // blocks of 16 .. 512 bytes
constexpr std::size_t kRegion = std::size_t{32} << 20;     // reserved per class

struct Pool {
  char* base = nullptr;  // kClasses regions of kRegion bytes
  char* top[kClasses] = {};
  void* free[kClasses] = {};
};

inline Pool& pool() {
  static Pool p;
  return p;
}

inline bool owns(const Pool& p, const void* q) {
  const char* c = static_cast<const char*>(q);
  return p.base != nullptr && c >= p.base && c < p.base + kClasses * kRegion;
}

inline void* checked(void* q, std::size_t n) {
  if (q == nullptr && n != 0) {
    std::fprintf(stderr, "gmp_pool: out of memory (%zu bytes)\n", n);
    std::abort();
  }
  return q;
}

inline void* allocate(std::size_t n) {
  Pool& p = pool();
  const std::size_t c = n == 0 ? 0 : (n - 1) / kStep;
  if (c >= kClasses) return checked(std::malloc(n), n);
  const std::size_t size = (c + 1) * kStep;
  if (void* q = p.free[c]) {
    ASAN_UNPOISON_MEMORY_REGION(q, size);
    std::memcpy(&p.free[c], q, sizeof(void*));
    return q;
  }
  if (p.top[c] + size > p.base + (c + 1) * kRegion) return checked(std::malloc(n), n);  // region full
  void* q = p.top[c];
  p.top[c] += size;
  return q;
}

inline void release(void* q, std::size_t /*n: not trusted*/) {
  Pool& p = pool();
  if (!owns(p, q)) return std::free(q);
  const std::size_t c = static_cast<std::size_t>(static_cast<char*>(q) - p.base) / kRegion;
  std::memcpy(q, &p.free[c], sizeof(void*));
  p.free[c] = q;
  ASAN_POISON_MEMORY_REGION(q, (c + 1) * kStep);
}

inline void* reallocate(void* q, std::size_t /*old_n: not trusted*/, std::size_t new_n) {
  Pool& p = pool();
  if (!owns(p, q)) return checked(std::realloc(q, new_n), new_n);
  const std::size_t c = static_cast<std::size_t>(static_cast<char*>(q) - p.base) / kRegion;
  const std::size_t size = (c + 1) * kStep;
  if (new_n <= size && (new_n - 1) / kStep == c) return q;  // same class
  void* r = allocate(new_n);
  std::memcpy(r, q, std::min(size, new_n));  // the whole old block is ours to read
  release(q, size);
  return r;
}

/// Routes GMP's allocations through the pool (idempotent; no-op when KINETRI_FUZZ_GMP_MALLOC is set).
inline void install() {
  Pool& p = pool();
  if (p.base != nullptr || std::getenv("KINETRI_FUZZ_GMP_MALLOC")) return;
  void* a = mmap(nullptr, kClasses * kRegion, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE,
                 -1, 0);
  if (a == MAP_FAILED) return;  // GMP stays on malloc
  p.base = static_cast<char*>(a);
  for (std::size_t c = 0; c < kClasses; ++c) p.top[c] = p.base + c * kRegion;
  mp_set_memory_functions(allocate, reallocate, release);
}

}  // namespace kinetri::fuzz::gmp_pool
