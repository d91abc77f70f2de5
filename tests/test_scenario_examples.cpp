// The shipped flow scenarios (examples/scenarios/rotating-drum.toml, hopper-discharge.toml) in
// small, fast versions: a few hundred particles for a fraction of a second, sampled by their
// analyses, with physically sane results (a dry drum's surface tilts to a repose angle between
// 10 and 60 deg; a silo discharges at a positive rate, its discharged mass never decreasing).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "pendular/io/plot.hpp"
#include "pendular/scenario/analysis_discharge.hpp"
#include "pendular/scenario/analysis_repose_angle.hpp"
#include "pendular/scenario/scenario_setup.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

using Edit = std::pair<std::string, std::string>;

/// The example's text with each `from` line (exactly, up to a comment) replaced by `to`.
ScenarioSpec small_version(const std::string& example, const std::vector<Edit>& edits,
                           const std::vector<std::string>& overrides) {
  const std::filesystem::path file =
      std::filesystem::path(PENDULAR_SOURCE_DIR) / "examples/scenarios" / example;
  std::ifstream in(file);
  std::string text;
  std::size_t found = 0;
  for (std::string line; std::getline(in, line);) {
    for (const auto& [from, to] : edits) {
      if (line.rfind(from, 0) == 0) {
        line = to;
        ++found;
      }
    }
    text += line + '\n';
  }
  EXPECT_EQ(found, edits.size()) << "an edited line is missing from " << example;
  return parse_scenario(text, file.string(), overrides);
}

/// Runs the scenario, sampling the analysis every `interval` s.
AnalysisTable run_sampled(FlowSimulation& sim, const ScenarioAnalysis& a, std::uint64_t steps,
                          double interval) {
  AnalysisTable table;
  table.columns = a.columns();
  const auto every = static_cast<std::uint64_t>(std::llround(interval / sim.settings().time_step));
  const auto record = [&] {
    table.time.push_back(sim.time());
    table.rows.push_back(a.sample(sim));
  };
  record();
  while (sim.step_count() < steps) {
    sim.step();
    if (sim.step_count() % every == 0) record();
  }
  return table;
}

double value_of(const std::vector<AnalysisResult>& results, const std::string& name) {
  for (const AnalysisResult& r : results)
    if (r.name == name) return r.value;
  ADD_FAILURE() << "no result " << name;
  return 0.0;
}

TEST(ScenarioExamples, SmallDryDrumReachesARepose) {
  // 500 beads in a drum of half the radius, 0.4 s (the surface needs ~0.2 s to tilt).
  const ScenarioSpec spec = small_version("rotating-drum.toml",
                                          {{"radius = 0.030", "radius = 0.015"},
                                           {"radius = 0.0285", "radius = 0.0135"},
                                           {"count = 2000", "count = 500"}},
                                          {"simulation.duration=0.4", "simulation.threads=1"});
  FlowSimulation sim = make_flow_simulation(spec);
  ReposeAngleSettings s;
  s.axis = {0, 1, 0};
  s.average_from = 0.6;
  const ReposeAngleAnalysis a(s);
  const AnalysisTable table = run_sampled(sim, a, spec.steps, 0.01);
  const auto results = a.results(table, sim);
  const double angle = value_of(results, "repose_angle");
  EXPECT_GT(angle, 10.0);
  EXPECT_LT(angle, 60.0);
  EXPECT_LT(value_of(results, "repose_angle_std"), 10.0);
  if (gnuplot_available()) {
    testing::TempFile dir("x", "");
    a.plot(table, results, dir.dir());
    EXPECT_TRUE(std::filesystem::exists(dir.dir() / "repose_angle.png"));
  }
}

TEST(ScenarioExamples, SmallHopperDischargesSteadily) {
  const ScenarioSpec spec =
      small_version("hopper-discharge.toml", {{"count = 2500", "count = 600"}},
                    {"simulation.duration=0.2", "simulation.threads=1"});
  FlowSimulation sim = make_flow_simulation(spec);
  DischargeSettings s;
  const DischargeAnalysis a(s);
  const AnalysisTable table = run_sampled(sim, a, spec.steps, 0.005);
  // Never decreasing (the mass sum's order follows the particles' slots: round-off only).
  for (std::size_t k = 1; k < table.rows.size(); ++k) {
    EXPECT_GE(table.rows[k][1], table.rows[k - 1][1]) << "discharged particles fell at row " << k;
    EXPECT_GE(table.rows[k][0], table.rows[k - 1][0] * (1.0 - 1e-12)) << "at row " << k;
  }
  const auto results = a.results(table, sim);
  EXPECT_GT(value_of(results, "mass_flow_rate"), 0.0);
  EXPECT_GT(value_of(results, "discharged_fraction"), 0.05);
  if (gnuplot_available()) {
    testing::TempFile dir("x", "");
    a.plot(table, results, dir.dir());
    EXPECT_TRUE(std::filesystem::exists(dir.dir() / "discharge.png"));
  }
}

}  // namespace
}  // namespace pendular
