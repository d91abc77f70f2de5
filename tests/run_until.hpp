#pragma once
// A scenario run that stops as Ctrl-C would, for the restart tests.
#include <atomic>
#include <cstdint>

#include "pendular/scenario/scenario_run.hpp"

namespace pendular::testing {

/// Runs the scenario to its end, or stops it (as Ctrl-C does) after `stop_at` steps; without
/// `restart` it replaces what the output directory holds.
inline RunSummary run_until(const ScenarioSpec& spec, std::uint64_t stop_at, bool restart) {
  std::atomic<bool> stop{false};
  RunOptions options;
  options.plot = false;
  options.restart = restart;
  options.overwrite = !restart;
  options.interrupt = &stop;
  options.progress = [&](std::uint64_t done, std::uint64_t, std::uint64_t) {
    if (done == stop_at) stop = true;
  };
  return run_scenario(spec, options);
}

}  // namespace pendular::testing
