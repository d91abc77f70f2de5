#pragma once
// Rebound part `contact`: the solids' contact law (contact.model, Hertz or Hooke) makes the
// rebound.
#include <array>
#include <string_view>

#include "pendular/core/pair_history.hpp"
#include "pendular/liquid/liquid_properties.hpp"
#include "pendular/liquid/parts/part.hpp"

namespace pendular {

struct ContactRebound {
  static constexpr std::string_view name = "contact";
  static constexpr std::string_view summary = "the solid contact law (contact.model) rebounds";
  static constexpr std::array<HistoryField, 0> history{};  ///< keeps no pair history
  static constexpr std::array<PartParameter, 0> parameters{};

  void configure(const PartSource& /*source*/) noexcept {}
  /// False: no hard-sphere impulse; the solids touch and their law gives the momentum back.
  [[nodiscard]] static constexpr bool gap_rebound() noexcept { return false; }
  [[nodiscard]] double at(double /*film_gap*/, double /*u*/, const LiquidProperties& /*l*/,
                          double /*r_eff*/) const noexcept {
    return 0.0;
  }
};

}  // namespace pendular
