#pragma once
// [analysis] kind = "repose_angle": the dynamic angle of repose of the free surface in a
// rotating drum. Each sample bins the particles along the horizontal direction perpendicular to
// the drum axis, takes the top of the highest particle in each bin as the surface, and fits a
// least-squares line through the bins of the central part of the surface; the angle is that
// line's inclination to the horizontal. Results: its mean and standard deviation over the last
// part of the run.
#include <memory>

#include "pendular/core/vec3.hpp"
#include "pendular/scenario/analysis.hpp"

namespace pendular {

struct ReposeAngleSettings {
  Vec3 axis_point;     ///< m, a point of the drum axis
  Vec3 axis{0, 1, 0};  ///< unit drum axis (not parallel to gravity)
  /// m, bin width along the surface; 0: two largest particle diameters.
  double bin_width = 0.0;
  /// Fraction of the surface's horizontal extent (centred) the line is fitted over: the ends
  /// curve up at the walls.
  double central_fraction = 0.6;
  /// Results average the samples at t >= average_from * (final time).
  double average_from = 0.5;
};

class ReposeAngleAnalysis final : public ScenarioAnalysis {
 public:
  explicit ReposeAngleAnalysis(ReposeAngleSettings s) : settings_(s) {}
  [[nodiscard]] std::string_view kind() const override { return "repose_angle"; }
  [[nodiscard]] std::vector<std::string> columns() const override;
  [[nodiscard]] std::vector<double> sample(const FlowSimulation& sim) const override;
  [[nodiscard]] std::vector<AnalysisResult> results(const AnalysisTable& table,
                                                    const FlowSimulation& sim) const override;
  void plot(const AnalysisTable& table, const std::vector<AnalysisResult>& results,
            const std::filesystem::path& dir, const PlotOptions& options) const override;

 private:
  ReposeAngleSettings settings_;
};

/// Reads the kind's keys: axis_point, axis (default: those of the scenario's first cylinder
/// wall), bin_width, central_fraction, average_from.
std::shared_ptr<const ScenarioAnalysis> read_repose_angle(TomlTableReader& r,
                                                          const ScenarioSpec& s);

}  // namespace pendular
