#include "pendular/scenario/few_body_layout.hpp"

#include <cmath>

namespace pendular {

std::vector<PlacedSphere> chain_spheres(const ChainLayout& c) {
  std::vector<PlacedSphere> spheres;
  const double pitch = 2.0 * c.radius;
  spheres.push_back(
      {c.origin - c.axis * (pitch + c.striker_gap), c.radius, c.axis * c.striker_speed});
  for (std::size_t k = 0; k + 1 < c.count; ++k) {
    spheres.push_back(
        {c.origin + c.axis * (static_cast<double>(k) * (pitch + c.target_gap)), c.radius, Vec3{}});
  }
  return spheres;
}

std::vector<PlacedSphere> oblique_pair_spheres(const PairLayout& p) {
  const double contact = 2.0 * p.radius;
  const double offset = contact * std::sin(p.impact_angle);
  const double start = contact + p.start_gap;
  // Centre distance `start` at the start, with the lateral offset `offset` held constant.
  const double behind = std::sqrt(start * start - offset * offset);
  return {{p.origin - p.axis * behind + p.lateral * offset, p.radius, p.axis * p.impact_speed},
          {p.origin, p.radius, Vec3{}}};
}

}  // namespace pendular
