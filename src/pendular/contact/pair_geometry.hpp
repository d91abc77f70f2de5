#pragma once
// The kinematics of one pair of spheres, computed once per pair per force evaluation and shared
// by every force law of the pair (docs/physics.md §1).
#include <cmath>

#include "pendular/contact/contact_laws.hpp"
#include "pendular/core/vec3.hpp"

namespace pendular {

struct PairGeometry {
  Vec3 normal;            ///< unit vector from particle i to particle j
  double distance = 0.0;  ///< centre distance, m
  double gap = 0.0;       ///< surface separation h = distance - r_i - r_j (negative in overlap)
  double approach_speed = 0.0;  ///< u = (v_i - v_j) . n, positive while the surfaces close
  Vec3 relative_velocity;       ///< v_i - v_j
  /// Sliding velocity of i relative to j at the contact point, normal part removed. The contact
  /// point divides the centre line in the ratio r_i : r_j (lever arms d r/(r_i + r_j)), so that
  /// tangential forces conserve angular momentum exactly at any gap.
  Vec3 tangential_velocity;
  double lever_arm_i = 0.0;  ///< m, from centre i to the contact point
  double lever_arm_j = 0.0;
  double radius_i = 0.0;
  double radius_j = 0.0;
  double effective_radius = 0.0;  ///< r_i r_j / (r_i + r_j)
  double effective_mass = 0.0;    ///< m_i m_j / (m_i + m_j)
  /// While the solids overlap (gap < 0, else 0): sqrt(r_eff delta) and sqrt(sqrt(r_eff delta)
  /// m_eff). The Hertz spring and damping and the Mindlin spring and damping all scale with them,
  /// so one pair of square roots serves the four (set_contact_roots).
  double contact_root = 0.0;
  double contact_root_mass = 0.0;

  [[nodiscard]] double overlap() const noexcept { return gap < 0.0 ? -gap : 0.0; }
};

/// Sets contact_root and contact_root_mass from the gap, radius and mass already in g.
inline void set_contact_roots(PairGeometry& g) noexcept {
  scalar_lanes::set_contact_roots(g);
}

/// Fills g from the centre separation d = x_j - x_i, the velocities, radii and masses, contact
/// roots included (contact/contact_laws.inc, the vector kernels' source too). In place: the pair
/// loop fills a block of geometries, and a returned struct copied into the block costs a
/// store-forwarding stall per field.
inline void fill_pair_geometry(PairGeometry& g, const Vec3& d, const Vec3& v_i, const Vec3& v_j,
                               double r_i, double r_j, double m_i, double m_j) noexcept {
  scalar_lanes::fill_pair_geometry(g, d, v_i, v_j, r_i, r_j, m_i, m_j);
}

/// The spins' part of the sliding velocity at the contact point.
inline void add_spin_sliding(PairGeometry& g, const Vec3& w_i, const Vec3& w_j) noexcept {
  scalar_lanes::add_spin_sliding(g, w_i, w_j);
}

/// Builds the geometry of the pair (i, j) from their centres, velocities, radii and masses.
inline PairGeometry make_pair_geometry(const Vec3& x_i, const Vec3& x_j, const Vec3& v_i,
                                       const Vec3& v_j, double r_i, double r_j, double m_i,
                                       double m_j) noexcept {
  PairGeometry g;
  fill_pair_geometry(g, x_j - x_i, v_i, v_j, r_i, r_j, m_i, m_j);
  return g;
}

/// As above, with the particles' spins entering the sliding velocity.
inline PairGeometry make_pair_geometry(const Vec3& x_i, const Vec3& x_j, const Vec3& v_i,
                                       const Vec3& v_j, const Vec3& w_i, const Vec3& w_j,
                                       double r_i, double r_j, double m_i, double m_j) noexcept {
  PairGeometry g = make_pair_geometry(x_i, x_j, v_i, v_j, r_i, r_j, m_i, m_j);
  add_spin_sliding(g, w_i, w_j);
  return g;
}

}  // namespace pendular
