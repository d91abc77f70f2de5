#pragma once
// Liquid bookkeeping of a bridge: what each particle gives when it forms, how the bridge volume
// returns at rupture. Every transfer is written so that films + bridges is conserved exactly
// (the two shares of a returned bridge sum to its volume by construction).
#include <algorithm>
#include <cmath>

#include "pendular/contact/pair_geometry.hpp"
#include "pendular/core/pair_state_store.hpp"
#include "pendular/liquid/capillary.hpp"
#include "pendular/liquid/liquid_laws.hpp"
#include "pendular/liquid/pair_liquid.hpp"

namespace pendular {

/// Below this bridge volume (m^3) the liquid exerts no force (as LIGGGHTS).
inline constexpr double min_active_bridge_volume = 1e-17;

/// Where a bridge ruptures: min(Lian distance, (S_max - 1)(r_i + r_j)), shared by every
/// bridge-volume part.
struct LianRupture {
  double max_separation_ratio = 1.1;  ///< S_max
  double contact_angle = 0.0;         ///< rad

  [[nodiscard]] double distance(const PairGeometry& g, double bridge_volume) const noexcept {
    return std::min(lian_rupture_distance(bridge_volume, contact_angle),
                    (max_separation_ratio - 1.0) * (g.radius_i + g.radius_j));
  }

  /// gap < distance(g, V) without the cube root: (1 + theta/2)^3 V against gap^3, as the pair
  /// loop asks this of every bridge every step.
  [[nodiscard]] bool holds(const PairGeometry& g, double bridge_volume) const noexcept {
    const double s = 1.0 + 0.5 * contact_angle;
    return scalar_lanes::bridge_holds(
        g.gap, (max_separation_ratio - 1.0) * (g.radius_i + g.radius_j), s * s * s, bridge_volume);
  }

  /// The cut-off over the radius of a wall pair (two spheres of 2r: (S_max - 1) 4 r).
  [[nodiscard]] double wall_reach_per_radius() const noexcept {
    return (max_separation_ratio - 1.0) * 4.0;
  }
};

/// The Easo cap of particle i's film that enters a bridge with particle j:
/// 1/2 V_L,i [1 - sqrt(1 - r_j^2/(r_i + r_j)^2)].
inline double easo_cap_volume(double film_volume_i, double r_i, double r_j) noexcept {
  const double s = r_j / (r_i + r_j);
  return 0.5 * film_volume_i * (1.0 - std::sqrt(1.0 - s * s));
}

/// Moves `from_i` and `from_j` out of the films into the bridge.
inline void form_bridge(PairState& state, PairLiquid& liquid, double from_i,
                        double from_j) noexcept {
  liquid.film_i -= from_i;
  liquid.film_j -= from_j;
  state.bridge_formed = true;
  set_bridge_volume(state, from_i + from_j);
}

/// Returns the bridge to the films in proportion to the particles' volumes: 1/(1 + (r_j/r_i)^3)
/// to i, the exact remainder to j.
inline void rupture_bridge(PairState& state, PairLiquid& liquid, double r_i, double r_j) noexcept {
  const double ratio = r_j / r_i;
  const double to_i = state.bridge_volume / (1.0 + ratio * ratio * ratio);
  liquid.film_i += to_i;
  liquid.film_j += state.bridge_volume - to_i;
  state.bridge_formed = false;
  set_bridge_volume(state, 0.0);
}

}  // namespace pendular
