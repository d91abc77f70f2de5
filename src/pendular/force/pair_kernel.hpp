#pragma once
// What happens to one pair in one force evaluation, shared by the few-body loop (all pairs,
// history in a map) and the many-particle loop (Verlet list, history beside each candidate):
// the pair model's response, the solid friction added to it, and the forces and torques on the
// two particles that follow.
#include "pendular/contact/contact_law.hpp"
#include "pendular/contact/contact_laws.hpp"
#include "pendular/contact/friction.hpp"
#include "pendular/contact/material.hpp"
#include "pendular/contact/pair_response.hpp"
#include "pendular/core/pair_state_store.hpp"
#include "pendular/liquid/pair_liquid.hpp"

namespace pendular {

/// The model's response plus Mindlin friction and rolling resistance while the solids overlap.
template <class Model, ContactLaw Law>
[[nodiscard, gnu::always_inline]] inline PairResponse evaluate_pair(
    const Model& model, const Law& law, const PairGeometry& g, const PairMaterial& m,
    PairState& state, PairLiquid& liquid, const Vec3& relative_spin, double dt,
    Vec3& rolling_torque) noexcept {
  PairResponse r = model.evaluate(law, g, m, state, liquid, dt);
  rolling_torque = {};
  if (g.gap < 0.0) {
    if (m.friction > 0.0) {
      r.tangential += mindlin_tangential_force(g, m, r.contact, state.tangential_spring, dt);
    }
    if (m.rolling_friction > 0.0) {
      rolling_torque = rolling_resistance_torque(relative_spin, m, g.effective_radius, r.contact);
    }
  } else {
    state.tangential_spring = {};
  }
  return r;
}

/// Force on i (j gets the opposite) and the torques on both (contact/contact_laws.inc).
using PairForces = scalar_lanes::PairForces;

inline PairForces pair_forces(const PairGeometry& g, const PairResponse& r,
                              const Vec3& rolling_torque) noexcept {
  return scalar_lanes::pair_forces_of(g.normal, r.normal_total(), r.tangential, rolling_torque,
                                      g.lever_arm_i, g.lever_arm_j);
}

}  // namespace pendular
