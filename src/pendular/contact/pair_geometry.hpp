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
  g.effective_radius = r_i * r_j / (r_i + r_j);
  g.effective_mass = m_i * m_j / (m_i + m_j);
  return g;
}

}  // namespace pendular
