#pragma once
// Rebound part `fixed-gap` (davis-og): a hard-sphere rebound with the dry restitution once the gap
// reaches h_min = min_gap_ratio x H, or the absolute min_gap (docs/physics.md §3.3).
#include <array>
#include <string_view>

#include "pendular/core/pair_history.hpp"
#include "pendular/liquid/liquid_properties.hpp"
#include "pendular/liquid/parts/part.hpp"

namespace pendular {

struct FixedGapRebound {
  static constexpr std::string_view name = "fixed-gap";
  static constexpr std::string_view summary =
      "hard-sphere rebound at h_min = min_gap_ratio x H or an absolute min_gap (davis-og)";
  /// The pair history it keeps (core/pair_history.hpp).
  static constexpr std::array history{HistoryField::rebounded, HistoryField::has_previous_margin,
                                      HistoryField::previous_margin};
  static constexpr std::array parameters{
      PartParameter{"model.min_gap_ratio",
                    0.2,
                    "-",
                    {0, 1, false, false},
                    "rebound gap h_min as a fraction of the film-touch gap H"},
      PartParameter{"model.min_gap",
                    0.0,
                    "m",
                    {0, 1, false, true},
                    "absolute rebound gap (overrides min_gap_ratio)",
                    true},
  };
  static constexpr PartFitParameter fit{"model.min_gap_ratio", 1e-3, 0.95, true, "-",
                                        "h_min/h_max"};

  double min_gap_ratio = 0.2;
  double min_gap = 0.0;  ///< m; 0 means "use the ratio"

  void configure(const PartSource& s) {
    min_gap_ratio = s.real("model.min_gap_ratio");
    min_gap = s.has("model.min_gap") ? s.real("model.min_gap") : 0.0;
  }
  [[nodiscard]] static constexpr bool gap_rebound() noexcept { return true; }
  [[nodiscard]] double at(double film_gap, double /*u*/, const LiquidProperties& /*l*/,
                          double /*r_eff*/) const noexcept {
    return min_gap > 0.0 ? min_gap : min_gap_ratio * film_gap;
  }
};

}  // namespace pendular
