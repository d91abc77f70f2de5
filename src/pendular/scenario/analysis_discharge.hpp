#pragma once
// [analysis] kind = "discharge": the mass that has left a silo through the orifice of its floor
// (particles whose centre is below the outlet plane) over time, and the mass flow rate: the
// least-squares slope of the discharged mass against time over the steady part of the
// discharge, between fit_from and fit_to of the finally discharged mass (the start-up and the
// emptying end are left out).
#include <memory>

#include "pendular/core/vec3.hpp"
#include "pendular/scenario/analysis.hpp"

namespace pendular {

struct DischargeSettings {
  Vec3 outlet_point;            ///< m, a point of the outlet plane
  Vec3 outlet_normal{0, 0, 1};  ///< unit, pointing into the silo
  double fit_from = 0.2;        ///< fraction of the final discharged mass
  double fit_to = 0.8;
};

class DischargeAnalysis final : public ScenarioAnalysis {
 public:
  explicit DischargeAnalysis(DischargeSettings s) : settings_(s) {}
  [[nodiscard]] std::string_view kind() const override { return "discharge"; }
  [[nodiscard]] std::vector<std::string> columns() const override;
  [[nodiscard]] std::vector<double> sample(const FlowSimulation& sim) const override;
  [[nodiscard]] std::vector<AnalysisResult> results(const AnalysisTable& table,
                                                    const FlowSimulation& sim) const override;
  void plot(const AnalysisTable& table, const std::vector<AnalysisResult>& results,
            const std::filesystem::path& dir, const PlotOptions& options) const override;

 private:
  DischargeSettings settings_;
};

/// Reads the kind's keys: outlet_point, outlet_normal (default: the scenario's first plane wall
/// with a hole), fit_from, fit_to.
std::shared_ptr<const ScenarioAnalysis> read_discharge(TomlTableReader& r, const ScenarioSpec& s);

}  // namespace pendular
