#pragma once
// Bridge-volume part `washino`: the bridge is present whenever the gap is inside the rupture
// distance of the bridge the films would give, on approach too; each particle gives a fraction f
// of its film (docs/physics.md §3.2).
#include <array>
#include <string_view>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/core/pair_history.hpp"
#include "pendular/liquid/bridge.hpp"
#include "pendular/liquid/parts/bridge_easo.hpp"
#include "pendular/liquid/parts/part.hpp"

namespace pendular {

struct WashinoBridge {
  static constexpr std::string_view name = "washino";
  static constexpr std::string_view summary =
      "bridge within the rupture distance from a fraction f of each film (LIGGGHTS washino)";
  /// The pair history it keeps (core/pair_history.hpp).
  static constexpr std::array history{HistoryField::bridge_volume, HistoryField::bridge_formed,
                                      HistoryField::bridge_formed_now};
  static constexpr std::array parameters{
      max_separation_parameter,
      PartParameter{"model.bridge_volume_fraction",
                    0.05,
                    "-",
                    {0, 1, false, true},
                    "fraction f of each film that enters a bridge"},
  };

  LianRupture rupture;
  double bridge_volume_fraction = 0.05;

  void configure(const PartSource& s) {
    rupture = {s.real("model.max_separation_ratio"), s.liquid.contact_angle};
    bridge_volume_fraction = s.real("model.bridge_volume_fraction");
  }
  [[nodiscard]] static constexpr bool present() noexcept { return true; }
  [[nodiscard]] static constexpr bool forms_at_contact() noexcept { return false; }
  [[nodiscard]] double share_i(const PairGeometry& /*g*/, double film_i) const noexcept {
    return bridge_volume_fraction * film_i;
  }
  [[nodiscard]] double share_j(const PairGeometry& /*g*/, double film_j) const noexcept {
    return bridge_volume_fraction * film_j;
  }
  [[nodiscard]] bool forms(const PairGeometry& g, bool /*in_contact*/,
                           double volume) const noexcept {
    return rupture.holds(g, volume);
  }
  [[nodiscard]] double wall_share_of_particle(double film) const noexcept {
    return bridge_volume_fraction * film;
  }
  [[nodiscard]] double wall_share_of_wall(double wall_cap) const noexcept {
    return bridge_volume_fraction * wall_cap;
  }
  /// A bound on the gap below which a pair without a bridge starts one while no film holds more
  /// than `largest_film` (m^3): the rupture distance of the largest bridge the films could give,
  /// with a relative margin of 1e-9 over the rounding of this bound and of the pair loop's
  /// distance test.
  [[nodiscard]] double onset_reach(double largest_film) const noexcept {
    const double largest_bridge = 2.0 * bridge_volume_fraction * largest_film;
    return lian_rupture_distance(largest_bridge, rupture.contact_angle) * (1.0 + 1e-9);
  }
  /// The gap at which a pair with these films starts a bridge.
  [[nodiscard]] double onset_range(const PairGeometry& g, double film_i,
                                   double film_j) const noexcept {
    const double v = share_i(g, film_i) + share_j(g, film_j);
    return v > 0.0 ? rupture.distance(g, v) : 0.0;
  }
  [[nodiscard]] bool within_onset_range(const PairGeometry& g, double film_i,
                                        double film_j) const noexcept {
    const double v = share_i(g, film_i) + share_j(g, film_j);
    return v > 0.0 ? rupture.holds(g, v) : g.gap < 0.0;
  }
};

}  // namespace pendular
