#pragma once
// Lubrication part `davis`: the finite-film force F = 6 pi mu r_eff^2 u (1 - h/H)^2 / h while the
// films overlap (0 < h < H, H the two films' thicknesses; docs/physics.md §3.3). The gap is floored
// at 1e-3 H, where the force is finite for any rebound part.
#include <algorithm>
#include <array>
#include <string_view>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/core/pair_history.hpp"
#include "pendular/liquid/parts/part.hpp"
#include "pendular/liquid/viscous.hpp"

namespace pendular {

/// The fraction of the film gap H below which the finite-film force holds its value.
inline constexpr double davis_floor_fraction = 1e-3;

struct DavisLubrication {
  static constexpr std::string_view name = "davis";
  static constexpr std::string_view summary =
      "Davis, Serayssol & Hinch finite-film lubrication (1 - h/H)^2 / h inside the films";
  static constexpr std::array<HistoryField, 0> history{};  ///< keeps no pair history
  static constexpr std::array<PartParameter, 0> parameters{};

  double viscosity = 3.0;  ///< Pa s

  void configure(const PartSource& s) noexcept { viscosity = s.liquid.viscosity; }

  [[nodiscard]] static constexpr bool acts_on_bridge() noexcept { return false; }
  [[nodiscard]] static constexpr bool acts_in_films() noexcept { return true; }
  [[nodiscard]] static constexpr bool present() noexcept { return true; }

  [[nodiscard]] double force(const PairGeometry& g, bool /*in_contact*/, double gap, double speed,
                             double film) const noexcept {
    return viscous_prefactor(viscosity, g.effective_radius) * speed *
           davis_phi(std::max(gap, davis_floor_fraction * film), film);
  }

  /// int_a^b c(h) dh of the floored force, 0 <= a <= b; nothing acts beyond H.
  [[nodiscard]] double momentum_integral(const PairGeometry& g, double a, double b,
                                         double film) const noexcept {
    b = std::min(b, film);
    if (a >= b) return 0.0;
    const double floor = davis_floor_fraction * film;
    double integral = 0.0;
    if (a < floor) {
      integral = (std::min(b, floor) - a) * davis_phi(floor, film);
      a = floor;
      if (a >= b) return viscous_prefactor(viscosity, g.effective_radius) * integral;
      return viscous_prefactor(viscosity, g.effective_radius) *
             (integral + davis_phi_integral(a, b, film));
    }
    return viscous_prefactor(viscosity, g.effective_radius) * davis_phi_integral(a, b, film);
  }

  /// The rebound part sets the stiffest gap of a film force (its h_min).
  [[nodiscard]] double stiffest_gap(double /*effective_radius*/) const noexcept { return 0.0; }
};

}  // namespace pendular
