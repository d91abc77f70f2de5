#pragma once
// [analysis] kind = "runout": the collapse of a granular column (a column set free when its
// gate is lifted spreads along the floor). Each sample takes the column's front — the
// `front_quantile` quantile of the particles' leading edges along `axis`, measured from
// `origin`, so that a few particles thrown ahead do not count — and its height, the same
// quantile of the particles' tops against gravity, measured from the origin too. Results: the
// column's length L0 and height H0 at `release_time` (default: the start of the first
// [[stage]], when the gate goes), its final length and height, the runout (L - L0) and the
// normalised runout (L - L0) / L0 against the aspect ratio H0 / L0 (the scaling of Lube et al.
// 2005 and Lajeunesse et al. 2005 for dry columns).
#include <memory>

#include "pendular/core/vec3.hpp"
#include "pendular/scenario/analysis.hpp"

namespace pendular {

struct RunoutSettings {
  Vec3 origin;         ///< m, the back wall's foot: lengths and heights are measured from it
  Vec3 axis{1, 0, 0};  ///< unit direction of the spreading (horizontal)
  double front_quantile = 0.95;
  double release_time = 0.0;  ///< s, when the column is set free
};

class RunoutAnalysis final : public ScenarioAnalysis {
 public:
  explicit RunoutAnalysis(RunoutSettings s) : settings_(s) {}
  [[nodiscard]] std::string_view kind() const override { return "runout"; }
  [[nodiscard]] std::vector<std::string> columns() const override;
  [[nodiscard]] std::vector<double> sample(const FlowSimulation& sim) const override;
  [[nodiscard]] std::vector<AnalysisResult> results(const AnalysisTable& table,
                                                    const FlowSimulation& sim) const override;
  void plot(const AnalysisTable& table, const std::vector<AnalysisResult>& results,
            const std::filesystem::path& dir, const PlotOptions& options) const override;

 private:
  RunoutSettings settings_;
};

/// Reads the kind's keys: origin, axis (perpendicular to gravity), front_quantile,
/// release_time.
std::shared_ptr<const ScenarioAnalysis> read_runout(TomlTableReader& r, const ScenarioSpec& s);

}  // namespace pendular
