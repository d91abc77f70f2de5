#pragma once
// Particle-wall liquid for every pair model (docs/scenarios.md "Wet walls"): the wall is a sphere
// of infinite radius and mass, so r_eff = r and m_eff = m, and the model's parts act on the wall
// pair (ComposedModel::wall_response). Where a formula uses the two radii separately the wall
// pair is the Derjaguin-equivalent pair of two spheres of radius 2r (same local gap profile
// h + x^2/(2r), same r_eff = r): Soulie's sqrt(r_i r_j) = R2 = 2r and the cut-off
// (S_max - 1)(r_i + r_j) = 4r (S_max - 1). The liquid shares take the limit r_j -> infinity of
// the pair rules instead. The wall's film (thickness delta_w) is an unbounded reservoir: it keeps
// its thickness, and the net volume it gives is counted so that films + bridges - net taken from
// walls is conserved.
#include "pendular/contact/pair_geometry.hpp"
#include "pendular/contact/pair_response.hpp"
#include "pendular/liquid/composed_model.hpp"

namespace pendular {

/// The wall pair's radii: the equivalent pair of two spheres of radius 2r, r_eff = r, m_eff = m.
inline void set_wall_pair_radii(PairGeometry& g, double radius, double mass) noexcept {
  g.radius_i = 2.0 * radius;
  g.radius_j = 2.0 * radius;
  g.effective_radius = radius;
  g.effective_mass = mass;
}

/// The position part of a particle-wall pair's geometry (the velocities are the caller's): a
/// particle of radius r and mass m at `gap` from the wall, `normal` pointing to the wall; the
/// contact point lies one radius from the centre.
inline PairGeometry wall_pair_geometry(const Vec3& normal, double gap, double radius,
                                       double mass) noexcept {
  PairGeometry g;
  g.normal = normal;
  g.gap = gap;
  g.distance = radius + gap;
  set_wall_pair_radii(g, radius, mass);
  set_contact_roots(g);
  g.lever_arm_i = radius;
  return g;
}

/// Largest gap (m) at which a wall link of this model can exist; beyond it the caller skips the
/// wall without looking up its history.
template <class Model>
double wall_reach(const Model& model, double radius, const WallLiquid& l) noexcept {
  return model.wall_reach(radius, l);
}

template <class Model>
PairResponse wall_liquid_response(const Model& model, const PairGeometry& g, const PairMaterial& m,
                                  WallLiquidState& s, WallLiquid& l, double dt) noexcept {
  return model.wall_response(g, m, s, l, dt);
}

}  // namespace pendular
