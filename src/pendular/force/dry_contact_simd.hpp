#pragma once
// The many-particle pair loop's vectorised path for the commonest flow: dry spheres with the
// Hertz law, Mindlin friction and rolling resistance. Eight pairs go through every AVX-512
// instruction, or four through every AVX2 one. Each operation is the scalar path's, in its order
// and without fused multiply-adds, and IEEE square roots and divisions round the same in every
// lane, so the forces, torques and pair states equal the scalar loop's bit for bit (tested).
// Restarts, thread-count reproducibility and checkpoints therefore do not depend on the processor.
// Chosen at run time by the one switch of the vectorised passes (core/instruction_set.hpp:
// dry_contact_simd(), PENDULAR_SIMD, set_dry_contact_simd_limit).
#include <cstddef>
#include <cstdint>

#include "pendular/contact/material.hpp"
#include "pendular/core/instruction_set.hpp"
#include "pendular/core/pair_list_layout.hpp"
#include "pendular/core/pair_state_store.hpp"
#include "pendular/core/vec3.hpp"

namespace pendular {

/// What the dry kernel reads and writes: the particle store's arrays, the Verlet list's and the
/// thread's force and torque buffers.
struct DryContactArrays {
  const Vec3* position = nullptr;
  const Vec3* velocity = nullptr;  ///< the loop's velocity estimate
  const Vec3* angular_velocity = nullptr;
  const double* radius = nullptr;
  const double* mass = nullptr;
  const MaterialIndex* material = nullptr;
  /// The list's pairs: slot i's are [first_pair[i], first_pair[i + 1]), i < particle_count.
  const std::uint32_t* first_pair = nullptr;
  std::size_t particle_count = 0;
  /// Each pair's higher slot and image shift (VerletList::Snapshot::pair_code).
  const std::uint32_t* pair_code = nullptr;
  const Vec3* shifts = nullptr;  ///< periodic image shifts, indexed by the pair codes' top bits
  PairStateValues* state_values = nullptr;  ///< the list's histories (VerletList::state_values)
  std::uint8_t* state_flags = nullptr;      ///< and their pair_flag bits
  const PairMaterial* materials = nullptr;  ///< material_count^2 entries, row a, column b
  std::size_t material_count = 0;
  double time_step = 0.0;
  double reach = 0.0;  ///< gap beyond which a pair without history is skipped
  /// The thread's accumulators: force[q - first_slot] and torque[q - first_slot] for slot q
  /// (a thread's buffer covers only the slots that another thread may add to as well).
  Vec3* force = nullptr;
  Vec3* torque = nullptr;
  std::size_t first_slot = 0;
};

/// The dry Hertz-Mindlin forces of list pairs [begin, end), as the scalar loop computes them.
/// Only call where dry_contact_simd_available().
void accumulate_dry_hertz_pairs_simd(const DryContactArrays& a, std::size_t begin,
                                     std::size_t end) noexcept;

}  // namespace pendular
