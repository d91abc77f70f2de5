#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "pendular/experiments/collision.hpp"
#include "pendular/experiments/time_step_safety.hpp"
#include "pendular/io/options.hpp"

namespace pendular::cli {

namespace {
struct CheckArgs {
  std::optional<std::string> config;
  std::vector<std::string> overrides;
  bool force = false;
};

int run_check(const CheckArgs& a) {
  const Config config = load_config(a.config, a.overrides);
  CollisionSpec spec = collision_spec_from(config);
  enforce_time_step(config, spec, a.force);
  std::cout << config.to_toml() << '\n' << time_step_report(spec).describe(spec.time_step);
  std::cerr << fmt::format("{}: ok\n", config.source_name());
  return 0;
}
}  // namespace

Command add_check(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* sub = app.add_subcommand("check", "validate a config and print the effective config");
  sub->add_option("config", args->config, "TOML case file (default: the built-in case)");
  sub->add_option("--set", args->overrides,
                  "override a key: --set run.time_step=1e-8 (repeatable)");
  sub->add_flag("--force", args->force, "accept a time step above the stable limit (warns)");
  sub->footer(options_help());
  return [args] { return run_check(*args); };
}

}  // namespace pendular::cli
