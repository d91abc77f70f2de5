#pragma once
// Velocity-Verlet in kick-drift-kick form. Velocity-dependent forces (damping, lubrication) need
// v(t + dt) at the new positions, which the scheme only has after the force evaluation. LIGGGHTS
// uses the half-step velocity, an O(dt) lag (4e-4 in e for a linear dashpot at 800 steps per
// contact); pendular predicts v(t + dt) = v(t + dt/2) + (dt/2) F(t)/m, second order.
#include <cstddef>
#include <vector>

#include "pendular/core/particle_store.hpp"

namespace pendular {

/// v += (dt/2) F/m and omega += (dt/2) T/I for every particle.
inline void half_kick(ParticleStore& p, double dt) noexcept {
  const double h = 0.5 * dt;
  for (std::size_t k = 0; k < p.size(); ++k) {
    p.velocity[k] += p.force[k] * (h * p.inverse_mass(k));
    p.angular_velocity[k] += p.torque[k] * (h * p.inverse_inertia(k));
  }
}

/// x += dt v for every particle.
inline void drift(ParticleStore& p, double dt) noexcept {
  for (std::size_t k = 0; k < p.size(); ++k) p.position[k] += p.velocity[k] * dt;
}

/// Predicted full-step velocities v + (dt/2) F/m and omega + (dt/2) T/I, with F and T still
/// holding the previous step's force and torque.
inline void predict_velocity(const ParticleStore& p, double dt, std::vector<Vec3>& velocity,
                             std::vector<Vec3>& angular_velocity) {
  velocity.resize(p.size());
  angular_velocity.resize(p.size());
  const double h = 0.5 * dt;
  for (std::size_t k = 0; k < p.size(); ++k) {
    velocity[k] = p.velocity[k] + p.force[k] * (h * p.inverse_mass(k));
    angular_velocity[k] = p.angular_velocity[k] + p.torque[k] * (h * p.inverse_inertia(k));
  }
}

}  // namespace pendular
