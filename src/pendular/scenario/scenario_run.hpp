#pragma once
// `pendular run`: a scenario from t = 0 (or from its last checkpoint) to the end, writing the
// VTK frames with their .pvd index, the CSV time series of global quantities, checkpoints and a
// summary, every file atomically, so that an interrupted run loses nothing and resumes.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "pendular/engine/flow_simulation.hpp"
#include "pendular/scenario/scenario_spec.hpp"

namespace pendular {

class ProcessGroup;

/// One console line of a run (LIGGGHTS' thermo output), every output.thermo_interval.
struct ThermoLine {
  std::uint64_t step = 0;
  double time = 0.0;  ///< s
  std::size_t particles = 0;
  FlowStatistics statistics;
  double steps_per_second = 0.0;  ///< stepping rate since the previous line (NaN for the first)
};

struct RunOptions {
  bool restart = false;  ///< continue from OUTPUT/checkpoint.bin
  /// Replace a run already in OUTPUT (its frames, tables and checkpoint are removed first);
  /// without it or `restart`, a directory holding a run is refused.
  bool overwrite = false;
  bool force = false;  ///< run with an unsafe time step
  std::function<void(std::uint64_t done, std::uint64_t total, std::uint64_t first)> progress;
  const std::atomic<bool>* interrupt = nullptr;  ///< once set, stop after a checkpoint
  /// Called as each [[stage]] begins, its changes made (particles inserted, deleted).
  std::function<void(const StageSpec& stage, std::size_t inserted, std::size_t deleted)>
      stage_started;
  /// Called every output.thermo_interval (and at the start and end of the run).
  std::function<void(const ThermoLine& line)> thermo;
  bool plot = true;          ///< plot the analysis at the end (gnuplot)
  PlotOptions plot_options;  ///< the figures' size and scale (--plot-size, --plot-scale)
  /// The processes that share the work (a study's runs; nullptr: this one alone). One run is
  /// always one process's.
  const ProcessGroup* group = nullptr;
};

/// What a [[pour]] placed during this run (a restart counts from its checkpoint).
struct PourCount {
  std::string name;
  std::size_t requested = 0;  ///< due at the pour's rate
  std::size_t inserted = 0;   ///< placed (fewer where the region was full)
};

struct RunSummary {
  std::size_t particles = 0;
  std::uint64_t first_step = 0;  ///< step the run started from (0, or the checkpoint's)
  std::uint64_t steps = 0;       ///< steps done by this run
  int threads = 1;
  double wall_seconds = 0.0;  ///< in the step loop, outputs excluded
  double output_seconds = 0.0;
  double particle_steps_per_second = 0.0;
  std::uint64_t neighbor_rebuilds = 0;
  std::size_t dropped_states = 0;
  std::size_t peak_rss_bytes = 0;          ///< of the whole process, set-up included
  std::size_t rss_before_setup_bytes = 0;  ///< the program alone (libraries, no particles)
  std::size_t rss_after_setup_bytes = 0;   ///< after insertion, freed set-up memory returned
  std::size_t setup_peak_rss_bytes = 0;    ///< peak during set-up (parsing, insertion, first list)
  std::size_t run_peak_rss_bytes = 0;      ///< peak during the run (stepping and outputs)
  bool interrupted = false;
  std::filesystem::path directory;
  std::vector<AnalysisResult> results;  ///< the [analysis] results of a completed run
  std::vector<std::string> warnings;    ///< for the user (e.g. no gnuplot)
  std::vector<PourCount> pours;
};

RunSummary run_scenario(const ScenarioSpec& spec, const RunOptions& options);

/// File names inside the output directory.
inline constexpr const char* checkpoint_file_name = "checkpoint.bin";
inline constexpr const char* series_file_name = "series.csv";
inline constexpr const char* pvd_file_name = "particles.pvd";
inline constexpr const char* walls_pvd_file_name = "walls.pvd";
inline constexpr const char* summary_file_name = "summary.json";

}  // namespace pendular
