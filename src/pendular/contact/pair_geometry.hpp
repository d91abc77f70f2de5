#pragma once
// The kinematics of one pair of spheres, computed once per pair per force evaluation and shared
// by every force law of the pair (PHYSICS.md §1).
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

  [[nodiscard]] double overlap() const noexcept { return gap < 0.0 ? -gap : 0.0; }
};

/// Builds the geometry of the pair (i, j) from their centres, velocities, radii and masses.
inline PairGeometry make_pair_geometry(const Vec3& x_i, const Vec3& x_j, const Vec3& v_i,
                                       const Vec3& v_j, double r_i, double r_j, double m_i,
                                       double m_j) noexcept {
  PairGeometry g;
  const Vec3 d = x_j - x_i;
  g.distance = norm(d);
  g.normal = d * (1.0 / g.distance);
  g.gap = g.distance - r_i - r_j;
  g.relative_velocity = v_i - v_j;
  g.approach_speed = dot(g.relative_velocity, g.normal);
  g.radius_i = r_i;
  g.radius_j = r_j;
  const double inverse_radius_sum = 1.0 / (r_i + r_j);  // one division for four quantities
  g.effective_radius = r_i * r_j * inverse_radius_sum;
  g.effective_mass = m_i * m_j / (m_i + m_j);
  g.lever_arm_i = g.distance * r_i * inverse_radius_sum;
  g.lever_arm_j = g.distance * r_j * inverse_radius_sum;
  g.tangential_velocity = g.relative_velocity - g.normal * g.approach_speed;
  return g;
}

/// As above, with the particles' spins entering the sliding velocity.
inline PairGeometry make_pair_geometry(const Vec3& x_i, const Vec3& x_j, const Vec3& v_i,
                                       const Vec3& v_j, const Vec3& w_i, const Vec3& w_j,
                                       double r_i, double r_j, double m_i, double m_j) noexcept {
  PairGeometry g = make_pair_geometry(x_i, x_j, v_i, v_j, r_i, r_j, m_i, m_j);
  g.tangential_velocity += cross(w_i * g.lever_arm_i + w_j * g.lever_arm_j, g.normal);
  return g;
}

}  // namespace pendular
