#pragma once
// Time-step control for a pair far from its events. Between events (film touch, bridge onset and
// rupture, solid contact) the pair forces of the wet models vary on the scale of the gap and of
// the viscous time m/c, both far longer than the solid-contact step. The step is chosen so that
// in one step the pair covers at most `tolerance` of the distance to its nearest event gap and
// its approach speed changes by at most `tolerance` of itself; in solid contact, or close to an
// event, it falls back to the base step. Events are then crossed at the base step, so their
// timing keeps its base-step accuracy.
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>

namespace pendular {

struct AdaptiveStepPolicy {
  double base_step = 1e-7;  ///< s, the step that resolves solid contact (run.time_step)
  double max_step = 1e-5;   ///< s, upper bound (run.max_time_step)
  double tolerance = 0.02;  ///< fraction of the distance to an event / of the speed per step
};

/// The step for a pair at `gap` (m) closing at `approach_speed` (m/s) with relative
/// acceleration `acceleration` (m/s^2), given the gaps at which its forces change character.
inline double adaptive_pair_step(const AdaptiveStepPolicy& policy, double gap,
                                 double approach_speed, double acceleration,
                                 std::initializer_list<double> event_gaps) noexcept {
  if (gap <= 0.0) return policy.base_step;
  double distance = gap;  // solid contact is always an event
  for (double e : event_gaps) {
    if (e > 0.0) distance = std::min(distance, std::abs(gap - e));
  }
  const double speed = std::abs(approach_speed);
  const double accel = std::abs(acceleration);
  // Time to cover the distance with the current speed and acceleration (either may be zero).
  const double reach_speed = speed + std::sqrt(accel * distance);
  double step = reach_speed > 0.0 ? policy.tolerance * distance / reach_speed
                                  : std::numeric_limits<double>::infinity();
  if (accel > 0.0 && speed > 0.0) step = std::min(step, policy.tolerance * speed / accel);
  return std::clamp(step, policy.base_step, std::max(policy.base_step, policy.max_step));
}

}  // namespace pendular
