#pragma once
// [analysis] kind = "wall_load": what the particles exert on one wall over time (a mixer's
// impeller, a rotating bowl, a plate), sampled from the engine's wall loads (the series'
// NAME_force/torque/power columns), and its means over the steady part of the run: the torque
// about an axis and the power the wall's drive delivers (the mixer's power draw).
#include <memory>
#include <string>
#include <utility>

#include "pendular/core/vec3.hpp"
#include "pendular/scenario/analysis.hpp"

namespace pendular {

struct WallLoadSettings {
  std::string wall;     ///< the wall's name
  Vec3 axis{0, 0, 1};   ///< unit, the torque's component along it is reported
  double average_from;  ///< s; NaN: the second half of the samples
};

class WallLoadAnalysis final : public ScenarioAnalysis {
 public:
  explicit WallLoadAnalysis(WallLoadSettings s) : settings_(std::move(s)) {}
  [[nodiscard]] std::string_view kind() const override { return "wall_load"; }
  [[nodiscard]] std::vector<std::string> columns() const override;
  [[nodiscard]] std::vector<double> sample(const FlowSimulation& sim) const override;
  [[nodiscard]] std::vector<AnalysisResult> results(const AnalysisTable& table,
                                                    const FlowSimulation& sim) const override;
  void plot(const AnalysisTable& table, const std::vector<AnalysisResult>& results,
            const std::filesystem::path& dir, const PlotOptions& options) const override;

 private:
  WallLoadSettings settings_;
};

/// Reads the kind's keys: wall (default: the one wall with report_load, if there is one), axis
/// (default: the wall's axis of rotation, else z), average_from.
std::shared_ptr<const ScenarioAnalysis> read_wall_load(TomlTableReader& r, const ScenarioSpec& s);

}  // namespace pendular
