#pragma once
// Particles as a structure of arrays: one contiguous array per field, indexed by the particle's
// current slot. The stable `id` is separate from the slot so that re-sorting (neighbour lists) and
// later migration between ranks keep pair history, which is keyed by ids.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pendular/core/vec3.hpp"

namespace pendular {

using ParticleId = std::uint64_t;
using MaterialIndex = std::uint32_t;

/// What a caller specifies to create one particle; derived fields (mass) are computed on insertion.
struct ParticleInit {
  Vec3 position;
  Vec3 velocity;
  Vec3 angular_velocity;
  double radius = 0.0;         ///< m
  MaterialIndex material = 0;  ///< index into the material table (density lives there)
  double density = 0.0;        ///< kg/m^3, copied from the material for the mass
  double liquid_volume = 0.0;  ///< m^3 of liquid held as a surface film
};

class ParticleStore {
 public:
  /// Adds a particle and returns its slot. Ids are assigned in insertion order and never reused.
  std::size_t add(const ParticleInit& init);

  [[nodiscard]] std::size_t size() const noexcept { return id.size(); }
  /// Room for `count` particles in every field (no regrowth while adding them).
  void reserve(std::size_t count);
  [[nodiscard]] bool empty() const noexcept { return id.empty(); }

  /// Zeroes the force and torque accumulators before a force evaluation.
  void clear_forces() noexcept;

  /// Reorders every field so that new slot k holds old slot order[k] (spatial sorting); ids, and
  /// so pair history, are unchanged.
  void permute(const std::vector<std::uint32_t>& order);

  /// Removes the particles whose `new_slot` is `removed_slot` and moves every other particle k
  /// to slot new_slot[k] (increasing with k: the order is kept); ids stay as they were.
  void compact(const std::vector<std::uint32_t>& new_slot);
  static constexpr std::uint32_t removed_slot = 0xFFFFFFFFU;

  /// 1/I of a solid sphere, I = 2/5 m r^2 (1/(kg m^2)); derived, not stored: 8 bytes less per
  /// particle, one division per use.
  [[nodiscard]] double inverse_inertia(std::size_t k) const noexcept {
    return 2.5 * inverse_mass(k) / (radius[k] * radius[k]);
  }
  /// 1/m (1/kg); derived, not stored: 8 bytes less per particle, and 1.0 / m gives the bits a
  /// stored reciprocal had.
  [[nodiscard]] double inverse_mass(std::size_t k) const noexcept { return 1.0 / mass[k]; }

  /// The id the next added particle gets (checkpoints restore it).
  [[nodiscard]] ParticleId next_id() const noexcept { return next_id_; }
  void set_next_id(ParticleId next) noexcept { next_id_ = next; }

  std::vector<ParticleId> id;
  std::vector<Vec3> position;          ///< m
  std::vector<Vec3> velocity;          ///< m/s
  std::vector<Vec3> angular_velocity;  ///< rad/s
  std::vector<Vec3> force;             ///< N, accumulated by the pair loop
  std::vector<Vec3> torque;            ///< N m
  std::vector<double> radius;          ///< m
  std::vector<double> mass;            ///< kg
  std::vector<double> liquid_volume;   ///< m^3 in the particle's film
  std::vector<MaterialIndex> material;

 private:
  ParticleId next_id_ = 0;
};

}  // namespace pendular
