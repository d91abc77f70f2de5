#include "pendular/force/dry_contact_simd.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <cstring>

#include "pendular/contact/contact_laws.hpp"
#include "pendular/liquid/liquid_laws.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace pendular {

#if defined(__x86_64__)

namespace {

// The two instruction sets' kernels: the same stages over each set's lane operations.
#define PENDULAR_KERNEL_STAGES "pendular/force/simd/dry_contact_stages.inc"
#include "pendular/force/simd/each_instruction_set.inc"
#undef PENDULAR_KERNEL_STAGES

}  // namespace

void accumulate_dry_hertz_pairs_simd(const DryContactArrays& a, std::size_t begin,
                                     std::size_t end) noexcept {
  if (dry_contact_simd() == DryContactSimd::avx512) {
    avx512_lanes::accumulate_pairs(a, begin, end);
  } else {
    avx2_lanes::accumulate_pairs(a, begin, end);
  }
}

#else

void accumulate_dry_hertz_pairs_simd(const DryContactArrays&, std::size_t, std::size_t) noexcept {
  std::abort();  // never called: dry_contact_simd_available() is false off x86-64
}

#endif

}  // namespace pendular
