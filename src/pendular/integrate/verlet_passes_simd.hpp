#pragma once
// The vectorised particle passes of a many-particle step (FlowSimulation::step), eight particles
// per AVX-512 instruction: the opening (half kick, drift, the Verlet skin test and the start of
// the force evaluation) and the closing half kick. Vec3 arrays are read as they lie in memory (x y
// z x y z ...), eight particles in three vectors, with each particle's scalars spread to its three
// components, so every component gets the scalar pass's operations in its order: the same bits
// (tested). Runs where the dry kernel runs its eight lanes (dry_contact_simd() == avx512, the same
// switch).
#include <array>
#include <cstddef>

#include "pendular/core/vec3.hpp"

namespace pendular {

/// What the passes read and write.
struct VerletPassArrays {
  Vec3* position = nullptr;
  Vec3* velocity = nullptr;
  Vec3* angular_velocity = nullptr;
  Vec3* force = nullptr;
  Vec3* torque = nullptr;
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

/// Particles per block of the vectorised passes.
inline constexpr std::size_t verlet_pass_block = 8;

/// True where the vectorised passes run (AVX-512F and not switched off).
[[nodiscard]] bool verlet_passes_simd_available() noexcept;

/// The opening of particles [first, first + verlet_pass_block): returns true if one moved more
/// than half the skin since the list was built. Only call where verlet_passes_simd_available().
bool open_step_block(const VerletPassArrays& a, std::size_t first) noexcept;

/// The closing half kick v += (dt/2) F/m, omega += (dt/2) T/I of particles
/// [first, first + verlet_pass_block). Only call where verlet_passes_simd_available().
void close_step_block(const VerletPassArrays& a, std::size_t first) noexcept;

}  // namespace pendular
