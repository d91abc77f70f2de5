// The shipped flow scenarios (examples/scenarios/rotating-drum.toml, hopper-discharge.toml) in
// small, fast versions run through `pendular run`: the example files themselves, made tiny with
// --set (a few hundred particles for a fraction of a second, a [study] of two liquid contents),
// with physically sane results (a drum's surface tilts to a repose angle between 10 and 60 deg;
// a silo discharges at a positive rate, its discharged mass never decreasing).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "pendular/reports/plot.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

using testing::run_pendular;
using testing::TempFile;

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;

  [[nodiscard]] std::size_t column(const std::string& name) const {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return c;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

/// A CSV of numbers with a header line (the first column may be a TOML value such as 0.01).
Csv read_csv(const std::filesystem::path& file) {
  Csv csv;
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) {
    ADD_FAILURE() << "empty or missing " << file;
    return csv;
  }
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) csv.header.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream l(line);
    std::vector<double> row;
    for (std::string cell; std::getline(l, cell, ',');) row.push_back(std::stod(cell));
    EXPECT_EQ(row.size(), csv.header.size()) << file << ": " << line;
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

/// `pendular run examples/scenarios/EXAMPLE` into `out` with the overrides; a two-value study.
void run_example(const std::string& example, const std::filesystem::path& out,
                 const std::vector<std::string>& overrides) {
  std::string args = "run " + std::string{PENDULAR_SOURCE_DIR} + "/examples/scenarios/" + example +
                     " --quiet --set 'output.directory=\"" + out.string() + "\"'" +
                     " --set simulation.threads=1 --set output.vtk_interval=0" +
                     " --set output.checkpoint_interval=0 --set 'study.values=[0.0, 0.01]'";
  for (const std::string& o : overrides) args += " --set '" + o + "'";
  const auto r = run_pendular(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

/// The files every study writes: study.csv (one row per value), each run's analysis CSV and,
/// with gnuplot, the plots.
void expect_study_files(const std::filesystem::path& out, const std::string& kind) {
  EXPECT_EQ(read_csv(out / "study.csv").rows.size(), 2U);
  for (const char* run : {"study-00", "study-01"}) {
    EXPECT_TRUE(std::filesystem::exists(out / run / (kind + ".csv"))) << run;
    EXPECT_TRUE(std::filesystem::exists(out / run / "summary.json")) << run;
    if (gnuplot_available()) {
      EXPECT_TRUE(std::filesystem::exists(out / run / (kind + ".png"))) << run;
    }
  }
  if (gnuplot_available()) {
    EXPECT_TRUE(std::filesystem::exists(out / "study.png"));
  }
}

TEST(ScenarioExamples, SmallDrumReachesARepose) {
  // 500 beads in a drum of half the radius, 0.4 s (the surface needs ~0.2 s to tilt); the angle
  // is averaged over 0.24-0.4 s.
  TempFile dir("x", "");
  const auto out = dir.dir() / "drum";
  run_example("rotating-drum.toml", out,
              {"wall[0].radius=0.015", "insert[0].radius=0.0135", "insert[0].count=500",
               "simulation.duration=0.4", "analysis.average_from=0.6"});
  expect_study_files(out, "repose_angle");
  const Csv study = read_csv(out / "study.csv");
  ASSERT_EQ(study.rows.size(), 2U);
  for (const auto& row : study.rows) {
    const double angle = row[study.column("repose_angle_deg")];
    EXPECT_GT(angle, 10.0) << "liquid content " << row[0];
    EXPECT_LT(angle, 60.0) << "liquid content " << row[0];
    EXPECT_LT(row[study.column("repose_angle_std_deg")], 10.0) << "liquid content " << row[0];
  }
  // The file's plot = ["repose_angle"] draws the angle with its repose_angle_std as error bars.
  if (gnuplot_available()) {
    std::ifstream script(out / "study.gp");
    std::stringstream text;
    text << script.rdbuf();
    EXPECT_NE(text.str().find("1:2:3 with yerrorlines"), std::string::npos) << text.str();
  }
}

TEST(ScenarioExamples, SmallHopperDischargesSteadily) {
  TempFile dir("x", "");
  const auto out = dir.dir() / "hopper";
  run_example("hopper-discharge.toml", out, {"insert[0].count=600", "simulation.duration=0.2"});
  expect_study_files(out, "discharge");
  const Csv study = read_csv(out / "study.csv");
  ASSERT_EQ(study.rows.size(), 2U);
  for (const auto& row : study.rows) {
    EXPECT_GT(row[study.column("mass_flow_rate_kg/s")], 0.0) << "liquid content " << row[0];
    EXPECT_GT(row[study.column("discharged_fraction")], 0.05) << "liquid content " << row[0];
  }
  for (const char* run : {"study-00", "study-01"}) {
    const Csv d = read_csv(out / run / "discharge.csv");
    ASSERT_GT(d.rows.size(), 10U) << run;
    const std::size_t mass = d.column("discharged_mass_kg");
    const std::size_t count = d.column("discharged_particles");
    // Never decreasing (the mass sum's order follows the particles' slots: round-off only).
    for (std::size_t k = 1; k < d.rows.size(); ++k) {
      EXPECT_GE(d.rows[k][count], d.rows[k - 1][count]) << run << " row " << k;
      EXPECT_GE(d.rows[k][mass], d.rows[k - 1][mass] * (1.0 - 1e-12)) << run << " row " << k;
    }
  }
}

// The staged column collapse: a shorter, lower column (settle 0.06 s, collapse 0.15 s). The
// dry column (liquid content 0) spreads farther than the wet one, whose bridges hold it; both
// start as the same column (the gate is lifted at the stage's start, 0.06 s).
TEST(ScenarioExamples, SmallWetColumnSpreadsLessThanTheDryOne) {
  TempFile dir("x", "");
  const auto out = dir.dir() / "column";
  run_example(
      "wet-column-collapse.toml", out,
      {"insert[0].hi=[0.01, 0.004, 0.015]", "simulation.duration=0.06", "stage[0].duration=0.15"});
  expect_study_files(out, "runout");
  const Csv study = read_csv(out / "study.csv");
  ASSERT_EQ(study.rows.size(), 2U);
  const std::size_t runout = study.column("normalized_runout");
  for (const auto& row : study.rows) {
    EXPECT_NEAR(row[study.column("release_time_s")], 0.06, 1e-12);
    EXPECT_NEAR(row[study.column("initial_length_m")], 0.01, 5e-4) << "the gate holds it";
    EXPECT_GT(row[runout], 0.2) << "liquid content " << row[0];
  }
  EXPECT_GT(study.rows[0][runout], 1.3 * study.rows[1][runout]);
}

}  // namespace
}  // namespace pendular
