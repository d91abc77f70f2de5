// A contact kernel's stages compiled once per instruction set: the includer defines
// PENDULAR_KERNEL_STAGES as the kernel's stage file (a quoted include path) and includes this file
// inside an anonymous namespace. Each set gets a namespace of its own (avx2_lanes, avx512_lanes)
// holding its lane operations, the laws written once over lanes for every set and the scalar path
// (contact/contact_laws.inc, liquid/liquid_laws.inc), the shared stages (pair_stages.inc) and the
// kernel's stages, with every function of vector code carrying the set's target attribute
// (PENDULAR_LANES_INLINE, PENDULAR_LANES_TARGET). Neither set allows "fma": a fused product would
// round differently from the scalar path.

namespace avx2_lanes {
#define PENDULAR_LANES_INLINE __attribute__((target("avx2"), always_inline)) inline
#define PENDULAR_LANES_TARGET __attribute__((target("avx2")))
#include "pendular/force/simd/lane_ops_avx2.inc"
// Each file after the ones it uses: the vector sets' V3, the laws, the shared stages.
// clang-format off
#include "pendular/force/simd/lane_vectors.inc"
#include "pendular/contact/contact_laws.inc"
#include "pendular/liquid/liquid_laws.inc"
#include "pendular/force/simd/pair_stages.inc"
// clang-format on
// The kernel after the stages it shares:
#include PENDULAR_KERNEL_STAGES
#undef PENDULAR_LANES_INLINE
#undef PENDULAR_LANES_TARGET
}  // namespace avx2_lanes

// GCC 12's AVX-512 intrinsics start from _mm512_undefined_pd(), which -Wmaybe-uninitialized
// takes for an uninitialised read (a false positive in the compiler's own header).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
namespace avx512_lanes {
#define PENDULAR_LANES_INLINE __attribute__((target("avx512f"), always_inline)) inline
#define PENDULAR_LANES_TARGET __attribute__((target("avx512f")))
#include "pendular/force/simd/lane_ops_avx512.inc"
// Each file after the ones it uses: the vector sets' V3, the laws, the shared stages.
// clang-format off
#include "pendular/force/simd/lane_vectors.inc"
#include "pendular/contact/contact_laws.inc"
#include "pendular/liquid/liquid_laws.inc"
#include "pendular/force/simd/pair_stages.inc"
// clang-format on
// The kernel after the stages it shares:
#include PENDULAR_KERNEL_STAGES
#undef PENDULAR_LANES_INLINE
#undef PENDULAR_LANES_TARGET
}  // namespace avx512_lanes
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
