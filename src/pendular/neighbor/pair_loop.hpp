#pragma once
// The few-body pair loop (all pairs, history in a map): a template over the pair model and the
// contact law, so every force law is inlined and nothing is dispatched per pair. Forces are
// accumulated into the particle store. `velocity` is the integrator's estimate of the velocities at
// the time of the positions.
#include <vector>

#include "pendular/contact/contact_law.hpp"
#include "pendular/contact/material.hpp"
#include "pendular/contact/pair_response.hpp"
#include "pendular/core/pair_state_store.hpp"
#include "pendular/core/particle_store.hpp"
#include "pendular/force/pair_kernel.hpp"
#include "pendular/liquid/pair_liquid.hpp"
#include "pendular/neighbor/all_pairs.hpp"

namespace pendular {

template <class Model, ContactLaw Law>
void accumulate_pair_forces(const Model& model, const Law& law, ParticleStore& p,
                            const std::vector<Vec3>& velocity,
                            const std::vector<Vec3>& angular_velocity,
                            const std::vector<CandidatePair>& pairs, PairStateStore& states,
                            const MaterialPairTable& materials, double dt, PairLog* log) {
  for (const CandidatePair& c : pairs) {
    const std::size_t i = c.i;
    const std::size_t j = c.j;
    const PairGeometry g = make_pair_geometry(p.position[i], p.position[j], velocity[i],
                                              velocity[j], angular_velocity[i], angular_velocity[j],
                                              p.radius[i], p.radius[j], p.mass[i], p.mass[j]);
    // Transfers apply to the films at once, pair after pair: a forming bridge takes its share
    // (f <= 1 of the film, or the easo cap, below half of it) of what the particle holds now,
    // so a particle never gives more than it has and needs no shortage rule (list_pair_loop.hpp).
    PairLiquid liquid{p.liquid_volume[i], p.liquid_volume[j]};
    const bool has_history = states.find(p.id[i], p.id[j]) != nullptr;
    if (!has_history && g.gap >= model.interaction_range(g, liquid)) continue;

    PairState& state = states.at(p.id[i], p.id[j]);
    state.active = true;
    Vec3 rolling_torque;
    const PairResponse r =
        evaluate_pair(model, law, g, materials.of(p.material[i], p.material[j]), state, liquid,
                      angular_velocity[i] - angular_velocity[j], dt, rolling_torque);
    const PairForces f = pair_forces(g, r, rolling_torque);
    p.force[i] += f.on_i;
    p.force[j] -= f.on_i;
    p.torque[i] += f.torque_i;
    p.torque[j] += f.torque_j;
    if (r.impulse != 0.0) {
      // An instantaneous rebound inside the step: change the velocities, and move the particles
      // as if they had had the new velocities since the impulse.
      const Vec3 dv_i = g.normal * (-r.impulse * p.inverse_mass(i));
      const Vec3 dv_j = g.normal * (r.impulse * p.inverse_mass(j));
      p.velocity[i] += dv_i;
      p.velocity[j] += dv_j;
      p.position[i] += dv_i * r.impulse_lead_time;
      p.position[j] += dv_j * r.impulse_lead_time;
    }
    if (log != nullptr) log->push_back({i, j, g, r});
    if (r.finished) states.erase(p.id[i], p.id[j]);
  }
}

}  // namespace pendular
