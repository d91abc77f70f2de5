#pragma once
// Bridge-volume part `easo`: the bridge forms at the first solid contact and each particle gives
// the cap of its film 1/2 V_L,i [1 - sqrt(1 - r_j^2/(r_i + r_j)^2)] (docs/physics.md §3.1). It
// needs a rebound part that lets the solids touch (`contact`).
#include <array>
#include <string_view>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/core/pair_history.hpp"
#include "pendular/liquid/bridge.hpp"
#include "pendular/liquid/parts/part.hpp"

namespace pendular {

/// The maximum-separation ratio every bridge part reads: bridges rupture within its cut-off.
inline constexpr PartParameter max_separation_parameter{
    "model.max_separation_ratio",
    1.1,
    "-",
    {1, 10, false, true},
    "S_max; bridges rupture beyond (S_max - 1)(r_i + r_j)"};

struct EasoBridge {
  static constexpr std::string_view name = "easo";
  static constexpr std::string_view summary =
      "bridge at first solid contact from each film's Easo cap (LIGGGHTS easo)";
  /// The pair history it keeps (core/pair_history.hpp).
  static constexpr std::array history{HistoryField::bridge_volume, HistoryField::bridge_formed,
                                      HistoryField::bridge_formed_now};
  static constexpr std::array parameters{max_separation_parameter};

  LianRupture rupture;

  void configure(const PartSource& s) {
    rupture = {s.real("model.max_separation_ratio"), s.liquid.contact_angle};
  }
  [[nodiscard]] static constexpr bool present() noexcept { return true; }
  [[nodiscard]] static constexpr bool forms_at_contact() noexcept { return true; }
  [[nodiscard]] double share_i(const PairGeometry& g, double film_i) const noexcept {
    return easo_cap_volume(film_i, g.radius_i, g.radius_j);
  }
  [[nodiscard]] double share_j(const PairGeometry& g, double film_j) const noexcept {
    return easo_cap_volume(film_j, g.radius_j, g.radius_i);
  }
  [[nodiscard]] bool forms(const PairGeometry& /*g*/, bool in_contact,
                           double /*volume*/) const noexcept {
    return in_contact;
  }
  /// The wall pair's shares: the limit r_j -> infinity of the cap (half the film) and the wall
  /// film's cap pi r^2 delta_w.
  [[nodiscard]] double wall_share_of_particle(double film) const noexcept { return 0.5 * film; }
  [[nodiscard]] double wall_share_of_wall(double wall_cap) const noexcept { return wall_cap; }
  /// The gap below which a pair without a bridge may start one: contact.
  [[nodiscard]] double onset_reach(double /*largest_film*/) const noexcept { return 0.0; }
  [[nodiscard]] double onset_range(const PairGeometry& /*g*/, double /*film_i*/,
                                   double /*film_j*/) const noexcept {
    return 0.0;
  }
  [[nodiscard]] bool within_onset_range(const PairGeometry& g, double /*film_i*/,
                                        double /*film_j*/) const noexcept {
    return g.gap < 0.0;
  }
};

}  // namespace pendular
