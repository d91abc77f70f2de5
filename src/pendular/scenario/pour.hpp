#pragma once
// Pouring during a run ([[pour]] tables, PourSpec in scenario_spec.hpp): reading the tables and
// placing each batch. A batch is a pure function of the run's step, the pour's seed and the
// particles there, so a restart places the batches an uninterrupted run places.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "pendular/engine/flow_simulation.hpp"
#include "pendular/scenario/scenario_spec.hpp"

namespace pendular {

/// The [[pour]] tables into `spec.pours` (after the run's length and materials are read).
void read_pours(const toml::table& root, const std::string& file, ScenarioSpec& spec);

/// The batch that `pour` places at `step`, if one is due then.
std::optional<std::uint64_t> pour_batch_at(const PourSpec& pour, std::uint64_t step) noexcept;

struct PouredBatch {
  std::vector<ParticleInit> particles;
  std::size_t requested = 0;  ///< what the rate asked for (more than placed: the region is full)
};

/// Batch `k` of `pour` into the run: random places clear of its particles and of each other,
/// checked as at set-up (inside the domain, clear of the run's walls now).
PouredBatch pour_batch(const ScenarioSpec& spec, const PourSpec& pour, std::uint64_t k,
                       const FlowSimulation& sim);

}  // namespace pendular
