#pragma once
// Reading the [[stage]] tables of a scenario (their meaning: StageSpec in scenario_spec.hpp).
#include <string>

#include <toml++/toml.h>

#include "pendular/io/config.hpp"
#include "pendular/scenario/scenario_spec.hpp"

namespace pendular {

/// The scenario's [[stage]] tables into `spec.stages` (after its walls, groups, models and run
/// length are read): each stage's first step, and the set-up in effect during it. `models` is
/// the option table the scenario's models came from; a stage's [model], [liquid] and [contact]
/// tables are applied over it (and over the stages before). Throws InputError naming
/// file:line:col, the key and its valid range.
void read_stages(const toml::table& root, const std::string& file, const Config& models,
                 ScenarioSpec& spec);

}  // namespace pendular
