#include "pendular/force/nase_contact_simd.hpp"

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <type_traits>

#include "pendular/contact/contact_laws.hpp"
#include "pendular/contact/hertz.hpp"
#include "pendular/force/list_pair_evaluation.hpp"
#include "pendular/liquid/liquid_laws.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace pendular {

#if defined(__x86_64__)

namespace {

// The two instruction sets' kernels: the same stages over each set's lane operations.
#define PENDULAR_KERNEL_STAGES "pendular/force/simd/nase_contact_stages.inc"
#include "pendular/force/simd/each_instruction_set.inc"
#undef PENDULAR_KERNEL_STAGES

template <class Model>
void accumulate(const Model& model, const WetContactArrays& a, std::size_t begin,
                std::size_t end) noexcept {
  if (dry_contact_simd() == DryContactSimd::avx512) {
    avx512_lanes::accumulate_nase_pairs(model, a, begin, end);
  } else {
    avx2_lanes::accumulate_nase_pairs(model, a, begin, end);
  }
}

}  // namespace

void accumulate_nase_hertz_pairs_simd(const EasoModel& model, const WetContactArrays& a,
                                      std::size_t begin, std::size_t end) noexcept {
  accumulate(model, a, begin, end);
}
void accumulate_nase_hertz_pairs_simd(const WashinoModel& model, const WetContactArrays& a,
                                      std::size_t begin, std::size_t end) noexcept {
  accumulate(model, a, begin, end);
}

#else

// Never called: dry_contact_simd_available() is false off x86-64.
void accumulate_nase_hertz_pairs_simd(const EasoModel&, const WetContactArrays&, std::size_t,
                                      std::size_t) noexcept {
  std::abort();
}
void accumulate_nase_hertz_pairs_simd(const WashinoModel&, const WetContactArrays&, std::size_t,
                                      std::size_t) noexcept {
  std::abort();
}

#endif

}  // namespace pendular
