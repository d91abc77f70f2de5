#pragma once
// Capillary part `lian_seville`: Lian et al. 1993 / Seville et al. 2000 simplified closed form, R =
// 2 r_eff (docs/capillary-laws.md). The law holds its gap-0 value in overlap.
#include <array>
#include <string_view>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/liquid/capillary.hpp"
#include "pendular/liquid/parts/capillary_held_in_overlap.hpp"

namespace pendular {

struct LianSevilleCapillary : CapillaryHeldInOverlap<LianSevilleCapillary> {
  static constexpr std::string_view name = "lian_seville";
  static constexpr std::string_view summary =
      "Lian et al. 1993 / Seville et al. 2000 simplified closed form, R = 2 r_eff";

  /// F(h) for a bridge of volume V (N, attraction negative).
  [[nodiscard]] double force(const PairGeometry& g, double bridge_volume) const noexcept {
    return lian_seville_capillary_force(g.gap, g.effective_radius, bridge_volume,
                                        liquid.surface_tension, liquid.contact_angle);
  }
};

}  // namespace pendular
