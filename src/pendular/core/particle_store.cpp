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
  inverse_mass.push_back(1.0 / m);
  inverse_inertia.push_back(1.0 / (0.4 * m * init.radius * init.radius));
  liquid_volume.push_back(init.liquid_volume);
  material.push_back(init.material);
  return id.size() - 1;
}

void ParticleStore::clear_forces() noexcept {
  std::fill(force.begin(), force.end(), Vec3{});
  std::fill(torque.begin(), torque.end(), Vec3{});
}

}  // namespace pendular
