#include "pendular/engine/simulation.hpp"

#include <utility>

#include "pendular/integrate/velocity_verlet.hpp"
#include "pendular/neighbor/pair_loop.hpp"

namespace pendular {

Simulation::Simulation(ParticleStore particles, MaterialPairTable materials, AnyContactLaw law,
                       AnyPairModel model, double time_step)
    : particles_(std::move(particles)),
      materials_(std::move(materials)),
      law_(law),  // variants of trivially copyable models: a copy is a move
      model_(model),
      time_step_(time_step) {
  compute_forces(nullptr);  // velocity-Verlet needs F(t = 0) for the first half kick
}

void Simulation::compute_forces(PairLog* log) {
  predict_velocity(particles_, time_step_, velocity_estimate_, angular_velocity_estimate_);
  particles_.clear_forces();
  search_.update(particles_, 0.0);
  // One dispatch per evaluation, outside the pair loop.
  std::visit(
      [&](const auto& model, const auto& law) {
        accumulate_pair_forces(model, law, particles_, velocity_estimate_,
                               angular_velocity_estimate_, search_.pairs(), pair_states_,
                               materials_, time_step_, log);
      },
      model_, law_);
}

void Simulation::step(PairLog* log) {
  if (log != nullptr) log->clear();
  half_kick(particles_, time_step_);
  drift(particles_, time_step_);
  compute_forces(log);
  half_kick(particles_, time_step_);
  time_ += time_step_;
  ++step_count_;
}

}  // namespace pendular
