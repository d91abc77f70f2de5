#pragma once
// The many-particle pair loop's vectorised path for the wet models easo and washino, and any
// composition of their parts with tangential lubrication or none (nase_kernel_takes), with the
// Hertz law, Mindlin friction and rolling resistance: the dry kernel's filter and geometry
// (dry_contact_simd.hpp), then the bridges' viscous, capillary and tangential viscous forces in
// eight (AVX-512) or four (AVX2) lanes. A pair whose bridge forms or ruptures in the step leaves
// the lanes for the scalar loop's own code, at its place in pair order; libm's transcendental
// functions are called lane by lane. The forces, torques, film changes and pair states therefore
// equal the scalar loop's bit for bit (tested), as the dry kernel's. It runs where the dry kernel
// does (dry_contact_simd(): the processor, PENDULAR_SIMD, set_dry_contact_simd_limit).
#include <cstddef>

#include "pendular/force/dry_contact_simd.hpp"
#include "pendular/liquid/dry_model.hpp"
#include "pendular/liquid/liquid_properties.hpp"
#include "pendular/liquid/nase_models.hpp"

namespace pendular {

struct LiquidEvents;  // list_pair_evaluation.hpp

/// What the wet kernel reads and writes beyond the dry kernel's arrays.
struct WetContactArrays {
  DryContactArrays contact;
  const double* film = nullptr;     ///< the films (m^3) at the start of the evaluation
  double* liquid_change = nullptr;  ///< the thread's film-change buffer
  LiquidEvents* events = nullptr;   ///< the thread's, for the evaluation
};

/// What the kernel reads of a model's parts, as the parts hold it.
struct NaseKernelParameters {
  LiquidProperties liquid;
  double min_separation_ratio = 1.01;  ///< S_min (lubrication)
  double inverse_min_separation_ratio = 1.0 / 1.01;
  double max_separation_ratio = 1.1;    ///< S_max (the bridge's rupture)
  double bridge_volume_fraction = 0.0;  ///< washino: f
  double floor_tangential_shape = 0.0;  ///< tangential lubrication's shape at the floor
  double cos_contact_angle = 1.0;
  double sin_contact_angle = 0.0;
  bool forms_on_approach = false;  ///< the bridge forms within the rupture distance (washino)
  bool capillary = true;
  bool rabinovich = false;  ///< the capillary law is Rabinovich's
  bool tangential = true;   ///< tangential lubrication, else none
};

/// Whether the kernel computes the pairs of `model`: Nase lubrication, contact rebound, the easo
/// or washino bridge, any capillary law, tangential lubrication or none (the presets' parts).
[[nodiscard]] bool nase_kernel_takes(const CustomModel& model) noexcept;

/// The forces of list pairs [begin, end) under `model`, as the scalar loop computes them. Only
/// call where dry_contact_simd_available() (and, for a CustomModel, nase_kernel_takes()).
void accumulate_nase_hertz_pairs_simd(const EasoModel& model, const WetContactArrays& a,
                                      std::size_t begin, std::size_t end) noexcept;
void accumulate_nase_hertz_pairs_simd(const WashinoModel& model, const WetContactArrays& a,
                                      std::size_t begin, std::size_t end) noexcept;
void accumulate_nase_hertz_pairs_simd(const CustomModel& model, const WetContactArrays& a,
                                      std::size_t begin, std::size_t end) noexcept;

}  // namespace pendular
