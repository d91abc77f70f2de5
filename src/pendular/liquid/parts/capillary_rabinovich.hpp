#pragma once
// Capillary part `rabinovich`: Rabinovich et al. 2005 (LIGGGHTS washino) with r_eff, and its
// linear overlap branch (docs/capillary-laws.md).
#include <array>
#include <cmath>
#include <string_view>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/core/constants.hpp"
#include "pendular/core/pair_history.hpp"
#include "pendular/liquid/capillary.hpp"
#include "pendular/liquid/liquid_laws.hpp"
#include "pendular/liquid/parts/part.hpp"

namespace pendular {

struct RabinovichCapillary {
  static constexpr std::string_view name = "rabinovich";
  static constexpr std::string_view summary = "Rabinovich et al. 2005 (LIGGGHTS washino), r_eff";
  /// The pair history it keeps (core/pair_history.hpp).
  static constexpr std::array history{HistoryField::capillary_overlap_term,
                                      HistoryField::capillary_term_cached};
  static constexpr std::array<PartParameter, 0> parameters{};

  LiquidProperties liquid;

  void configure(const PartSource& s) noexcept {
    liquid = s.liquid;
    cos_contact_angle_ = std::cos(liquid.contact_angle);
    sin_contact_angle_ = std::sin(liquid.contact_angle);
  }
  [[nodiscard]] static constexpr bool present() noexcept { return true; }
  [[nodiscard]] double cos_contact_angle() const noexcept { return cos_contact_angle_; }
  [[nodiscard]] double sin_contact_angle() const noexcept { return sin_contact_angle_; }

  [[nodiscard]] double force(const PairGeometry& g, double bridge_volume) const noexcept {
    if (g.gap > 0.0) {  // the contact angle's cosine and sine once per model
      return rabinovich_capillary_force_apart(g.gap, g.effective_radius, bridge_volume,
                                              liquid.surface_tension, cos_contact_angle_,
                                              sin_contact_angle_);
    }
    return rabinovich_capillary_force(g.gap, g.effective_radius, bridge_volume,
                                      liquid.surface_tension, liquid.contact_angle);
  }
  /// sqrt(pi r_eff / (2 V)), the volume term of the overlap branch.
  [[nodiscard]] double overlap_term(const PairGeometry& g, double bridge_volume) const noexcept {
    return std::sqrt(pi * g.effective_radius / (2.0 * bridge_volume));
  }
  [[nodiscard]] double force_in_overlap(const PairGeometry& g, double overlap_term) const noexcept {
    return scalar_lanes::rabinovich_capillary_in_overlap(
        scalar_lanes::rabinovich_scale(g.effective_radius, liquid.surface_tension),
        cos_contact_angle_, g.gap, overlap_term);
  }

 private:
  double cos_contact_angle_ = 1.0;
  double sin_contact_angle_ = 0.0;
};

}  // namespace pendular
