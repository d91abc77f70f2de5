#include "pendular/force/dry_contact_simd.hpp"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <cstring>

#include "pendular/contact/contact_laws.hpp"
#include "pendular/liquid/liquid_laws.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace pendular {

namespace {
std::atomic<DryContactSimd> simd_limit{DryContactSimd::avx512};

/// PENDULAR_SIMD=0 switches the kernel off, PENDULAR_SIMD=avx2 keeps it to AVX2.
[[maybe_unused]] DryContactSimd environment_limit() noexcept {
  const char* value = std::getenv("PENDULAR_SIMD");
  if (value == nullptr) return DryContactSimd::avx512;
  if (std::strcmp(value, "0") == 0) return DryContactSimd::none;
  if (std::strcmp(value, "avx2") == 0) return DryContactSimd::avx2;
  return DryContactSimd::avx512;
}
}  // namespace

void set_dry_contact_simd_limit(DryContactSimd limit) noexcept {
  simd_limit.store(limit, std::memory_order_relaxed);
}

#if defined(__x86_64__)

namespace {

DryContactSimd processor_level() noexcept {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") != 0) return DryContactSimd::avx512;
  if (__builtin_cpu_supports("avx2") != 0) return DryContactSimd::avx2;
  return DryContactSimd::none;
}

// The two instruction sets' kernels: the same stages over each set's lane operations.
#define PENDULAR_KERNEL_STAGES "pendular/force/simd/dry_contact_stages.inc"
#include "pendular/force/simd/each_instruction_set.inc"
#undef PENDULAR_KERNEL_STAGES

}  // namespace

DryContactSimd dry_contact_simd() noexcept {
  static const DryContactSimd usable = std::min(processor_level(), environment_limit());
  return std::min(usable, simd_limit.load(std::memory_order_relaxed));
}

void accumulate_dry_hertz_pairs_simd(const DryContactArrays& a, std::size_t begin,
                                     std::size_t end) noexcept {
  if (dry_contact_simd() == DryContactSimd::avx512) {
    avx512_lanes::accumulate_pairs(a, begin, end);
  } else {
    avx2_lanes::accumulate_pairs(a, begin, end);
  }
}

#else

DryContactSimd dry_contact_simd() noexcept {
  return DryContactSimd::none;
}

void accumulate_dry_hertz_pairs_simd(const DryContactArrays&, std::size_t, std::size_t) noexcept {
  std::abort();  // never called: dry_contact_simd_available() is false off x86-64
}

#endif

}  // namespace pendular
