#include "pendular/core/particle_store.hpp"

#include <algorithm>

#include "pendular/core/constants.hpp"
#include "pendular/core/permutation.hpp"

namespace pendular {

std::size_t ParticleStore::add(const ParticleInit& init) {
  const double m = sphere_volume(init.radius) * init.density;
  id.push_back(next_id_++);
  position.push_back(init.position);
  velocity.push_back(init.velocity);
  angular_velocity.push_back(init.angular_velocity);
  force.push_back({});
  torque.push_back({});
  radius.push_back(init.radius);
  mass.push_back(m);
  liquid_volume.push_back(init.liquid_volume);
  material.push_back(init.material);
  return id.size() - 1;
}

void ParticleStore::compact(const std::vector<std::uint32_t>& new_slot) {
  std::size_t kept = 0;
  const auto compact_field = [&](auto& field) {
    kept = 0;
    for (std::size_t k = 0; k < field.size(); ++k)
      if (new_slot[k] != removed_slot) field[kept++] = field[k];
    field.resize(kept);
  };
  compact_field(id);
  compact_field(position);
  compact_field(velocity);
  compact_field(angular_velocity);
  compact_field(force);
  compact_field(torque);
  compact_field(radius);
  compact_field(mass);
  compact_field(liquid_volume);
  compact_field(material);
}

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  // In place, field by field: no copy of a field, let alone of the store.
  std::vector<bool> visited;
  const auto permute_field = [&](auto& field) { permute_in_place(field, order, visited); };
  permute_field(id);
  permute_field(position);
  permute_field(velocity);
  permute_field(angular_velocity);
  permute_field(force);
  permute_field(torque);
  permute_field(radius);
  permute_field(mass);
  permute_field(liquid_volume);
  permute_field(material);
}

void ParticleStore::reserve(std::size_t count) {
  id.reserve(count);
  position.reserve(count);
  velocity.reserve(count);
  angular_velocity.reserve(count);
  force.reserve(count);
  torque.reserve(count);
  radius.reserve(count);
  mass.reserve(count);
  liquid_volume.reserve(count);
  material.reserve(count);
}

void ParticleStore::clear_forces() noexcept {
  std::fill(force.begin(), force.end(), Vec3{});
  std::fill(torque.begin(), torque.end(), Vec3{});
}

}  // namespace pendular
