#pragma once
// The engine: particles, pair history, materials and the chosen models, advanced by
// velocity-Verlet. Every experiment (two-sphere collision, later many-particle scenarios) drives
// this one class.
#include <cstdint>
#include <vector>

#include "pendular/contact/contact_law.hpp"
#include "pendular/contact/material.hpp"
#include "pendular/contact/pair_response.hpp"
#include "pendular/core/pair_state_store.hpp"
#include "pendular/core/particle_store.hpp"
#include "pendular/liquid/pair_model.hpp"
#include "pendular/neighbor/all_pairs.hpp"

namespace pendular {

class Simulation {
 public:
  Simulation(ParticleStore particles, MaterialPairTable materials, AnyContactLaw law,
             AnyPairModel model, double time_step);

  /// Advances one time step. If `log` is given it receives every evaluated pair of this step.
  void step(PairLog* log = nullptr);

  /// Changes the step from the next step on (adaptive stepping); forces stay as evaluated.
  void set_time_step(double dt) noexcept { time_step_ = dt; }

  [[nodiscard]] const ParticleStore& particles() const noexcept { return particles_; }
  /// For set-up code and tests that change the state between steps (forces are not recomputed).
  [[nodiscard]] ParticleStore& mutable_particles() noexcept { return particles_; }
  [[nodiscard]] const PairStateStore& pair_states() const noexcept { return pair_states_; }
  [[nodiscard]] double time() const noexcept { return time_; }
  [[nodiscard]] double time_step() const noexcept { return time_step_; }
  [[nodiscard]] std::uint64_t step_count() const noexcept { return step_count_; }

 private:
  void compute_forces(PairLog* log);

  ParticleStore particles_;
  PairStateStore pair_states_;
  MaterialPairTable materials_;
  AnyContactLaw law_;
  AnyPairModel model_;
  AllPairsSearch search_;
  std::vector<Vec3> angular_velocity_estimate_;
  std::vector<Vec3> velocity_estimate_;  ///< v at the force-evaluation time (integrator scratch)
  double time_step_;
  double time_ = 0.0;
  std::uint64_t step_count_ = 0;
};

}  // namespace pendular
