#pragma once
// The liquid-bridge laws of liquid/liquid_laws.inc compiled for the scalar set: the scalar
// path's Nase, tangential-lubrication, Rabinovich and rupture laws
// (pendular::scalar_lanes::nase_viscous_force, ...), the same source as the vector kernels'.
#include <array>
#include <cstddef>

#include "pendular/core/constants.hpp"
#include "pendular/core/scalar_lanes.hpp"
#include "pendular/liquid/capillary_series.hpp"

namespace pendular::scalar_lanes {
#define PENDULAR_LANES_INLINE PENDULAR_SCALAR_LANES_INLINE
#include "pendular/liquid/liquid_laws.inc"
#undef PENDULAR_LANES_INLINE
}  // namespace pendular::scalar_lanes
