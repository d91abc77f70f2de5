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

  /// gap < rupture_distance(g, V) without the cube root: (1 + theta/2)^3 V against gap^3, as the
  /// pair loop asks this of every bridge every step.
  [[nodiscard]] bool within_rupture_distance(const PairGeometry& g,
                                             double bridge_volume) const noexcept {
    if (g.gap >= (params.max_separation_ratio - 1.0) * (g.radius_i + g.radius_j)) return false;
    if (g.gap <= 0.0) return true;
    const double s = 1.0 + 0.5 * params.liquid.contact_angle;
    return g.gap * g.gap * g.gap < s * s * s * bridge_volume;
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

  /// 6 pi mu r_eff (8/15 ln(r_eff/h) + 0.9588) with the floored gap h (PHYSICS.md §3.1);
  /// clamped at zero, since for S_min > e^(0.9588 * 15/8) ~ 6 the formula would drive sliding.
  [[nodiscard]] double tangential_damping(const PairGeometry& g, bool in_contact) const noexcept {
    const double h_floor = floor_gap(g);
    const double h = in_contact ? h_floor : std::max(g.gap, h_floor);
    const double shape = 8.0 / 15.0 * std::log(g.effective_radius / h) + 0.9588;
    return 6.0 * pi * params.liquid.viscosity * g.effective_radius * std::max(shape, 0.0);
  }

  /// Bridge onset (washino) and rupture.
  [[nodiscard]] EventGaps event_gaps(const PairGeometry& g, const PairState* state,
                                     const PairLiquid& liquid) const noexcept {
    const bool bridged = state != nullptr && state->bridge_formed;
    return {interaction_range(g, liquid),
            bridged ? rupture_distance(g, state->bridge_volume) : 0.0};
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
      // The spring part alone bounds the stored elastic energy (provably_bound).
      const NormalForceParts f = law.normal_force_parts(g, m, -g.gap);
      r.contact = f.total();
      state.contact_spring_force = f.spring;
    }
    if (!state.bridge_formed) {
      const double from_i = candidate_share_i(g, liquid.film_i);
      const double from_j = candidate_share_j(g, liquid.film_j);
      bool forms = false;
      if constexpr (Onset == BridgeOnset::first_solid_contact) {
        forms = state.in_contact;
      } else {
        forms = within_rupture_distance(g, from_i + from_j);
      }
      if (forms) form_bridge(state, liquid, from_i, from_j);
    } else if (!within_rupture_distance(g, state.bridge_volume)) {
      rupture_bridge(state, liquid, g.radius_i, g.radius_j);
    }
    if (state.bridge_formed && state.bridge_volume >= min_active_bridge_volume)
      add_bridge_forces(g, state.in_contact, state.bridge_volume, r);
    r.finished = !state.bridge_formed && !state.in_contact;
    return r;
  }

  /// True if the pair can provably never separate past the rupture distance d. Outside
  /// contact only viscous (dissipative) and capillary (attractive) forces act, so leaving from
  /// gap a takes at least the momentum C(a) = int_a^d c(h) dh. A pair still approaching or in
  /// contact must first leave the contact, with a kinetic energy at most its kinetic energy now
  /// plus the elastic energy stored (at most F_spring delta) plus the capillary work on the way
  /// in; if even that momentum is below C(0), it stays (PHYSICS.md §4, "agglomerate").
  [[nodiscard]] bool provably_bound(const PairGeometry& g, const PairState& state,
                                    const PairLiquid& /*liquid*/) const noexcept {
    if (!state.bridge_formed || state.bridge_volume < min_active_bridge_volume) return false;
    const double c = viscous_prefactor(params.liquid.viscosity, g.effective_radius);
    const double h_floor = floor_gap(g);
    const double d = rupture_distance(g, state.bridge_volume);
    const double m = g.effective_mass;
    const double u = g.approach_speed;
    if (g.gap >= d) return false;
    if (g.gap >= 0.0 && u < 0.0) return m * -u < c * nase_phi_integral(g.gap, d, h_floor);
    double energy = 0.5 * m * u * u;
    if (g.gap < 0.0) {
      energy += std::abs(state.contact_spring_force) * -g.gap;
    } else if (params.capillary) {
      energy += 1.1 * capillary_work(g, state.bridge_volume, 0.0, g.gap);  // 10%: quadrature
    }
    return std::sqrt(2.0 * m * energy) < c * nase_phi_integral(0.0, d, h_floor);
  }

  /// Work of the (attractive) capillary force between gaps a < b, Simpson's rule.
  [[nodiscard]] double capillary_work(const PairGeometry& g, double bridge_volume, double a,
                                      double b) const noexcept {
    constexpr int intervals = 32;
    const double step = (b - a) / intervals;
    double work = 0.0;
    PairGeometry at = g;
    for (int k = 0; k <= intervals; ++k) {
      at.gap = a + k * step;
      const double weight = (k == 0 || k == intervals) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
      work += weight * -capillary_force(at, bridge_volume);
    }
    return work * step / 3.0;
  }

  /// The liquid forces of a bridge of volume V (viscous, capillary, tangential viscous), shared
  /// by the pair evaluation and the particle-wall bridge (liquid/wall_liquid.hpp).
  void add_bridge_forces(const PairGeometry& g, bool in_contact, double bridge_volume,
                         PairResponse& r) const noexcept {
    const double h_floor = floor_gap(g);
    r.viscous = viscous_prefactor(params.liquid.viscosity, g.effective_radius) * g.approach_speed *
                nase_phi(in_contact ? h_floor : g.gap, h_floor);
    if (params.capillary) r.capillary = capillary_force(g, bridge_volume);
    r.tangential = g.tangential_velocity * -tangential_damping(g, in_contact);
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
