#include "pendular/core/instruction_set.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>

namespace pendular {

namespace {
std::atomic<DryContactSimd> simd_limit{DryContactSimd::avx512};

/// PENDULAR_SIMD=0 switches the kernels off, PENDULAR_SIMD=avx2 keeps them to AVX2.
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

}  // namespace

DryContactSimd dry_contact_simd() noexcept {
  static const DryContactSimd usable = std::min(processor_level(), environment_limit());
  return std::min(usable, simd_limit.load(std::memory_order_relaxed));
}

#else

DryContactSimd dry_contact_simd() noexcept {
  return DryContactSimd::none;
}

#endif

}  // namespace pendular
