#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "pendular/experiments/collision.hpp"
#include "pendular/io/options.hpp"

namespace pendular::cli {

namespace {
struct CheckArgs {
  std::optional<std::string> config;
  std::vector<std::string> overrides;
};

int run_check(const CheckArgs& a) {
  const Config config = load_config(a.config, a.overrides);
  const CollisionSpec spec = collision_spec_from(config);
  if (const auto problem = time_step_problem(spec)) config.fail("run.time_step", *problem);
  std::cout << config.to_toml();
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
  sub->footer(options_help());
  return [args] { return run_check(*args); };
}

}  // namespace pendular::cli
