#pragma once
// Particle-wall liquid for every pair model (docs/scenarios.md "Wet walls"): the wall is a sphere
// of infinite radius and mass, so r_eff = r and m_eff = m, and each model's own functions act on
// the wall pair. Where a formula uses the two radii separately the wall pair is the
// Derjaguin-equivalent pair of two spheres of radius 2r (same local gap profile h + x^2/(2r),
// same r_eff = r): Soulie's sqrt(r_i r_j) = R2 = 2r and the cut-off (S_max - 1)(r_i + r_j) = 4r
// (S_max - 1). The liquid shares take the limit r_j -> infinity of the pair rules instead. The
// wall's film (thickness delta_w) is an unbounded reservoir: it keeps its thickness, and the net
// volume it gives is counted so that films + bridges - net taken from walls is conserved.
#include "pendular/contact/pair_geometry.hpp"
#include "pendular/core/constants.hpp"
#include "pendular/core/pair_state_store.hpp"
#include "pendular/force/pair_response.hpp"
#include "pendular/liquid/davis_models.hpp"
#include "pendular/liquid/dry_model.hpp"
#include "pendular/liquid/nase_models.hpp"

namespace pendular {

/// Liquid history of one particle's link with one wall.
struct WallLiquidState {
  PairState pair;               ///< bridge (easo, washino) and rebound margin (Davis), as a pair's
  double particle_share = 0.0;  ///< m^3 of the bridge that came from the particle's film
};

/// The liquid on both sides of a particle-wall link.
struct WallLiquid {
  double& film;                      ///< m^3 in the particle's film
  double wall_film_thickness = 0.0;  ///< delta_w, m
  double& taken_from_wall;           ///< m^3 net given by the wall's film (an accumulator)
};

/// The wall pair's radii: the equivalent pair of two spheres of radius 2r, r_eff = r, m_eff = m.
inline void set_wall_pair_radii(PairGeometry& g, double radius, double mass) noexcept {
  g.radius_i = 2.0 * radius;
  g.radius_j = 2.0 * radius;
  g.effective_radius = radius;
  g.effective_mass = mass;
}

/// The wall film's cap pi r^2 delta_w: the limit r_j -> infinity of the Easo cap
/// 1/2 V_L,j [1 - sqrt(1 - r_i^2/(r_i + r_j)^2)] with V_L,j = 4 pi r_j^2 delta_w.
inline double wall_cap_volume(double radius, double wall_film_thickness) noexcept {
  return pi * radius * radius * wall_film_thickness;
}

/// Gives a wall bridge back: each side gets what it gave (the proportional pair rule would give
/// everything to the infinite wall).
inline void return_wall_bridge(WallLiquidState& s, WallLiquid& l) noexcept {
  l.film += s.particle_share;
  l.taken_from_wall -= s.pair.bridge_volume - s.particle_share;
  s.pair.bridge_formed = false;
  set_bridge_volume(s.pair, 0.0);
  s.particle_share = 0.0;
}

// --- dry: the solid contact alone (added by the caller) ---

/// Largest gap (m) at which a wall link of this model can exist; beyond it the caller skips the
/// wall without looking up its history.
inline double wall_reach(const DryModel&, double /*radius*/, const WallLiquid&) noexcept {
  return 0.0;
}

/// wall_reach / radius where it depends on the radius alone (dry, easo, washino): the finishing
/// pass screens whole beds with it (engine/flow_simulation.cpp).
inline double wall_reach_per_radius(const DryModel&) noexcept {
  return 0.0;
}

inline PairResponse wall_liquid_response(const DryModel&, const PairGeometry& g,
                                         const PairMaterial&, WallLiquidState&, WallLiquid&,
                                         double /*dt*/) noexcept {
  PairResponse r;
  r.finished = g.gap >= 0.0;
  return r;
}

// --- easo, washino: a bridge to the wall ---

template <BridgeOnset Onset>
double wall_reach_per_radius(const NaseBridgeModel<Onset>& model) noexcept {
  return (model.params().max_separation_ratio - 1.0) * 4.0;  // the cut-off bounds d_rup
}

template <BridgeOnset Onset>
double wall_reach(const NaseBridgeModel<Onset>& model, double radius, const WallLiquid&) noexcept {
  return wall_reach_per_radius(model) * radius;
}

template <BridgeOnset Onset>
PairResponse wall_liquid_response(const NaseBridgeModel<Onset>& model, const PairGeometry& g,
                                  const PairMaterial&, WallLiquidState& s, WallLiquid& l,
                                  double /*dt*/) noexcept {
  PairResponse r;
  PairState& st = s.pair;
  st.in_contact = g.gap < 0.0;
  if (!st.bridge_formed) {
    const double wall_cap = wall_cap_volume(g.effective_radius, l.wall_film_thickness);
    double from_particle = 0.0;
    double from_wall = 0.0;
    bool forms = false;
    if constexpr (Onset == BridgeOnset::first_solid_contact) {
      from_particle = 0.5 * l.film;  // easo_cap_volume(V, r, r_j) as r_j -> infinity
      from_wall = wall_cap;
      forms = st.in_contact;
    } else {
      from_particle = model.candidate_share_i(g, l.film);  // f V_L,i
      from_wall = model.params().bridge_volume_fraction * wall_cap;
      forms = model.within_rupture_distance(g, from_particle + from_wall);
    }
    if (forms) {
      l.film -= from_particle;
      l.taken_from_wall += from_wall;
      st.bridge_formed = true;
      set_bridge_volume(st, from_particle + from_wall);
      s.particle_share = from_particle;
    }
  } else if (!model.within_rupture_distance(g, st.bridge_volume)) {
    return_wall_bridge(s, l);
  }
  if (st.bridge_formed && st.bridge_volume >= min_active_bridge_volume)
    model.add_bridge_forces(g, st, r);
  r.finished = !st.bridge_formed && !st.in_contact;
  return r;
}

// --- davis-og, davis-pgt: lubrication across the particle's and the wall's films ---

/// H = delta_f,i + delta_w; 0 makes the link dry.
inline double wall_film_gap(double radius, const WallLiquid& l) noexcept {
  return film_thickness_of(radius, l.film) + l.wall_film_thickness;
}

template <class ReboundGap>
double wall_reach(const DavisModelBase<ReboundGap>&, double radius, const WallLiquid& l) noexcept {
  return wall_film_gap(radius, l);
}

/// The rebound impulse (1 + e_d) m u acts on the particle alone (the wall's mass is infinite).
template <class ReboundGap>
PairResponse wall_liquid_response(const DavisModelBase<ReboundGap>& model, const PairGeometry& g,
                                  const PairMaterial& m, WallLiquidState& s, WallLiquid& l,
                                  double dt) noexcept {
  return model.film_response(g, m, s.pair, wall_film_gap(g.effective_radius, l), dt);
}

}  // namespace pendular
