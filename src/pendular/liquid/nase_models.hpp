#pragma once
// The LIGGGHTS wet models with the Nase lubrication force floored at S_min r_eff and a solid
// contact that makes the rebound (PHYSICS.md §3.1, §3.2):
//   easo    - the bridge forms at the first solid contact (no liquid force before it),
//             Soulie capillary force by default, each particle gives its film cap;
//   washino - the bridge is present whenever the gap is inside the rupture distance, on approach
//             too; Rabinovich capillary force by default; each particle gives a fraction f of its
//             film. `model.capillary_law` selects another law (docs/capillary-laws.md).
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
  CapillaryLaw capillary_law = CapillaryLaw::model_default;  ///< model_default: the model's own
};

enum class BridgeOnset { first_solid_contact, within_rupture_distance };

/// Common body of easo and washino; `Onset` and the capillary law are what differ. The
/// parameters are set at construction or through set_params, which also derives the constants
/// the pair loop would otherwise recompute for every bridge (trigonometric functions of the
/// contact angle, the logarithm at the lubrication floor).
template <BridgeOnset Onset>
class NaseBridgeModel {
 public:
  NaseBridgeModel() { set_params({}); }
  // Implicit, so that EasoModel{{params}} builds one.
  NaseBridgeModel(const NaseParameters& p) { set_params(p); }

  [[nodiscard]] const NaseParameters& params() const noexcept { return params_; }
  void set_params(const NaseParameters& p) noexcept {
    params_ = p;
    cos_contact_angle_ = std::cos(p.liquid.contact_angle);
    sin_contact_angle_ = std::sin(p.liquid.contact_angle);
    // 8/15 ln(r_eff/h) + 0.9588 at h = S_min r_eff, clamped as tangential_damping.
    floor_tangential_shape_ = tangential_shape(1.0, p.min_separation_ratio);
    inverse_min_separation_ratio_ = 1.0 / p.min_separation_ratio;
  }

  [[nodiscard]] double rupture_distance(const PairGeometry& g,
                                        double bridge_volume) const noexcept {
    return std::min(lian_rupture_distance(bridge_volume, params_.liquid.contact_angle),
                    (params_.max_separation_ratio - 1.0) * (g.radius_i + g.radius_j));
  }

  /// gap < rupture_distance(g, V) without the cube root: (1 + theta/2)^3 V against gap^3, as the
  /// pair loop asks this of every bridge every step.
  [[nodiscard]] bool within_rupture_distance(const PairGeometry& g,
                                             double bridge_volume) const noexcept {
    if (g.gap >= (params_.max_separation_ratio - 1.0) * (g.radius_i + g.radius_j)) return false;
    if (g.gap <= 0.0) return true;
    const double s = 1.0 + 0.5 * params_.liquid.contact_angle;
    return g.gap * g.gap * g.gap < s * s * s * bridge_volume;
  }

  /// A bound on the gap below which a pair without a bridge starts one while no film holds more
  /// than `largest_film` (m^3): 0 for easo (contact); for washino the rupture distance of the
  /// largest bridge the films could give, with a relative margin of 1e-9 over the rounding of
  /// this bound and of the pair loop's distance test. The pair loop skips pairs without
  /// history beyond it before their geometry.
  [[nodiscard]] double onset_reach(double largest_film) const noexcept {
    if constexpr (Onset == BridgeOnset::first_solid_contact) {
      return 0.0;
    } else {
      const double largest_bridge = 2.0 * params_.bridge_volume_fraction * largest_film;
      return lian_rupture_distance(largest_bridge, params_.liquid.contact_angle) * (1.0 + 1e-9);
    }
  }

  /// Bridge volume a new bridge would take from the two films.
  [[nodiscard]] double candidate_share_i(const PairGeometry& g, double film_i) const noexcept {
    if constexpr (Onset == BridgeOnset::first_solid_contact) {
      return easo_cap_volume(film_i, g.radius_i, g.radius_j);
    } else {
      return params_.bridge_volume_fraction * film_i;
    }
  }
  [[nodiscard]] double candidate_share_j(const PairGeometry& g, double film_j) const noexcept {
    if constexpr (Onset == BridgeOnset::first_solid_contact) {
      return easo_cap_volume(film_j, g.radius_j, g.radius_i);
    } else {
      return params_.bridge_volume_fraction * film_j;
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
    // At the floor (every contact, and any gap below S_min r_eff) the shape is a constant.
    double shape = floor_tangential_shape_;
    if (!in_contact && g.gap > h_floor) shape = tangential_shape(g.effective_radius, g.gap);
    return 6.0 * pi * params_.liquid.viscosity * g.effective_radius * shape;
  }

  /// 8/15 ln(r_eff/h) + 0.9588, clamped at zero: tangential_damping's factor at gap h.
  [[nodiscard]] static double tangential_shape(double effective_radius, double gap) noexcept {
    return std::max(8.0 / 15.0 * std::log(effective_radius / gap) + 0.9588, 0.0);
  }

  // The constants set_params derives, for the vectorised kernel (nase_contact_simd.hpp), which
  // restates add_bridge_forces lane by lane.
  [[nodiscard]] double floor_tangential_shape() const noexcept { return floor_tangential_shape_; }
  [[nodiscard]] double inverse_min_separation_ratio() const noexcept {
    return inverse_min_separation_ratio_;
  }
  [[nodiscard]] double cos_contact_angle() const noexcept { return cos_contact_angle_; }
  [[nodiscard]] double sin_contact_angle() const noexcept { return sin_contact_angle_; }

  /// Bridge onset (washino) and rupture.
  [[nodiscard]] EventGaps event_gaps(const PairGeometry& g, const PairState* state,
                                     const PairLiquid& liquid) const noexcept {
    const bool bridged = state != nullptr && state->bridge_formed;
    return {interaction_range(g, liquid),
            bridged ? rupture_distance(g, state->bridge_volume) : 0.0};
  }

  /// The law in force: the configured one, or the model's own (Soulie for easo, Rabinovich for
  /// washino, as LIGGGHTS).
  [[nodiscard]] CapillaryLaw capillary_law() const noexcept {
    if (params_.capillary_law != CapillaryLaw::model_default) return params_.capillary_law;
    return Onset == BridgeOnset::first_solid_contact ? CapillaryLaw::soulie
                                                     : CapillaryLaw::rabinovich;
  }

  /// A switch, not a virtual call: the law is the same for every pair, so the branch predicts.
  [[nodiscard]] double capillary_force(const PairGeometry& g, double bridge_volume) const noexcept {
    const LiquidProperties& l = params_.liquid;
    switch (capillary_law()) {
      case CapillaryLaw::willett:
        return willett_capillary_force(g.gap, g.effective_radius, bridge_volume, l.surface_tension,
                                       l.contact_angle);
      case CapillaryLaw::lian_seville:
        return lian_seville_capillary_force(g.gap, g.effective_radius, bridge_volume,
                                            l.surface_tension, l.contact_angle);
      case CapillaryLaw::rabinovich:
        if (g.gap > 0.0) {  // the contact angle's cosine and sine once per model
          return rabinovich_capillary_force_apart(g.gap, g.effective_radius, bridge_volume,
                                                  l.surface_tension, cos_contact_angle_,
                                                  sin_contact_angle_);
        }
        return rabinovich_capillary_force(g.gap, g.effective_radius, bridge_volume,
                                          l.surface_tension, l.contact_angle);
      case CapillaryLaw::soulie:
      case CapillaryLaw::model_default:
        break;
    }
    return soulie_capillary_force(g.gap, g.radius_i, g.radius_j, bridge_volume, l.surface_tension,
                                  l.contact_angle);
  }

  /// Viscous damping coefficient c(h) = 6 pi mu r_eff^2 / max(h, S_min r_eff).
  [[nodiscard]] double floor_gap(const PairGeometry& g) const noexcept {
    return params_.min_separation_ratio * g.effective_radius;
  }

  template <ContactLaw Law>
  [[nodiscard]] PairResponse evaluate(const Law& law, const PairGeometry& g, const PairMaterial& m,
                                      PairState& state, PairLiquid& liquid,
                                      double /*dt*/) const noexcept {
    PairResponse r;
    state.in_contact = g.gap < 0.0;
    if (state.in_contact) {
      state.ever_touched = true;
      r.contact = law.normal_force(g, m);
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
      add_bridge_forces(g, state, r);
    r.finished = !state.bridge_formed && !state.in_contact;
    return r;
  }

  /// The same as `gap < interaction_range(g, liquid)`, without washino's cube root: the pair
  /// loop asks it of every candidate pair without history in every step.
  [[nodiscard]] bool within_interaction_range(const PairGeometry& g,
                                              const PairLiquid& liquid) const noexcept {
    if constexpr (Onset == BridgeOnset::first_solid_contact) {
      return g.gap < 0.0;
    } else {
      const double v = candidate_share_i(g, liquid.film_i) + candidate_share_j(g, liquid.film_j);
      return v > 0.0 ? within_rupture_distance(g, v) : g.gap < 0.0;
    }
  }

  /// True if the pair can provably never separate past the rupture distance d. Outside
  /// contact only viscous (dissipative) and capillary (attractive) forces act, so leaving from
  /// gap a takes at least the momentum C(a) = int_a^d c(h) dh. A pair still approaching or in
  /// contact must first leave the contact, with a kinetic energy at most its kinetic energy now
  /// plus the elastic energy stored (at most F_spring delta, `contact_spring_force` being the
  /// elastic part of the solid contact force now) plus the capillary work on the way in; if even
  /// that momentum is below C(0), it stays (PHYSICS.md §4, "agglomerate").
  [[nodiscard]] bool provably_bound(const PairGeometry& g, const PairState& state,
                                    const PairLiquid& /*liquid*/,
                                    double contact_spring_force) const noexcept {
    if (!state.bridge_formed || state.bridge_volume < min_active_bridge_volume) return false;
    const double c = viscous_prefactor(params_.liquid.viscosity, g.effective_radius);
    const double h_floor = floor_gap(g);
    const double d = rupture_distance(g, state.bridge_volume);
    const double m = g.effective_mass;
    const double u = g.approach_speed;
    if (g.gap >= d) return false;
    if (g.gap >= 0.0 && u < 0.0) return m * -u < c * nase_phi_integral(g.gap, d, h_floor);
    double energy = 0.5 * m * u * u;
    if (g.gap < 0.0) {
      energy += std::abs(contact_spring_force) * -g.gap;
    } else if (params_.capillary) {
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

  /// What the capillary force in overlap (gap <= 0) needs of the bridge volume: the force
  /// itself for the laws that hold their gap-0 value there, sqrt(pi r_eff / (2 V)) for
  /// Rabinovich's linear overlap branch. Kept per bridge in the pair state.
  [[nodiscard]] double capillary_overlap_term(const PairGeometry& g,
                                              double bridge_volume) const noexcept {
    if (capillary_law() == CapillaryLaw::rabinovich)
      return std::sqrt(pi * g.effective_radius / (2.0 * bridge_volume));
    PairGeometry at_contact = g;
    at_contact.gap = 0.0;
    return capillary_force(at_contact, bridge_volume);
  }

  /// capillary_force(g, state.bridge_volume), bit for bit, with the volume term of the overlap
  /// branch computed once per bridge volume (a settled bed's bridges are mostly in contact, where
  /// this leaves no transcendental function per step).
  [[nodiscard]] double capillary_force(const PairGeometry& g, PairState& state) const noexcept {
    if (g.gap > 0.0) return capillary_force(g, state.bridge_volume);
    if (!state.capillary_term_cached) {
      state.capillary_overlap_term = capillary_overlap_term(g, state.bridge_volume);
      state.capillary_term_cached = true;
    }
    if (capillary_law() != CapillaryLaw::rabinovich) return state.capillary_overlap_term;
    const double scale = -2.0 * pi * g.effective_radius * params_.liquid.surface_tension;
    return scale * cos_contact_angle_ * (1.0 - g.gap * state.capillary_overlap_term);
  }

  /// The liquid forces of the bridge in `state` (viscous, capillary, tangential viscous), shared
  /// by the pair evaluation and the particle-wall bridge (liquid/wall_liquid.hpp).
  void add_bridge_forces(const PairGeometry& g, PairState& state, PairResponse& r) const noexcept {
    const double h_floor = floor_gap(g);
    const double mu = params_.liquid.viscosity;
    if (!state.in_contact && g.gap > h_floor) {
      r.viscous =
          viscous_prefactor(mu, g.effective_radius) * g.approach_speed * nase_phi(g.gap, h_floor);
    } else {  // 6 pi mu r_eff^2 u / (S_min r_eff), without a division
      r.viscous =
          6.0 * pi * mu * g.effective_radius * g.approach_speed * inverse_min_separation_ratio_;
    }
    if (params_.capillary) r.capillary = capillary_force(g, state);
    r.tangential = g.tangential_velocity * -tangential_damping(g, state.in_contact);
  }

 private:
  NaseParameters params_;
  double cos_contact_angle_ = 1.0;
  double sin_contact_angle_ = 0.0;
  double floor_tangential_shape_ = 0.0;
  double inverse_min_separation_ratio_ = 1.0;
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
