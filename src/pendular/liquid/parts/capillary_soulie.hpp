#pragma once
// Capillary part `soulie`: Soulie et al. 2006 fit (LIGGGHTS easo), R2 = max(r_i, r_j)
// (docs/capillary-laws.md). The law holds its gap-0 value in overlap.
#include <array>
#include <string_view>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/core/pair_history.hpp"
#include "pendular/liquid/capillary.hpp"
#include "pendular/liquid/parts/part.hpp"

namespace pendular {

struct SoulieCapillary {
  static constexpr std::string_view name = "soulie";
  static constexpr std::string_view summary =
      "Soulie et al. 2006 fit (LIGGGHTS easo), R2 = max(r_i, r_j)";
  /// The pair history it keeps (core/pair_history.hpp).
  static constexpr std::array history{HistoryField::capillary_overlap_term,
                                      HistoryField::capillary_term_cached};
  static constexpr std::array<PartParameter, 0> parameters{};

  LiquidProperties liquid;

  void configure(const PartSource& s) noexcept { liquid = s.liquid; }
  [[nodiscard]] static constexpr bool present() noexcept { return true; }
  /// F(h) for a bridge of volume V (N, attraction negative).
  [[nodiscard]] double force(const PairGeometry& g, double bridge_volume) const noexcept {
    return soulie_capillary_force(g.gap, g.radius_i, g.radius_j, bridge_volume,
                                  liquid.surface_tension, liquid.contact_angle);
  }
  /// What the force in overlap needs of the bridge volume, kept per bridge: the force itself.
  [[nodiscard]] double overlap_term(const PairGeometry& g, double bridge_volume) const noexcept {
    PairGeometry at_contact = g;
    at_contact.gap = 0.0;
    return force(at_contact, bridge_volume);
  }
  [[nodiscard]] double force_in_overlap(const PairGeometry& /*g*/,
                                        double overlap_term) const noexcept {
    return overlap_term;
  }
};

}  // namespace pendular
