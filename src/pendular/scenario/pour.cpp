#include "pendular/scenario/pour.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "pendular/core/error.hpp"
#include "pendular/io/toml_reader.hpp"
#include "pendular/scenario/scenario_setup.hpp"
#include "pendular/scenario/scenario_tables.hpp"
#include "pendular/scenario/stage_change.hpp"

namespace pendular {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// Whole particles due by `steps` steps into the pour (a little slack against the rounding of
/// rate x time, so that 10 per batch stays 10).
double due(double rate, std::uint64_t steps, double time_step) noexcept {
  return std::floor(rate * static_cast<double>(steps) * time_step * (1.0 + 1e-12));
}

}  // namespace

std::size_t PourSpec::batch_size(std::uint64_t k, double time_step) const noexcept {
  return static_cast<std::size_t>(due(rate, (k + 1) * every, time_step) -
                                  due(rate, k * every, time_step));
}

void read_pours(const toml::table& root, const std::string& file, ScenarioSpec& s) {
  TomlTableReader top(&root, file, "");
  const std::vector<const toml::table*> pours = top.tables("pour");
  const std::filesystem::path base = std::filesystem::path(file).parent_path();
  const double run_time = static_cast<double>(s.steps) * s.time_step;
  for (std::size_t k = 0; k < pours.size(); ++k) {
    const std::string path = fmt::format("pour[{}]", k);
    // The pour's own keys; the rest is a random [[insert]] group (region, radii, velocity,
    // liquid, material, seed).
    toml::table table = *pours[k];
    TomlTableReader own(&table, file, path);
    PourSpec pour;
    pour.name = path;
    pour.rate = own.real("rate", std::nullopt, {0.0, 1e9, false, true}, "particles/s");
    const double start = own.real("start", 0.0, {0.0, run_time, true, false}, "s (within the run)");
    const double end = own.real("end", run_time, {start, inf, false, true}, "s (after start)");
    const double interval =
        own.real("interval", std::max(s.time_step, 1.0 / pour.rate), {s.time_step, inf, true, true},
                 "s between batches (at least one time step)");
    if (table.contains("method") || table.contains("count"))
      own.fail(table.contains("method") ? "method" : "count",
               "a pour places particles at random at its rate; it takes no method or count");
    for (const char* key : {"rate", "start", "end", "interval"}) table.erase(key);
    table.insert("method", "random");
    table.insert("count", 1);
    TomlTableReader group(&table, file, path);
    pour.group = read_group(group, base, s.groups.size() + k, s);
    group.finish();
    pour.group.label = path;
    pour.first_step = static_cast<std::uint64_t>(std::llround(start / s.time_step));
    pour.end_step = std::min<std::uint64_t>(
        s.steps, static_cast<std::uint64_t>(std::ceil(end / s.time_step - 1e-9)));
    pour.every = std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(std::llround(interval / s.time_step)));
    s.pours.push_back(std::move(pour));
  }
}

std::optional<std::uint64_t> pour_batch_at(const PourSpec& pour, std::uint64_t step) noexcept {
  if (step < pour.first_step || step >= pour.end_step) return std::nullopt;
  if ((step - pour.first_step) % pour.every != 0) return std::nullopt;
  return (step - pour.first_step) / pour.every;
}

PouredBatch pour_batch(const ScenarioSpec& spec, const PourSpec& pour, std::uint64_t k,
                       const FlowSimulation& sim) {
  PouredBatch batch;
  batch.requested = pour.batch_size(k, spec.time_step);
  if (batch.requested == 0) return batch;
  InsertionGroup group = pour.group;
  group.count = batch.requested;
  group.seed = pour.group.seed ^ (0x9E3779B97F4A7C15ULL * (k + 1));  // a stream per batch
  ScenarioSpec view = set_up_view(spec, sim.walls(), sim.settings().gravity, spec.models, {group});
  view.allow_unconfined_fall = true;  // the confinement is the run's, checked at its set-up
  batch.particles = insert_into_run(view, sim.particles(), true);
  return batch;
}

}  // namespace pendular
