#pragma once
// Few-body set-ups for scenarios, placed exactly rather than packed: a chain of equal spheres on
// a line struck by its first sphere (the multi-body Stokes' cradle, Donahue et al. 2010), and a
// pair meeting at a given impact angle (oblique collisions). Pure geometry, like insertion.hpp.
#include <cstddef>
#include <vector>

#include "pendular/core/vec3.hpp"

namespace pendular {

struct PlacedSphere {
  Vec3 position;  ///< m
  double radius = 0.0;
  Vec3 velocity;  ///< m/s
};

/// Sphere 1 (the striker) moving along `axis` at `striker_speed` towards spheres 2..count at
/// rest. Spheres 2..count are `target_gap` apart (surface to surface), the striker
/// `striker_gap` before sphere 2; sphere 2's centre is at `origin`.
struct ChainLayout {
  std::size_t count = 3;
  double radius = 0.0;
  Vec3 origin;
  Vec3 axis{1.0, 0.0, 0.0};  ///< unit
  double striker_gap = 0.0;
  double target_gap = 0.0;
  double striker_speed = 0.0;
};

/// Sphere 1 moving along `axis` at `impact_speed` towards sphere 2 (at rest, centre `origin`),
/// offset sideways along `lateral` so that its line of motion passes sphere 2's centre at
/// b = (r_1 + r_2) sin(impact_angle): the angle between the relative velocity and the line of
/// centres at first contact. It starts with its surface `start_gap` from sphere 2's.
struct PairLayout {
  double radius = 0.0;
  Vec3 origin;
  Vec3 axis{1.0, 0.0, 0.0};     ///< unit
  Vec3 lateral{0.0, 1.0, 0.0};  ///< unit, perpendicular to axis
  double start_gap = 0.0;
  double impact_angle = 0.0;  ///< rad, in [0, pi/2)
  double impact_speed = 0.0;
};

std::vector<PlacedSphere> chain_spheres(const ChainLayout& c);
std::vector<PlacedSphere> oblique_pair_spheres(const PairLayout& p);

}  // namespace pendular
