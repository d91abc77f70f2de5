#pragma once
// Capillary part `willett`: Willett et al. 2000 closed-form fit for equal spheres, Derjaguin R = 2
// r_eff (docs/capillary-laws.md). The law holds its gap-0 value in overlap.
#include <array>
#include <string_view>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/liquid/capillary.hpp"
#include "pendular/liquid/parts/capillary_held_in_overlap.hpp"

namespace pendular {

struct WillettCapillary : CapillaryHeldInOverlap<WillettCapillary> {
  static constexpr std::string_view name = "willett";
  static constexpr std::string_view summary =
      "Willett et al. 2000 closed-form fit for equal spheres, Derjaguin R = 2 r_eff";

  /// F(h) for a bridge of volume V (N, attraction negative).
  [[nodiscard]] double force(const PairGeometry& g, double bridge_volume) const noexcept {
    return willett_capillary_force(g.gap, g.effective_radius, bridge_volume, liquid.surface_tension,
                                   liquid.contact_angle);
  }
};

}  // namespace pendular
