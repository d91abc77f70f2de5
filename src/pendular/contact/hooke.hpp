#pragma once
// Linear spring-dashpot (LIGGGHTS `model hooke`): the stiffness is that of a Hertz contact at a
// characteristic impact speed, the dashpot gives the restitution exactly for a linear oscillator.
#include <cmath>
#include <string_view>

#include "pendular/contact/material.hpp"
#include "pendular/contact/pair_geometry.hpp"

namespace pendular {

struct HookeContact {
  static constexpr std::string_view name = "hooke";
  static constexpr std::string_view summary =
      "linear spring-dashpot; k_n from Hertz at contact.characteristic_velocity, damping from "
      "the restitution";

  double characteristic_velocity = 1.0;  ///< m/s

  /// k_n = 16/15 sqrt(r_eff) E* (15 m_eff v_c^2 / (16 sqrt(r_eff) E*))^(1/5).
  [[nodiscard]] double stiffness(const PairGeometry& g, const PairMaterial& m) const noexcept {
    const double a = std::sqrt(g.effective_radius) * m.effective_modulus;
    return 16.0 / 15.0 * a *
           std::pow(15.0 * g.effective_mass * characteristic_velocity * characteristic_velocity /
                        (16.0 * a),
                    0.2);
  }

  /// Normal force on the pair (N, repulsive positive) while the solids overlap (g.gap < 0).
  [[nodiscard]] double normal_force(const PairGeometry& g, const PairMaterial& m) const noexcept {
    return normal_force_parts(g, m).total();
  }

  [[nodiscard]] NormalForceParts normal_force_parts(const PairGeometry& g,
                                                    const PairMaterial& m) const noexcept {
    const double kn = stiffness(g, m);
    const double damping_gn = -2.0 * m.damping_beta * std::sqrt(kn * g.effective_mass);
    return {kn * -g.gap, damping_gn * g.approach_speed};
  }
};

}  // namespace pendular
