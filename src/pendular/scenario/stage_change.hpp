#pragma once
// A stage's changes applied to the running engine at the stage's first step (StageSpec in
// scenario_spec.hpp): bridges, histories, films and wall links that a change does not end
// carry over untouched.
#include <cstddef>

#include "pendular/engine/flow_simulation.hpp"
#include "pendular/scenario/scenario_spec.hpp"

namespace pendular {

/// The scenario's domain, materials and time step with another set-up in effect: these walls,
/// gravity and model, and these insertion groups (for the checks and their messages).
ScenarioSpec set_up_view(const ScenarioSpec& spec, std::vector<Wall> walls, const Vec3& gravity,
                         const ModelSelection& models, std::vector<InsertionGroup> groups);

/// The scenario as in effect during `stage`: its walls, gravity and model, and its
/// [[stage.insert]] groups.
ScenarioSpec stage_view(const ScenarioSpec& spec, const StageSpec& stage);

/// Checks that `stage` can run from `sim`'s particles: a stable time step for its walls and
/// model (InputError naming the stage unless `force`), gravity confined by its walls.
void check_stage(const ScenarioSpec& spec, const StageSpec& stage, const FlowSimulation& sim,
                 bool force);

struct StageChange {
  std::size_t inserted = 0;  ///< particles
  std::size_t deleted = 0;
};

/// Applies `stage`'s changes to `sim`. With `with_particles` false only the set-up changes
/// (walls, their motion, gravity, model): a restart re-creates so the set-up of the stages its
/// checkpoint had already begun, whose insertions and deletions the checkpoint holds.
StageChange apply_stage(FlowSimulation& sim, const ScenarioSpec& spec, const StageSpec& stage,
                        bool with_particles);

}  // namespace pendular
