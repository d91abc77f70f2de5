#pragma once
// Bridge-volume part `none`: no liquid bridge forms; the films stay where they are.
#include <array>
#include <string_view>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/core/pair_history.hpp"
#include "pendular/liquid/bridge.hpp"
#include "pendular/liquid/parts/part.hpp"

namespace pendular {

struct NoBridge {
  static constexpr std::string_view name = "none";
  static constexpr std::string_view summary = "no liquid bridge";
  static constexpr std::array<HistoryField, 0> history{};  ///< keeps no pair history
  static constexpr std::array<PartParameter, 0> parameters{};

  LianRupture rupture;  ///< unused; kept so that every bridge part answers the same calls

  void configure(const PartSource& /*source*/) noexcept {}
  [[nodiscard]] static constexpr bool present() noexcept { return false; }
  [[nodiscard]] static constexpr bool forms_at_contact() noexcept { return false; }
  [[nodiscard]] double share_i(const PairGeometry& /*g*/, double /*film_i*/) const noexcept {
    return 0.0;
  }
  [[nodiscard]] double share_j(const PairGeometry& /*g*/, double /*film_j*/) const noexcept {
    return 0.0;
  }
  [[nodiscard]] bool forms(const PairGeometry& /*g*/, bool /*in_contact*/,
                           double /*volume*/) const noexcept {
    return false;
  }
  [[nodiscard]] double wall_share_of_particle(double /*film*/) const noexcept { return 0.0; }
  [[nodiscard]] double wall_share_of_wall(double /*wall_cap*/) const noexcept { return 0.0; }
  [[nodiscard]] double onset_reach(double /*largest_film*/) const noexcept { return 0.0; }
  [[nodiscard]] double onset_range(const PairGeometry& /*g*/, double /*film_i*/,
                                   double /*film_j*/) const noexcept {
    return 0.0;
  }
  [[nodiscard]] bool within_onset_range(const PairGeometry& /*g*/, double /*film_i*/,
                                        double /*film_j*/) const noexcept {
    return false;
  }
};

}  // namespace pendular
