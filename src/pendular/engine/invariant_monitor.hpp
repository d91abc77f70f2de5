#pragma once
// Run-time invariants (`--check`): every N steps the monitor verifies that the state is finite,
// that the total momentum and the total liquid (films + bridges) are what they were at the start,
// and that the kinetic energy has not blown up. A passing check keeps a copy of the state; a
// failing one writes that last good state to a file and stops the run with the step, the time,
// the particle ids involved and what was violated.
#include <cstdint>
#include <filesystem>

#include "pendular/core/particle_store.hpp"
#include "pendular/core/vec3.hpp"

namespace pendular {

class Simulation;

struct InvariantOptions {
  std::uint64_t every = 1000;        ///< steps between checks
  bool closed_system = true;         ///< no external forces: momentum must be conserved
  double momentum_tolerance = 1e-9;  ///< relative to the sum of |m v| at the start
  double liquid_tolerance = 1e-12;   ///< relative to the total liquid at the start
  double blowup_factor = 100.0;      ///< kinetic energy above this multiple of the start's
  std::filesystem::path dump = "pendular-last-good-state.csv";
};

class InvariantMonitor {
 public:
  InvariantMonitor(const Simulation& sim, InvariantOptions options);

  /// Checks if this step is due; throws RuntimeFailure (after writing the dump) on a violation.
  void after_step(const Simulation& sim);
  /// Checks now, whatever the step.
  void check(const Simulation& sim);

  [[nodiscard]] std::uint64_t checks_done() const noexcept { return checks_; }

 private:
  [[noreturn]] void fail(const Simulation& sim, const std::string& what,
                         const std::string& ids) const;

  InvariantOptions options_;
  Vec3 momentum0_;
  double momentum_scale_ = 0.0;
  double liquid0_ = 0.0;
  double kinetic0_ = 0.0;
  ParticleStore last_good_;
  std::uint64_t last_good_step_ = 0;
  double last_good_time_ = 0.0;
  std::uint64_t checks_ = 0;
};

/// Total liquid in films and bridges (m^3).
double total_liquid(const Simulation& sim);

}  // namespace pendular
