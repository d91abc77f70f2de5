#pragma once
// Velocity-Verlet in kick-drift-kick form. Velocity-dependent forces (damping, lubrication) need
// v(t + dt) at the new positions, which the scheme only has after the force evaluation. LIGGGHTS
// uses the half-step velocity, an O(dt) lag (4e-4 in e for a linear dashpot at 800 steps per
// contact); pendular predicts v(t + dt) = v(t + dt/2) + (dt/2) F(t)/m, second order.
#include <cstddef>
#include <vector>

#include "pendular/core/particle_store.hpp"

namespace pendular {

/// v += (dt/2) F/m for every particle.
inline void half_kick(ParticleStore& p, double dt) noexcept {
  const double h = 0.5 * dt;
  for (std::size_t k = 0; k < p.size(); ++k) p.velocity[k] += p.force[k] * (h * p.inverse_mass[k]);
}

/// x += dt v for every particle.
inline void drift(ParticleStore& p, double dt) noexcept {
  for (std::size_t k = 0; k < p.size(); ++k) p.position[k] += p.velocity[k] * dt;
}

/// Predicted full-step velocity v + (dt/2) F/m, with F still holding the previous step's force.
inline void predict_velocity(const ParticleStore& p, double dt, std::vector<Vec3>& out) {
  out.resize(p.size());
  const double h = 0.5 * dt;
  for (std::size_t k = 0; k < p.size(); ++k)
    out[k] = p.velocity[k] + p.force[k] * (h * p.inverse_mass[k]);
}

}  // namespace pendular
