#pragma once
// Lubrication part `nase`: F = 6 pi mu r_eff^2 u / max(h, S_min r_eff) while a liquid bridge joins
// the pair (docs/physics.md §3.1), the gap taken as the floor S_min r_eff during solid contact.
// It acts through the bridge, so it needs a bridge-volume part; the bridge's S_max cut-off
// bounds its range.
#include <array>
#include <string_view>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/core/constants.hpp"
#include "pendular/core/pair_history.hpp"
#include "pendular/liquid/liquid_laws.hpp"
#include "pendular/liquid/parts/part.hpp"
#include "pendular/liquid/viscous.hpp"

namespace pendular {

struct NaseLubrication {
  static constexpr std::string_view name = "nase";
  static constexpr std::string_view summary =
      "Nase 1/h lubrication floored at S_min r_eff, acting while a bridge holds (easo, washino)";
  static constexpr std::array<HistoryField, 0> history{};  ///< keeps no pair history
  static constexpr std::array parameters{
      PartParameter{"model.min_separation_ratio",
                    1.01,
                    "-",
                    {0, 10, false, true},
                    "S_min; the viscous force uses max(h, S_min r_eff)"},
  };
  static constexpr PartFitParameter fit{
      "model.min_separation_ratio", 1e-4, 5.0, true, "-", "S_min"};

  double min_separation_ratio = 1.01;
  double viscosity = 3.0;  ///< Pa s

  void configure(const PartSource& s) {
    min_separation_ratio = s.real("model.min_separation_ratio");
    viscosity = s.liquid.viscosity;
    inverse_min_separation_ratio_ = 1.0 / min_separation_ratio;
  }

  [[nodiscard]] static constexpr bool acts_on_bridge() noexcept { return true; }
  [[nodiscard]] static constexpr bool acts_in_films() noexcept { return false; }
  [[nodiscard]] static constexpr bool present() noexcept { return true; }

  [[nodiscard]] double floor_gap(const PairGeometry& g) const noexcept {
    return min_separation_ratio * g.effective_radius;
  }
  [[nodiscard]] double inverse_min_separation_ratio() const noexcept {
    return inverse_min_separation_ratio_;
  }

  /// The force at `gap`, closing at `speed` (a rebound may move both from the pair's own).
  [[nodiscard]] double force(const PairGeometry& g, bool in_contact, double gap, double speed,
                             double /*film*/) const noexcept {
    return scalar_lanes::nase_viscous_force(6.0 * pi * viscosity, g.effective_radius, speed, gap,
                                            inverse_min_separation_ratio_,
                                            !in_contact && gap > floor_gap(g));
  }

  /// int_a^b c(h) dh: the momentum a pair must carry to cross the gaps a..b (0 <= a <= b).
  [[nodiscard]] double momentum_integral(const PairGeometry& g, double a, double b,
                                         double /*film*/) const noexcept {
    return viscous_prefactor(viscosity, g.effective_radius) * nase_phi_integral(a, b, floor_gap(g));
  }

  [[nodiscard]] double stiffest_gap(double effective_radius) const noexcept {
    return min_separation_ratio * effective_radius;
  }

 private:
  double inverse_min_separation_ratio_ = 1.0 / 1.01;
};

}  // namespace pendular
