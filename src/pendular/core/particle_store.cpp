#include "pendular/core/particle_store.hpp"

#include <algorithm>

#include "pendular/core/constants.hpp"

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

namespace {
template <class T>
void permute_field(std::vector<T>& field, const std::vector<std::uint32_t>& order) {
  // One field at a time keeps the extra memory of a sort at one array, not a second store.
  std::vector<T> sorted(field.size());
  for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = field[order[k]];
  field.swap(sorted);
}
}  // namespace

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  permute_field(id, order);
  permute_field(position, order);
  permute_field(velocity, order);
  permute_field(angular_velocity, order);
  permute_field(force, order);
  permute_field(torque, order);
  permute_field(radius, order);
  permute_field(mass, order);
  permute_field(liquid_volume, order);
  permute_field(material, order);
}

void ParticleStore::clear_forces() noexcept {
  std::fill(force.begin(), force.end(), Vec3{});
  std::fill(torque.begin(), torque.end(), Vec3{});
}

}  // namespace pendular
