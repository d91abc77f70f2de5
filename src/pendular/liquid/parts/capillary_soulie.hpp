#pragma once
// Capillary part `soulie`: Soulie et al. 2006 fit (LIGGGHTS easo), R2 = max(r_i, r_j)
// (docs/capillary-laws.md). The law holds its gap-0 value in overlap.
#include <array>
#include <string_view>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/liquid/capillary.hpp"
#include "pendular/liquid/parts/capillary_held_in_overlap.hpp"

namespace pendular {

struct SoulieCapillary : CapillaryHeldInOverlap<SoulieCapillary> {
  static constexpr std::string_view name = "soulie";
  static constexpr std::string_view summary =
      "Soulie et al. 2006 fit (LIGGGHTS easo), R2 = max(r_i, r_j)";

  /// F(h) for a bridge of volume V (N, attraction negative).
  [[nodiscard]] double force(const PairGeometry& g, double bridge_volume) const noexcept {
    return soulie_capillary_force(g.gap, g.radius_i, g.radius_j, bridge_volume,
                                  liquid.surface_tension, liquid.contact_angle);
  }
};

}  // namespace pendular
