#pragma once
// Per-scenario post-processing: the optional [analysis] table of a scenario names a kind
// (repose_angle, discharge, chain_outcome, restitution) and its keys. `pendular run` samples
// the analysis every `analysis.interval` seconds into ANALYSIS.csv (time plus the kind's
// columns), and at the end of the run reduces the rows to named results (summary.json
// "analysis", and the [study] table across runs) and plots them (ANALYSIS.png/.svg).
// Sampling is a pure function of the simulation's state, so a restart re-reads the rows written
// before its checkpoint and continues them; an analysis keeps no state of its own.
// (A virtual interface is fine here: it is called once per sample, never per pair.)
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "pendular/io/plot_support.hpp"

namespace pendular {

class FlowSimulation;
class TomlTableReader;
struct ScenarioSpec;

/// One result of a run: a number (value, unit) or a category (text, value unused).
struct AnalysisResult {
  std::string name;  ///< snake_case, e.g. "mass_flow_rate"
  double value = std::numeric_limits<double>::quiet_NaN();
  std::string unit;  ///< SI, e.g. "kg/s"; "-" for dimensionless
  std::string text;  ///< categorical results ("agglomerated"); empty for numbers
};

/// The sampled rows, in time order.
struct AnalysisTable {
  std::vector<std::string> columns;  ///< the kind's columns, without "time"
  std::vector<double> time;          ///< s
  std::vector<std::vector<double>> rows;
};

class ScenarioAnalysis {
 public:
  virtual ~ScenarioAnalysis() = default;
  /// The [analysis] kind, also the stem of its output files.
  [[nodiscard]] virtual std::string_view kind() const = 0;
  /// CSV column names after "time", with the unit in the name where it has one
  /// ("discharged_mass_kg").
  [[nodiscard]] virtual std::vector<std::string> columns() const = 0;
  /// One row (columns().size() values) at the simulation's current state.
  [[nodiscard]] virtual std::vector<double> sample(const FlowSimulation& sim) const = 0;
  /// The run's results from all rows and the final state.
  [[nodiscard]] virtual std::vector<AnalysisResult> results(const AnalysisTable& table,
                                                            const FlowSimulation& sim) const = 0;
  /// Writes DIR/KIND.png and .svg (gnuplot, through io/plot_support.hpp) of the rows and
  /// results. Throws RuntimeFailure when gnuplot fails.
  virtual void plot(const AnalysisTable& table, const std::vector<AnalysisResult>& results,
                    const std::filesystem::path& dir, const PlotOptions& options) const = 0;
};

/// Reads the [analysis] table (`kind` and that kind's keys; `interval` is read by the caller)
/// for the scenario read so far (its domain, walls and groups). Throws InputError naming the key
/// and its valid range.
std::shared_ptr<const ScenarioAnalysis> read_analysis(TomlTableReader& r, const ScenarioSpec& s);

/// The kinds read_analysis knows.
std::vector<std::string> analysis_kinds();

}  // namespace pendular
