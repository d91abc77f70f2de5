#pragma once
// The kinematics of one pair of spheres, computed once per pair per force evaluation and shared
// by every force law of the pair (PHYSICS.md §1).
#include <cmath>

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
  if (g.gap < 0.0) {
    g.contact_root = std::sqrt(g.effective_radius * -g.gap);
    g.contact_root_mass = std::sqrt(g.contact_root * g.effective_mass);
  } else {
    g.contact_root = 0.0;
    g.contact_root_mass = 0.0;
  }
}

/// 1 / (|d| (r_i + r_j)(m_i + m_j)): one division for the three reciprocals the geometry needs
/// (the divider is the pair loop's narrowest unit; the product stays far inside the double range
/// for any grain).
inline double inverse_distance_radius_mass(double distance, double radius_sum,
                                           double mass_sum) noexcept {
  return 1.0 / (distance * radius_sum * mass_sum);
}

/// The geometry from the centre separation d = x_j - x_i, its length and
/// inverse_distance_radius_mass(); the contact roots are left to the caller (set_contact_roots).
/// The pair loop computes the square root and the division for several pairs at once.
inline PairGeometry pair_geometry_from_separation(const Vec3& d, double distance,
                                                  double inverse_product, const Vec3& v_i,
                                                  const Vec3& v_j, double r_i, double r_j,
                                                  double m_i, double m_j) noexcept {
  PairGeometry g;
  g.distance = distance;
  const double radius_sum = r_i + r_j;
  const double mass_sum = m_i + m_j;
  const double inverse_radius_sum = inverse_product * distance * mass_sum;
  g.normal = d * (inverse_product * radius_sum * mass_sum);
  g.gap = distance - r_i - r_j;
  g.relative_velocity = v_i - v_j;
  g.approach_speed = dot(g.relative_velocity, g.normal);
  g.radius_i = r_i;
  g.radius_j = r_j;
  g.effective_radius = r_i * r_j * inverse_radius_sum;
  g.effective_mass = m_i * m_j * (inverse_product * distance * radius_sum);
  g.lever_arm_i = distance * r_i * inverse_radius_sum;
  g.lever_arm_j = distance * r_j * inverse_radius_sum;
  g.tangential_velocity = g.relative_velocity - g.normal * g.approach_speed;
  return g;
}

/// The spins' part of the sliding velocity at the contact point.
inline void add_spin_sliding(PairGeometry& g, const Vec3& w_i, const Vec3& w_j) noexcept {
  g.tangential_velocity += cross(w_i * g.lever_arm_i + w_j * g.lever_arm_j, g.normal);
}

/// Builds the geometry of the pair (i, j) from their centres, velocities, radii and masses.
inline PairGeometry make_pair_geometry(const Vec3& x_i, const Vec3& x_j, const Vec3& v_i,
                                       const Vec3& v_j, double r_i, double r_j, double m_i,
                                       double m_j) noexcept {
  const Vec3 d = x_j - x_i;
  const double distance = norm(d);
  PairGeometry g = pair_geometry_from_separation(
      d, distance, inverse_distance_radius_mass(distance, r_i + r_j, m_i + m_j), v_i, v_j, r_i, r_j,
      m_i, m_j);
  set_contact_roots(g);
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
