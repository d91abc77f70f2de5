#pragma once
// Capillary part `mikami`: the regression of Mikami, Kamiya & Horio (1998, Chem. Eng. Sci. 53,
// 1927) for two equal spheres, widely used in DEM (docs/capillary-laws.md):
//   F = -pi R gamma [exp(A h/R + B) + C],  V* = V/R^3,
//   A = -1.1 V*^-0.53,  B = (-0.34 ln V* - 0.96) theta^2 - 0.019 ln V* + 0.48,
//   C = 0.0042 ln V* + 0.078,
// with the Derjaguin radius R = 2 r_eff (the sphere radius for equal spheres); h := 0 in overlap.
// Fitted to the toroidal solution for V* in [1e-4, 1e-2]... see docs/capillary-laws.md for the
// range and the comparison with Rabinovich's law.
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/core/constants.hpp"
#include "pendular/liquid/parts/capillary_held_in_overlap.hpp"

namespace pendular {

inline double mikami_capillary_force(double gap, double effective_radius, double bridge_volume,
                                     double surface_tension, double contact_angle) noexcept {
  const double r = 2.0 * effective_radius;
  const double log_v = std::log(bridge_volume / (r * r * r));
  const double a = -1.1 * std::exp(-0.53 * log_v);  // V*^-0.53, sharing the logarithm
  const double t2 = contact_angle * contact_angle;
  const double b = (-0.34 * log_v - 0.96) * t2 - 0.019 * log_v + 0.48;
  const double c = 0.0042 * log_v + 0.078;
  const double h = std::max(gap, 0.0);
  return -pi * r * surface_tension * (std::exp(a * h / r + b) + c);
}

struct MikamiCapillary : CapillaryHeldInOverlap<MikamiCapillary> {
  static constexpr std::string_view name = "mikami";
  static constexpr std::string_view summary =
      "Mikami, Kamiya & Horio 1998 regression, Derjaguin R = 2 r_eff";

  [[nodiscard]] double force(const PairGeometry& g, double bridge_volume) const noexcept {
    return mikami_capillary_force(g.gap, g.effective_radius, bridge_volume, liquid.surface_tension,
                                  liquid.contact_angle);
  }
};

}  // namespace pendular
