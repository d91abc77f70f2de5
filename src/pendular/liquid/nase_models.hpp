#pragma once
// The LIGGGHTS wet models with the Nase lubrication force floored at S_min r_eff and a solid
// contact that makes the rebound (PHYSICS.md §3.1, §3.2):
//   easo    - the bridge forms at the first solid contact (no liquid force before it),
//             Soulie capillary force, each particle gives its film cap;
//   washino - the bridge is present whenever the gap is inside the rupture distance, on approach
//             too; Rabinovich capillary force; each particle gives a fraction f of its film.
// Both rupture at min(Lian distance, (S_max - 1)(r_i + r_j)) and return the bridge liquid.
#include <algorithm>
#include <string_view>

#include "pendular/contact/contact_law.hpp"
#include "pendular/core/pair_state_store.hpp"
#include "pendular/force/pair_response.hpp"
#include "pendular/liquid/bridge.hpp"
#include "pendular/liquid/capillary.hpp"
#include "pendular/liquid/liquid_properties.hpp"
#include "pendular/liquid/pair_liquid.hpp"
#include "pendular/liquid/viscous.hpp"

namespace pendular {

/// Below this bridge volume (m^3) the liquid exerts no force (as LIGGGHTS).
inline constexpr double min_active_bridge_volume = 1e-17;

struct NaseParameters {
  LiquidProperties liquid;
  double min_separation_ratio = 1.01;  ///< S_min: viscous floor h_min = S_min r_eff
  double max_separation_ratio = 1.1;   ///< S_max: bridge cut-off (S_max - 1)(r_i + r_j)
  bool capillary = true;
  double bridge_volume_fraction = 0.05;  ///< washino: f, share of each film in the bridge
};

enum class BridgeOnset { first_solid_contact, within_rupture_distance };

/// Common body of easo and washino; `Onset` and the capillary law are what differ.
template <BridgeOnset Onset>
struct NaseBridgeModel {
  NaseParameters params;

  [[nodiscard]] double rupture_distance(const PairGeometry& g,
                                        double bridge_volume) const noexcept {
    return std::min(lian_rupture_distance(bridge_volume, params.liquid.contact_angle),
                    (params.max_separation_ratio - 1.0) * (g.radius_i + g.radius_j));
  }

  /// Bridge volume a new bridge would take from the two films.
  [[nodiscard]] double candidate_share_i(const PairGeometry& g, double film_i) const noexcept {
    if constexpr (Onset == BridgeOnset::first_solid_contact) {
      return easo_cap_volume(film_i, g.radius_i, g.radius_j);
    } else {
      return params.bridge_volume_fraction * film_i;
    }
  }
  [[nodiscard]] double candidate_share_j(const PairGeometry& g, double film_j) const noexcept {
    if constexpr (Onset == BridgeOnset::first_solid_contact) {
      return easo_cap_volume(film_j, g.radius_j, g.radius_i);
    } else {
      return params.bridge_volume_fraction * film_j;
    }
  }

  [[nodiscard]] double interaction_range(const PairGeometry& g,
                                         const PairLiquid& liquid) const noexcept {
    if constexpr (Onset == BridgeOnset::first_solid_contact) {
      return 0.0;
    } else {
      const double v = candidate_share_i(g, liquid.film_i) + candidate_share_j(g, liquid.film_j);
      return v > 0.0 ? rupture_distance(g, v) : 0.0;
    }
  }

  [[nodiscard]] double capillary_force(const PairGeometry& g, double bridge_volume) const noexcept {
    const LiquidProperties& l = params.liquid;
    if constexpr (Onset == BridgeOnset::first_solid_contact) {
      return soulie_capillary_force(g.gap, g.radius_i, g.radius_j, bridge_volume, l.surface_tension,
                                    l.contact_angle);
    } else {
      return rabinovich_capillary_force(g.gap, g.effective_radius, bridge_volume, l.surface_tension,
                                        l.contact_angle);
    }
  }

  /// Viscous damping coefficient c(h) = 6 pi mu r_eff^2 / max(h, S_min r_eff).
  [[nodiscard]] double floor_gap(const PairGeometry& g) const noexcept {
    return params.min_separation_ratio * g.effective_radius;
  }

  template <ContactLaw Law>
  [[nodiscard]] PairResponse evaluate(const Law& law, const PairGeometry& g, const PairMaterial& m,
                                      PairState& state, PairLiquid& liquid,
                                      double /*dt*/) const noexcept {
    PairResponse r;
    state.in_contact = g.gap < 0.0;
    if (state.in_contact) {
      state.ever_touched = true;
      r.contact = law.normal_force(g, m, -g.gap);
    }
    state.last_contact_force = r.contact;
    if (!state.bridge_formed) {
      const double from_i = candidate_share_i(g, liquid.film_i);
      const double from_j = candidate_share_j(g, liquid.film_j);
      bool forms = false;
      if constexpr (Onset == BridgeOnset::first_solid_contact) {
        forms = state.in_contact;
      } else {
        forms = g.gap < rupture_distance(g, from_i + from_j);
      }
      if (forms) form_bridge(state, liquid, from_i, from_j);
    } else if (g.gap > rupture_distance(g, state.bridge_volume)) {
      rupture_bridge(state, liquid, g.radius_i, g.radius_j);
    }
    if (state.bridge_formed && state.bridge_volume >= min_active_bridge_volume) {
      const double h_floor = floor_gap(g);
      r.viscous = viscous_prefactor(params.liquid.viscosity, g.effective_radius) *
                  g.approach_speed * nase_phi(state.in_contact ? h_floor : g.gap, h_floor);
      if (params.capillary) r.capillary = capillary_force(g, state.bridge_volume);
    }
    r.finished = !state.bridge_formed && !state.in_contact;
    return r;
  }

  /// True if the pair can never separate past the rupture distance (or, approaching without
  /// capillary attraction, never reach solid contact): viscous and capillary forces only take
  /// momentum away outside contact, and the momentum to cross gaps a..b is int c(h) dh.
  [[nodiscard]] bool provably_bound(const PairGeometry& g, const PairState& state,
                                    const PairLiquid& /*liquid*/) const noexcept {
    if (!state.bridge_formed || state.bridge_volume < min_active_bridge_volume) return false;
    if (params.capillary && escape_energy_exceeds_kinetic(g, state)) return true;
    if (g.gap < 0.0) return false;
    const double c = viscous_prefactor(params.liquid.viscosity, g.effective_radius);
    const double momentum = g.effective_mass * std::abs(g.approach_speed);
    const double h_floor = floor_gap(g);
    if (g.approach_speed < 0.0) {
      const double d = rupture_distance(g, state.bridge_volume);
      return momentum < c * nase_phi_integral(g.gap, d, h_floor);
    }
    return !params.capillary && momentum < c * nase_phi_integral(0.0, g.gap, h_floor);
  }

  /// Energy test: the kinetic energy plus the elastic energy stored in the contact (at most
  /// F delta for a stiffening spring) is less than the work against the capillary force alone
  /// from the current gap to rupture, so the pair cannot escape (viscous forces only dissipate).
  [[nodiscard]] bool escape_energy_exceeds_kinetic(const PairGeometry& g,
                                                   const PairState& state) const noexcept {
    const double d = rupture_distance(g, state.bridge_volume);
    const double start = std::max(g.gap, 0.0);
    if (start >= d) return false;
    constexpr int intervals = 32;  // Simpson's rule on a smooth, monotone integrand
    const double step = (d - start) / intervals;
    double work = 0.0;
    PairGeometry at = g;
    for (int k = 0; k <= intervals; ++k) {
      at.gap = start + k * step;
      const double weight = (k == 0 || k == intervals) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
      work += weight * -capillary_force(at, state.bridge_volume);
    }
    work *= step / 3.0;
    const double kinetic = 0.5 * g.effective_mass * g.approach_speed * g.approach_speed;
    const double elastic = g.gap < 0.0 ? std::abs(state.last_contact_force) * -g.gap : 0.0;
    return kinetic + elastic < 0.9 * work;  // 10% margin for the quadrature
  }
};

struct EasoModel : NaseBridgeModel<BridgeOnset::first_solid_contact> {
  static constexpr std::string_view name = "easo";
  static constexpr std::string_view summary =
      "LIGGGHTS easo/capillary/viscous: Nase lubrication from first solid contact, Hertz rebound, "
      "Soulie capillary";
};

struct WashinoModel : NaseBridgeModel<BridgeOnset::within_rupture_distance> {
  static constexpr std::string_view name = "washino";
  static constexpr std::string_view summary =
      "LIGGGHTS washino/capillary/viscous: Nase lubrication from bridge onset, Hertz rebound, "
      "Rabinovich capillary";
};

}  // namespace pendular
