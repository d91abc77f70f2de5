#pragma once
// Rebound part `glass-transition` (davis-pgt): the hard-sphere rebound happens where the peak
// lubrication pressure 3 mu r_eff u / h^2 reaches the glass-transition pressure P_GT, at
// h_g = sqrt(3 mu r_eff u / P_GT) (docs/physics.md §3.4).
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include "pendular/core/pair_history.hpp"
#include "pendular/liquid/liquid_properties.hpp"
#include "pendular/liquid/parts/part.hpp"

namespace pendular {

struct GlassTransitionRebound {
  static constexpr std::string_view name = "glass-transition";
  static constexpr std::string_view summary =
      "hard-sphere rebound at the glass-transition gap h_g = sqrt(3 mu r_eff u / P_GT) (davis-pgt)";
  /// The pair history it keeps (core/pair_history.hpp).
  static constexpr std::array history{HistoryField::rebounded, HistoryField::has_previous_margin,
                                      HistoryField::previous_margin};
  static constexpr std::array parameters{
      PartParameter{"model.glass_transition_pressure",
                    5e6,
                    "Pa",
                    {0, 1e12, false, true},
                    "P_GT; rebound at h_g = sqrt(3 mu r_eff u / P_GT)"},
  };
  static constexpr PartFitParameter fit{
      "model.glass_transition_pressure", 1e5, 1e10, true, "Pa", "P_GT"};

  double glass_transition_pressure = 5e6;  ///< Pa

  void configure(const PartSource& s) {
    glass_transition_pressure = s.real("model.glass_transition_pressure");
  }
  [[nodiscard]] static constexpr bool gap_rebound() noexcept { return true; }
  [[nodiscard]] double at(double /*film_gap*/, double u, const LiquidProperties& l,
                          double r_eff) const noexcept {
    return std::sqrt(3.0 * l.viscosity * r_eff * std::max(u, 0.0) / glass_transition_pressure);
  }
};

}  // namespace pendular
