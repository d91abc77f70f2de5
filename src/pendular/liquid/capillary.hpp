#pragma once
// Capillary bridge forces and the rupture distance (PHYSICS.md §3.1, §3.2). Forces are returned
// repulsive-positive, so attraction is negative.
#include <algorithm>
#include <cmath>

#include "pendular/core/constants.hpp"

namespace pendular {

/// Lian et al.: d_rup = (1 + theta/2) V_b^(1/3).
inline double lian_rupture_distance(double bridge_volume, double contact_angle) noexcept {
  return (1.0 + 0.5 * contact_angle) * std::cbrt(bridge_volume);
}

/// Soulie et al. (LIGGGHTS easo): -pi gamma sqrt(r_i r_j) [exp(A h/R2 + B) + C], h := 0 in overlap.
inline double soulie_capillary_force(double gap, double r_i, double r_j, double bridge_volume,
                                     double surface_tension, double contact_angle) noexcept {
  const double r2 = std::max(r_i, r_j);
  const double v_star = bridge_volume / (r2 * r2 * r2);
  const double log_v = std::log(v_star);
  const double a = -1.1 * std::exp(-0.53 * log_v);  // v*^-0.53, sharing the logarithm
  const double b = (-0.148 * log_v - 0.96) * contact_angle * contact_angle - 0.0082 * log_v + 0.48;
  const double c = 0.0018 * log_v + 0.078;
  const double h = std::max(gap, 0.0);
  return -pi * surface_tension * std::sqrt(r_i * r_j) * (std::exp(a * h / r2 + b) + c);
}

/// Rabinovich et al. (LIGGGHTS washino). Solids apart: -2 pi r_eff gamma [cos theta / (1 +
/// h/(2 d_sp)) + sin alpha sin(alpha + theta)]; in overlap -2 pi r_eff gamma cos theta
/// [1 - h sqrt(pi r_eff / (2 V_b))] with h < 0.
inline double rabinovich_capillary_force(double gap, double effective_radius, double bridge_volume,
                                         double surface_tension, double contact_angle) noexcept {
  const double scale = -2.0 * pi * effective_radius * surface_tension;
  if (gap <= 0.0) {
    return scale * std::cos(contact_angle) *
           (1.0 - gap * std::sqrt(pi * effective_radius / (2.0 * bridge_volume)));
  }
  const double root =
      -1.0 + std::sqrt(1.0 + 2.0 * bridge_volume / (pi * effective_radius * gap * gap));
  const double d_sp = 0.5 * gap * root;
  const double alpha = std::sqrt(gap / effective_radius * root);
  return scale * (std::cos(contact_angle) / (1.0 + gap / (2.0 * d_sp)) +
                  std::sin(alpha) * std::sin(alpha + contact_angle));
}

}  // namespace pendular
