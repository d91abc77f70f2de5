#pragma once
// The solid-contact laws of contact/contact_laws.inc compiled for the scalar set: the scalar
// path's Hertz, Mindlin, rolling and pair-force laws (pendular::scalar_lanes::hertz_spring_force,
// ...), the same source as the vector kernels'.
#include "pendular/core/scalar_lanes.hpp"

namespace pendular::scalar_lanes {
#define PENDULAR_LANES_INLINE PENDULAR_SCALAR_LANES_INLINE
#include "pendular/contact/contact_laws.inc"
#undef PENDULAR_LANES_INLINE
}  // namespace pendular::scalar_lanes
