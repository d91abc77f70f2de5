#pragma once
// [analysis] kind = "flux": the mass flux through a plane, as a pure function of the state (the
// coarse-grained estimate of the continuum flux): the particles whose centres lie within a slab
// of `thickness` about the plane carry sum m (v . n) / thickness across it (kg/s), n the plane's
// unit normal. Averaged over time it is the mass flow rate through the plane, whatever the
// boundaries (a periodic chute, a belt, a hopper's throat). Results: its mean and standard
// deviation from average_from of the run on.
#include <memory>

#include "pendular/core/vec3.hpp"
#include "pendular/scenario/analysis.hpp"

namespace pendular {

struct FluxSettings {
  Vec3 point;                 ///< m, a point of the plane
  Vec3 normal{1, 0, 0};       ///< unit; the flux counts positive along it
  double thickness = 0.0;     ///< m, the slab about the plane
  double average_from = 0.5;  ///< of the final time
};

class FluxAnalysis final : public ScenarioAnalysis {
 public:
  explicit FluxAnalysis(FluxSettings s) : settings_(s) {}
  [[nodiscard]] std::string_view kind() const override { return "flux"; }
  [[nodiscard]] std::vector<std::string> columns() const override;
  [[nodiscard]] std::vector<double> sample(const FlowSimulation& sim) const override;
  [[nodiscard]] std::vector<AnalysisResult> results(const AnalysisTable& table,
                                                    const FlowSimulation& sim) const override;
  void plot(const AnalysisTable& table, const std::vector<AnalysisResult>& results,
            const std::filesystem::path& dir, const PlotOptions& options) const override;

 private:
  FluxSettings settings_;
};

/// Reads the kind's keys: point, normal, thickness (default: two largest particle diameters of
/// the insertion groups), average_from.
std::shared_ptr<const ScenarioAnalysis> read_flux(TomlTableReader& r, const ScenarioSpec& s);

}  // namespace pendular
