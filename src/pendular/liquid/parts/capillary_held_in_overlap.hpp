#pragma once
// What every capillary part whose law holds its gap-0 value in overlap shares (soulie, willett,
// lian_seville, mikami): no parameters of its own, the liquid's properties, and the per-bridge
// cache of the overlap force, which is the law at gap 0. `Law` (the deriving part) gives `name`,
// `summary` and `force(g, V)`.
#include <array>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/core/pair_history.hpp"
#include "pendular/liquid/liquid_properties.hpp"
#include "pendular/liquid/parts/part.hpp"

namespace pendular {

template <class Law>
struct CapillaryHeldInOverlap {
  /// The pair history it keeps (core/pair_history.hpp): the cached overlap force.
  static constexpr std::array history{HistoryField::capillary_overlap_term,
                                      HistoryField::capillary_term_cached};
  static constexpr std::array<PartParameter, 0> parameters{};

  LiquidProperties liquid;

  void configure(const PartSource& s) noexcept { liquid = s.liquid; }
  [[nodiscard]] static constexpr bool present() noexcept { return true; }
  /// What the force in overlap needs of the bridge volume, kept per bridge: the force itself.
  [[nodiscard]] double overlap_term(const PairGeometry& g, double bridge_volume) const noexcept {
    PairGeometry at_contact = g;
    at_contact.gap = 0.0;
    return static_cast<const Law&>(*this).force(at_contact, bridge_volume);
  }
  [[nodiscard]] double force_in_overlap(const PairGeometry& /*g*/,
                                        double overlap_term) const noexcept {
    return overlap_term;
  }
};

}  // namespace pendular
