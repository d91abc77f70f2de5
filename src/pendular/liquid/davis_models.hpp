#pragma once
// The Davis models (PHYSICS.md §3.3, §3.4): finite-film lubrication
// F = 6 pi mu r_eff^2 u (1 - h/H)^2 / h while the films overlap (0 < h < H = h_f), and a
// hard-sphere rebound with the dry restitution once the gap reaches h_min. The rebound instant is
// located inside the step by interpolation and applied as an impulse there (PairResponse::impulse),
// so the result does not depend on the time step.
//   davis-og  - h_min fixed: min_gap_ratio x H, or an absolute min_gap;
//   davis-pgt - h_min = h_g(u) = sqrt(3 mu r_eff u / P_GT), the glass-transition gap.
#include <algorithm>
#include <cmath>
#include <string_view>

#include "pendular/contact/contact_law.hpp"
#include "pendular/core/pair_state_store.hpp"
#include "pendular/force/pair_response.hpp"
#include "pendular/liquid/film.hpp"
#include "pendular/liquid/liquid_properties.hpp"
#include "pendular/liquid/pair_liquid.hpp"
#include "pendular/liquid/viscous.hpp"

namespace pendular {

/// Film thickness of a sphere of radius r holding `film_volume` of liquid.
inline double film_thickness_of(double radius, double film_volume) noexcept {
  return film_thickness_from_liquid_content(radius, film_volume / sphere_volume(radius));
}

/// davis-og: h_min = ratio x H, or a fixed absolute gap when `min_gap` > 0.
struct FixedReboundGap {
  double min_gap_ratio = 0.2;
  double min_gap = 0.0;  ///< m; 0 means "use the ratio"
  [[nodiscard]] double at(double film_gap, double /*u*/, const LiquidProperties&,
                          double /*r_eff*/) const noexcept {
    return min_gap > 0.0 ? min_gap : min_gap_ratio * film_gap;
  }
};

/// davis-pgt: h_g = sqrt(3 mu r_eff u / P_GT), where the peak lubrication pressure reaches P_GT.
struct GlassTransitionReboundGap {
  double glass_transition_pressure = 5e6;  ///< Pa
  [[nodiscard]] double at(double /*film_gap*/, double u, const LiquidProperties& l,
                          double r_eff) const noexcept {
    return std::sqrt(3.0 * l.viscosity * r_eff * std::max(u, 0.0) / glass_transition_pressure);
  }
};

template <class ReboundGap>
struct DavisModelBase {
  LiquidProperties liquid;
  ReboundGap rebound_gap;

  [[nodiscard]] static double film_gap(const PairGeometry& g, const PairLiquid& l) noexcept {
    return film_thickness_of(g.radius_i, l.film_i) + film_thickness_of(g.radius_j, l.film_j);
  }

  [[nodiscard]] double interaction_range(const PairGeometry& g,
                                         const PairLiquid& l) const noexcept {
    return film_gap(g, l);
  }

  /// The film edge H and the rebound gap h_min(u).
  [[nodiscard]] EventGaps event_gaps(const PairGeometry& g, const PairState*,
                                     const PairLiquid& l) const noexcept {
    const double film = film_gap(g, l);
    return {film, rebound_gap.at(film, g.approach_speed, liquid, g.effective_radius)};
  }

  template <ContactLaw Law>
  [[nodiscard]] PairResponse evaluate(const Law& /*law*/, const PairGeometry& g,
                                      const PairMaterial& m, PairState& state, PairLiquid& l,
                                      double dt) const noexcept {
    return film_response(g, m, state, film_gap(g, l), dt);
  }

  /// True if the pair can never reach the rebound gap (approaching) or the film edge H
  /// (separating): the lubrication force is the only force, and crossing gaps a..b takes the
  /// momentum int c(h) dh. For davis-pgt h_g only shrinks as the pair slows, so the current h_g
  /// is an upper bound of the gap it must reach.
  [[nodiscard]] bool provably_bound(const PairGeometry& g, const PairState&, const PairLiquid& l,
                                    double /*contact_spring_force*/) const noexcept {
    const double film = film_gap(g, l);
    if (film <= 0.0 || g.gap >= film || g.gap <= 0.0) return false;
    const double c = viscous_prefactor(liquid.viscosity, g.effective_radius);
    const double u = g.approach_speed;
    const double momentum = g.effective_mass * std::abs(u);
    if (u > 0.0) {
      const double h_min = rebound_gap.at(film, u, liquid, g.effective_radius);
      return h_min < g.gap && momentum < c * davis_phi_integral(h_min, g.gap, film);
    }
    return momentum < c * davis_phi_integral(g.gap, film, film);
  }

  /// Lubrication and rebound across a film gap H = `film` (the two films' thicknesses), shared
  /// by the pair evaluation and the particle-wall film (liquid/wall_liquid.hpp).
  [[nodiscard]] PairResponse film_response(const PairGeometry& g, const PairMaterial& m,
                                           PairState& state, double film,
                                           double dt) const noexcept {
    PairResponse r;
    if (film <= 0.0 || g.gap >= film) {
      r.finished = true;
      return r;
    }
    const double c = viscous_prefactor(liquid.viscosity, g.effective_radius);
    const double u = g.approach_speed;
    // The rebound cannot precede the films' touching: if h_g(u) >= H it fires at h = H.
    const double h_min = std::min(rebound_gap.at(film, u, liquid, g.effective_radius), film);
    const double margin = g.gap - h_min;
    if (u > 0.0 && margin <= 0.0) {
      // Fraction of the step after the crossing of h = h_min(u), linear in the margin. On the
      // first evaluation of an encounter the gap at the start of the step is gap + u dt.
      const double before =
          state.has_previous_margin ? state.previous_margin : g.gap + u * dt - h_min;
      const double elapsed = before > 0.0 ? before / (before - margin) : 1.0;
      const double remaining = std::clamp(1.0 - elapsed, 0.0, 1.0);
      const double u_after = -m.restitution * u;
      r.impulse = (1.0 + m.restitution) * g.effective_mass * u;
      r.impulse_lead_time = remaining * dt;
      state.rebounded = true;
      // The force of this step acts on the pair as it leaves h_min at its new speed.
      const double gap_after = std::max(h_min, 1e-3 * film) - u_after * remaining * dt;
      r.viscous = c * u_after * davis_phi(gap_after, film);
      state.previous_margin = gap_after - h_min;
    } else {
      r.viscous = c * u * davis_phi(std::max(g.gap, 1e-3 * film), film);
      state.previous_margin = margin;
    }
    state.has_previous_margin = true;
    return r;
  }
};

struct DavisOgModel : DavisModelBase<FixedReboundGap> {
  static constexpr std::string_view name = "davis-og";
  static constexpr std::string_view summary =
      "Davis, Serayssol & Hinch: finite-film lubrication, hard-sphere rebound at a fixed h_min";
};

struct DavisPgtModel : DavisModelBase<GlassTransitionReboundGap> {
  static constexpr std::string_view name = "davis-pgt";
  static constexpr std::string_view summary =
      "Davis (2019): finite-film lubrication, rebound at the glass-transition gap h_g(u)";
};

}  // namespace pendular
