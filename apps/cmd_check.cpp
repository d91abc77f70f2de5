#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "pendular/experiments/collision.hpp"
#include "pendular/io/options.hpp"
#include "pendular/scenario/scenario_setup.hpp"
#include "pendular/setup/fitted_defaults.hpp"
#include "pendular/setup/time_step_safety.hpp"

namespace pendular::cli {

namespace {
struct CheckArgs {
  std::optional<std::string> config;
  std::vector<std::string> overrides;
  bool force = false;
};

/// A many-particle scenario: read it, insert its particles and check the engine's conditions.
int check_scenario(const CheckArgs& a) {
  const ScenarioSpec spec = load_scenario(*a.config, a.overrides);
  std::vector<std::string> notes;
  const FlowSimulation sim = make_flow_simulation(spec, a.force, &notes);
  for (const std::string& n : notes) std::cerr << "note: " << n << '\n';
  const std::string limits = scenario_time_step(spec, sim.particles())
                                 .report.describe(spec.time_step, "simulation.time_step");
  std::cout << spec.effective_toml << '\n'
            << fmt::format(
                   "# {} particles, {} walls, {} steps of {} s ({} s), reach {} m, skin {} m, "
                   "{} candidate pairs, {} thread(s)\n",
                   sim.particles().size(), sim.walls().size(), spec.steps, spec.time_step,
                   static_cast<double>(spec.steps) * spec.time_step, sim.reach(),
                   sim.settings().skin, sim.neighbors().pair_count(), sim.settings().threads)
            << limits;
  std::cerr << fmt::format("{}: ok (scenario)\n", spec.source.string());
  return 0;
}

int run_check(const CheckArgs& a) {
  if (a.config && is_scenario_file(*a.config)) return check_scenario(a);
  const Config config = load_config(a.config, a.overrides);
  CollisionSpec spec = collision_spec_from(config);
  enforce_time_step(config, spec, a.force);
  for (const std::string& w : fitted_default_warnings(config, spec))
    std::cerr << "warning: " << w << '\n';
  std::cout << config.to_toml() << '\n' << time_step_report(spec).describe(spec.time_step);
  std::cerr << fmt::format("{}: ok\n", config.source_name());
  return 0;
}
}  // namespace

Command add_check(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* sub =
      app.add_subcommand("check", "validate a config or scenario and print the effective config");
  sub->add_option("config", args->config, "TOML case file (default: the built-in case)");
  sub->add_option("--set", args->overrides,
                  "override a key: --set run.time_step=1e-8 (repeatable)");
  sub->add_flag("--force", args->force, "accept a time step above the stable limit (warns)");
  sub->footer(options_help());
  return [args] { return run_check(*args); };
}

}  // namespace pendular::cli
