#pragma once
// Solid friction of a contact (the tangential and rolling slots of docs/physics.md §2 for
// many-particle work), as LIGGGHTS `tangential history` and `rolling_friction cdt`:
//  - Mindlin: a tangential spring k_t = 8 G* sqrt(r_eff delta) on the accumulated sliding
//    displacement (kept in the contact plane), damped with the normal law's restitution, capped by
//    Coulomb mu |F_n| (the displacement is then shortened so the spring holds exactly the Coulomb
//    force);
//  - rolling resistance: a constant torque mu_r |F_n| r_eff against the relative spin.
// The laws themselves are contact/contact_laws.inc, shared with the vector kernels.
#include <cmath>

#include "pendular/contact/contact_laws.hpp"
#include "pendular/contact/material.hpp"
#include "pendular/contact/pair_geometry.hpp"

namespace pendular {

/// Tangential force on particle i (j gets the opposite) of a solid contact (g.gap < 0, contact
/// roots set) with normal force `normal_force`; updates the stored displacement `spring`.
[[gnu::always_inline]] inline Vec3 mindlin_tangential_force(const PairGeometry& g,
                                                            const PairMaterial& m,
                                                            double normal_force, Vec3& spring,
                                                            double dt) noexcept {
  const scalar_lanes::MindlinLanes out = scalar_lanes::mindlin_force(
      spring, g.normal, g.tangential_velocity, dt, 8.0 * m.effective_shear_modulus, g.contact_root,
      m.friction, normal_force, m.mindlin_damping_scale, g.contact_root_mass);
  spring = out.spring;
  return out.force;
}

/// Rolling-resistance torque on particle i (j gets the opposite) for relative spin w_i - w_j.
inline Vec3 rolling_resistance_torque(const Vec3& relative_spin, const PairMaterial& m,
                                      double effective_radius, double normal_force) noexcept {
  return scalar_lanes::rolling_resistance(relative_spin, m.rolling_friction, normal_force,
                                          effective_radius);
}

}  // namespace pendular
