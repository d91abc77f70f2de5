#pragma once
// The instruction set of the vectorised passes, chosen once at run time: the build stays generic
// x86-64; processors with AVX-512F take eight lanes, those with AVX2 four, others (or
// PENDULAR_SIMD=0 in the environment) the scalar path. One switch for every vectorised pass: the
// pair kernels (force/dry_contact_simd.hpp, force/nase_contact_simd.hpp) and the particle passes
// of the step (integrate/verlet_passes_simd.hpp), so they agree on the set.

namespace pendular {

/// The instruction sets of the vectorised kernels, in order.
enum class DryContactSimd { none, avx2, avx512 };

/// The set the kernels use: the best the processor runs, at most what PENDULAR_SIMD allows
/// ("0": none, "avx2": AVX2 at most) and set_dry_contact_simd_limit.
[[nodiscard]] DryContactSimd dry_contact_simd() noexcept;

/// True where the vectorised kernels run.
[[nodiscard]] inline bool dry_contact_simd_available() noexcept {
  return dry_contact_simd() != DryContactSimd::none;
}

/// Caps the set the kernels use (tests compare every set with the scalar path); `none` switches
/// them off. Not thread-safe against a running pair loop.
void set_dry_contact_simd_limit(DryContactSimd limit) noexcept;

}  // namespace pendular
