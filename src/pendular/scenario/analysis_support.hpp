#pragma once
// Lookups the few-body analyses share: particles by id (the engine re-sorts its slots), the pair
// state of two particles, and the scenario's single insertion group of a given method.
#include <cstddef>
#include <string_view>
#include <vector>

#include "pendular/engine/flow_simulation.hpp"
#include "pendular/io/toml_reader.hpp"
#include "pendular/scenario/scenario_spec.hpp"

namespace pendular {

/// Slot of the particles with ids 0 .. count-1 (the insertion order).
std::vector<std::size_t> slots_by_id(const ParticleStore& p, std::size_t count);

/// True if slots a and b interact: their list pair holds history (PairState::active).
bool pair_holds_history(const FlowSimulation& sim, std::size_t a, std::size_t b);

/// The scenario's insertion group, which must be the only one and of `method`; else fails on
/// the analysis key `kind` saying what the analysis needs.
const InsertionGroup& only_group(TomlTableReader& r, const ScenarioSpec& s,
                                 InsertionGroup::Method method, std::string_view method_name);

}  // namespace pendular
