#pragma once
// Hertz normal contact with restitution-based damping, exactly as LIGGGHTS `model hertz`
// (docs/physics.md §2): F_n = k_n delta + gamma_n u, not clamped at the end of contact.
#include <cmath>
#include <string_view>

#include "pendular/contact/contact_laws.hpp"
#include "pendular/contact/material.hpp"
#include "pendular/contact/pair_geometry.hpp"

namespace pendular {

struct HertzContact {
  static constexpr std::string_view name = "hertz";
  static constexpr std::string_view summary =
      "Hertz spring k_n = 4/3 E* sqrt(r_eff delta) with damping from the restitution (LIGGGHTS)";

  /// Normal force on the pair (N, repulsive positive) while the solids overlap (g.gap < 0).
  [[nodiscard]] double normal_force(const PairGeometry& g, const PairMaterial& m) const noexcept {
    return normal_force_parts(g, m).total();
  }

  /// The same, split into the spring and the damping part (one evaluation for models that
  /// need the elastic part too). k_n = 2/3 S_n, S_n = 2 E* sqrt(r_eff delta); the damping
  /// -2 sqrt(5/6) beta sqrt(S_n m_eff) u comes from the geometry's shared roots.
  [[nodiscard]] NormalForceParts normal_force_parts(const PairGeometry& g,
                                                    const PairMaterial& m) const noexcept {
    return {
        scalar_lanes::hertz_spring_force(4.0 / 3.0 * m.effective_modulus, g.contact_root, -g.gap),
        scalar_lanes::hertz_damping_force(m.hertz_damping_scale, g.contact_root_mass,
                                          g.approach_speed)};
  }
};

}  // namespace pendular
