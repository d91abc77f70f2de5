#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "pendular/core/error.hpp"
#include "pendular/experiments/collision.hpp"
#include "pendular/io/atomic_file.hpp"
#include "pendular/io/collision_output.hpp"
#include "pendular/io/options.hpp"

namespace pendular::cli {

namespace {
struct CollideArgs {
  std::optional<std::string> config;
  std::vector<std::string> overrides;
  bool json = false;
  std::string trajectory;
};

int run_collide(const CollideArgs& a) {
  const Config config = load_config(a.config, a.overrides);
  const CollisionSpec spec = collision_spec_from(config);
  if (const auto problem = time_step_problem(spec)) config.fail("run.time_step", *problem);

  std::vector<TrajectorySample> trajectory;
  const CollisionResult result = run_collision(spec, a.trajectory.empty() ? nullptr : &trajectory);
  if (!a.trajectory.empty())
    write_file_atomically(a.trajectory, trajectory_csv(trajectory, config));

  if (a.json) {
    std::cout << collision_json(result, config).dump(2) << '\n';
  } else {
    std::cout << collision_summary(result, config);
    if (!a.trajectory.empty()) std::cout << fmt::format("  trajectory      {}\n", a.trajectory);
  }
  if (result.outcome == CollisionOutcome::undecided) {
    std::cerr << fmt::format(
        "warning: the outcome was not decided within run.max_time = {} s; raise run.max_time\n",
        spec.max_time);
    return static_cast<int>(ExitCode::undecided);
  }
  return 0;
}
}  // namespace

Command add_collide(CLI::App& app) {
  auto args = std::make_shared<CollideArgs>();
  CLI::App* sub = app.add_subcommand("collide", "run a head-on collision of two spheres");
  sub->add_option("config", args->config,
                  "TOML case file (default: built-in stainless-steel case)");
  sub->add_option("--set", args->overrides, "override a key: --set sphere1.speed=0.2 (repeatable)");
  sub->add_flag("--json", args->json, "print one JSON object instead of the summary");
  sub->add_option("--trajectory", args->trajectory, "write t, x1, x2, v1, v2, gap, forces as CSV");
  sub->footer(options_help());
  return [args] { return run_collide(*args); };
}

}  // namespace pendular::cli
