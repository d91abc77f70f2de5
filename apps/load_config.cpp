#include <fmt/format.h>

#include <iostream>

#include "commands.hpp"

namespace pendular::cli {

Config load_config(const std::optional<std::string>& file,
                   const std::vector<std::string>& overrides) {
  Config config = file ? Config::load(*file) : Config::defaults();
  for (const std::string& assignment : overrides) config.apply_override(assignment);
  config.validate();
  return config;
}

void enforce_time_step(const Config& config, CollisionSpec& spec, bool force) {
  const auto problem = time_step_problem(spec);
  if (!problem) return;
  if (!force) config.fail("run.time_step", *problem);
  std::cerr << fmt::format("warning: --force: {}\n", *problem);
  spec.allow_unsafe_time_step = true;
}

}  // namespace pendular::cli
