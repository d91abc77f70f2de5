#pragma once
// Hertz normal contact with restitution-based damping, exactly as LIGGGHTS `model hertz`
// (PHYSICS.md §2): F_n = k_n delta + gamma_n u, not clamped at the end of contact.
#include <cmath>
#include <string_view>

#include "pendular/contact/material.hpp"
#include "pendular/contact/pair_geometry.hpp"

namespace pendular {

struct HertzContact {
  static constexpr std::string_view name = "hertz";
  static constexpr std::string_view summary =
      "Hertz spring k_n = 4/3 E* sqrt(r_eff delta) with damping from the restitution (LIGGGHTS)";

  /// Normal force on the pair (N, repulsive positive) at overlap `overlap` > 0.
  [[nodiscard]] double normal_force(const PairGeometry& g, const PairMaterial& m,
                                    double overlap) const noexcept {
    return normal_force_parts(g, m, overlap).total();
  }

  /// The same, split into the spring and the damping part (one evaluation for models that
  /// need the elastic part too).
  [[nodiscard]] NormalForceParts normal_force_parts(const PairGeometry& g, const PairMaterial& m,
                                                    double overlap) const noexcept {
    const double root = std::sqrt(g.effective_radius * overlap);
    const double stiffness_sn = 2.0 * m.effective_modulus * root;
    const double spring_kn = 4.0 / 3.0 * m.effective_modulus * root;
    // sqrt(5/6): the Hertz spring's effective stiffness relative to S_n (Tsuji et al. 1992).
    const double damping_gn =
        -2.0 * std::sqrt(5.0 / 6.0) * m.damping_beta * std::sqrt(stiffness_sn * g.effective_mass);
    return {spring_kn * overlap, damping_gn * g.approach_speed};
  }
};

}  // namespace pendular
