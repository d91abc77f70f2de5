#include "pendular/force/nase_contact_simd.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <type_traits>

#include "pendular/contact/hertz.hpp"
#include "pendular/force/list_pair_evaluation.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace pendular {

#if defined(__x86_64__)

namespace {

// The two instruction sets' kernels, as in dry_contact_simd.cpp: the same stages over each
// set's lane operations, each function with vector code carrying its set's target attribute.
namespace avx2_lanes {
#define PENDULAR_LANES_INLINE __attribute__((target("avx2"), always_inline)) inline
#define PENDULAR_LANES_TARGET __attribute__((target("avx2")))
#include "pendular/force/simd/lane_ops_avx2.inc"
// The stages after the operations they use:
#include "pendular/force/simd/pair_stages.inc"
// The kernel after the stages it shares:
#include "pendular/force/simd/nase_contact_stages.inc"
#undef PENDULAR_LANES_INLINE
#undef PENDULAR_LANES_TARGET
}  // namespace avx2_lanes

// GCC 12's AVX-512 intrinsics start from _mm512_undefined_pd() (see dry_contact_simd.cpp).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
namespace avx512_lanes {
#define PENDULAR_LANES_INLINE __attribute__((target("avx512f"), always_inline)) inline
#define PENDULAR_LANES_TARGET __attribute__((target("avx512f")))
#include "pendular/force/simd/lane_ops_avx512.inc"
// The stages after the operations they use:
#include "pendular/force/simd/pair_stages.inc"
// The kernel after the stages it shares:
#include "pendular/force/simd/nase_contact_stages.inc"
#undef PENDULAR_LANES_INLINE
#undef PENDULAR_LANES_TARGET
}  // namespace avx512_lanes
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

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
