#pragma once
// Lubrication part `none`: no normal viscous force.
#include <array>
#include <string_view>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/core/pair_history.hpp"
#include "pendular/liquid/parts/part.hpp"

namespace pendular {

struct NoLubrication {
  static constexpr std::string_view name = "none";
  static constexpr std::string_view summary = "no normal viscous force";
  static constexpr std::array<HistoryField, 0> history{};  ///< keeps no pair history
  static constexpr std::array<PartParameter, 0> parameters{};

  void configure(const PartSource& /*source*/) noexcept {}
  [[nodiscard]] static constexpr bool acts_on_bridge() noexcept { return false; }
  [[nodiscard]] static constexpr bool acts_in_films() noexcept { return false; }
  [[nodiscard]] static constexpr bool present() noexcept { return false; }
  [[nodiscard]] double force(const PairGeometry& /*g*/, bool /*in_contact*/, double /*gap*/,
                             double /*speed*/, double /*film*/) const noexcept {
    return 0.0;
  }
  [[nodiscard]] double momentum_integral(const PairGeometry& /*g*/, double /*a*/, double /*b*/,
                                         double /*film*/) const noexcept {
    return 0.0;
  }
  /// The gap of the stiffest viscous force (the time-step check); 0 for none.
  [[nodiscard]] double stiffest_gap(double /*effective_radius*/) const noexcept { return 0.0; }
};

}  // namespace pendular
