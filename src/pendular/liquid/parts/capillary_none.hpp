#pragma once
// Capillary part `none`: the bridge exerts no capillary force (its liquid still moves).
#include <array>
#include <string_view>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/core/pair_history.hpp"
#include "pendular/liquid/parts/part.hpp"

namespace pendular {

struct NoCapillary {
  static constexpr std::string_view name = "none";
  static constexpr std::string_view summary = "no capillary force";
  static constexpr std::array<HistoryField, 0> history{};  ///< keeps no pair history
  static constexpr std::array<PartParameter, 0> parameters{};

  void configure(const PartSource& /*source*/) noexcept {}
  [[nodiscard]] static constexpr bool present() noexcept { return false; }
  [[nodiscard]] double force(const PairGeometry& /*g*/, double /*volume*/) const noexcept {
    return 0.0;
  }
  [[nodiscard]] double overlap_term(const PairGeometry& /*g*/, double /*volume*/) const noexcept {
    return 0.0;
  }
  [[nodiscard]] double force_in_overlap(const PairGeometry& /*g*/,
                                        double /*overlap_term*/) const noexcept {
    return 0.0;
  }
};

}  // namespace pendular
