#pragma once
// The state checks that `run` makes every few steps whatever the options (--force included): every
// position, velocity and spin finite, and no particle faster than the speed that the scenario's
// energy sources could give it. A time step too long for the contacts, or a bad input that got
// through, shows as a blow-up within a few steps; without the checks the run would go on writing
// NaN frames or particles at 1e9 m/s and exit 0.
#include <cstdint>

#include "pendular/engine/flow_simulation.hpp"
#include "pendular/scenario/scenario_spec.hpp"

namespace pendular {

/// A bound on every particle's speed (m/s) over the run: 4x the sum of the fastest initial
/// particle, the fastest wall surface, the speed of a fall through the domain along gravity (or of
/// falling for the whole run where the domain wraps along gravity), the speed that the
/// capillary energy of a dozen bridges could give the lightest particle, and the speed that the
/// elastic energy stored in the initial overlaps could give it. The factor covers the
/// transfers of energy between particles (a stack of spheres dropped together sends the top one
/// off at 3x its fall speed).
[[nodiscard]] double speed_bound(const ScenarioSpec& spec, const FlowSimulation& sim);

class RunGuard {
 public:
  /// Steps between checks; `run` also checks before writing any output.
  static constexpr std::uint64_t every = 64;

  RunGuard(const ScenarioSpec& spec, const FlowSimulation& sim);

  /// Throws RuntimeFailure naming the step, time, particle id and what was violated.
  void check(const FlowSimulation& sim) const;

  [[nodiscard]] double bound() const noexcept { return bound_; }

 private:
  double bound_ = 0.0;
  Domain domain_;
  std::string scenario_;
  double time_step_ = 0.0;
};

}  // namespace pendular
