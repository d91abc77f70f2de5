#include "pendular/force/nase_contact_simd.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <type_traits>
#include <variant>

#include "pendular/contact/contact_laws.hpp"
#include "pendular/contact/hertz.hpp"
#include "pendular/force/list_pair_evaluation.hpp"
#include "pendular/liquid/liquid_laws.hpp"
#include "pendular/liquid/parts/registry.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace pendular {

namespace {

template <class Model>
NaseKernelParameters kernel_parameters(const Model& model) noexcept {
  NaseKernelParameters p;
  const auto& lubrication = part_held<NaseLubrication>(model.lubrication);
  p.liquid = model.liquid;
  p.min_separation_ratio = lubrication.min_separation_ratio;
  p.inverse_min_separation_ratio = lubrication.inverse_min_separation_ratio();
  with_part(model.bridge, [&p](const auto& bridge) {
    if constexpr (requires { bridge.rupture; }) {
      p.max_separation_ratio = bridge.rupture.max_separation_ratio;
    }
    if constexpr (requires { bridge.bridge_volume_fraction; }) {
      p.bridge_volume_fraction = bridge.bridge_volume_fraction;
    }
    p.forms_on_approach = !bridge.forms_at_contact();
  });
  p.tangential = slot_holds<TangentialLubrication>(model.tangential);
  if (p.tangential) {
    p.floor_tangential_shape = part_held<TangentialLubrication>(model.tangential).floor_shape();
  }
  // The capillary parts' own expressions.
  p.cos_contact_angle = std::cos(model.liquid.contact_angle);
  p.sin_contact_angle = std::sin(model.liquid.contact_angle);
  p.capillary = !slot_holds<NoCapillary>(model.capillary);
  p.rabinovich = slot_holds<RabinovichCapillary>(model.capillary);
  return p;
}

}  // namespace

bool nase_kernel_takes(const CustomModel& model) noexcept {
  return slot_holds<NaseLubrication>(model.lubrication) &&
         slot_holds<ContactRebound>(model.rebound) &&
         (slot_holds<EasoBridge>(model.bridge) || slot_holds<WashinoBridge>(model.bridge));
}

#if defined(__x86_64__)

namespace {

// The two instruction sets' kernels: the same stages over each set's lane operations.
#define PENDULAR_KERNEL_STAGES "pendular/force/simd/nase_contact_stages.inc"
#include "pendular/force/simd/each_instruction_set.inc"
#undef PENDULAR_KERNEL_STAGES

template <class Model>
void accumulate(const Model& model, const WetContactArrays& a, std::size_t begin,
                std::size_t end) noexcept {
  const NaseKernelParameters parameters = kernel_parameters(model);
  if (dry_contact_simd() == DryContactSimd::avx512) {
    avx512_lanes::accumulate_nase_pairs(model, parameters, a, begin, end);
  } else {
    avx2_lanes::accumulate_nase_pairs(model, parameters, a, begin, end);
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
void accumulate_nase_hertz_pairs_simd(const CustomModel& model, const WetContactArrays& a,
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
void accumulate_nase_hertz_pairs_simd(const CustomModel&, const WetContactArrays&, std::size_t,
                                      std::size_t) noexcept {
  std::abort();
}

#endif

}  // namespace pendular
