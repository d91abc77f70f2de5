#pragma once
// What a pair model returns for one pair: the normal force split by physical origin, so that
// trajectories can report each part, and whether the pair's history can be dropped.
#include <array>
#include <cstddef>
#include <vector>

#include "pendular/contact/pair_geometry.hpp"

namespace pendular {

struct PairResponse {
  double contact = 0.0;    ///< N, solid contact (repulsive positive)
  double viscous = 0.0;    ///< N, lubrication / viscous force (repulsive positive)
  double capillary = 0.0;  ///< N, capillary force (attractive, so normally negative)
  Vec3 tangential;         ///< N, tangential force on particle i (j gets the opposite)
  double impulse = 0.0;    ///< N s along the normal (repulsive positive): a hard-sphere rebound
  double impulse_lead_time = 0.0;  ///< s between the impulse and the end of the step
  bool finished = false;           ///< the pair no longer interacts; its history may be dropped

  [[nodiscard]] double normal_total() const noexcept { return contact + viscous + capillary; }
};

/// Gaps (m) at which a pair model's force changes character (bridge onset and rupture, film
/// edge, rebound gap); 0 for none. Adaptive stepping crosses them at the base step.
using EventGaps = std::array<double, 4>;

/// One evaluated pair, for observers such as the collision trajectory.
struct PairRecord {
  std::size_t i = 0;
  std::size_t j = 0;
  PairGeometry geometry;
  PairResponse response;
};

/// Optional per-step log the pair loop fills when given one (two-body experiments, tests).
using PairLog = std::vector<PairRecord>;

}  // namespace pendular
