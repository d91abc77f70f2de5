#pragma once
// The vectorised opening of a many-particle step (FlowSimulation::step): half kick, drift, the
// Verlet skin test and the start of the force evaluation, for eight particles per AVX-512
// instruction. Vec3 arrays are read as they lie in memory (x y z x y z ...), eight particles in
// three vectors, with each particle's scalars spread to its three components, so every
// component gets the scalar pass's operations in its order: the same bits (tested). Runs where
// the dry kernel runs its eight lanes (dry_contact_simd() == avx512, the same switch).
#include <array>
#include <cstddef>

#include "pendular/core/vec3.hpp"

namespace pendular {

/// What the opening pass reads and writes.
struct StepOpeningArrays {
  Vec3* position = nullptr;
  Vec3* velocity = nullptr;
  Vec3* angular_velocity = nullptr;
  Vec3* force = nullptr;
  Vec3* torque = nullptr;
  const double* inverse_mass = nullptr;
  const double* radius = nullptr;
  const double* mass = nullptr;
  Vec3* velocity_estimate = nullptr;  ///< v + (dt/2) F/m after the half kick
  Vec3* angular_velocity_estimate = nullptr;
  const std::array<float, 3>* position_at_build = nullptr;  ///< relative to build_origin
  Vec3 build_origin;
  double skin = 0.0;  ///< m
  Vec3 gravity;       ///< m/s^2
  double time_step = 0.0;
};

/// Particles per block of the vectorised pass.
inline constexpr std::size_t step_opening_block = 8;

/// True where open_step_block runs (AVX-512F and not switched off).
[[nodiscard]] bool step_opening_simd_available() noexcept;

/// The opening of particles [first, first + step_opening_block): returns true if one moved more
/// than half the skin since the list was built. Only call where step_opening_simd_available().
bool open_step_block(const StepOpeningArrays& a, std::size_t first) noexcept;

}  // namespace pendular
