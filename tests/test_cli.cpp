// The pendular program end to end: exit codes, messages, JSON contract, outputs.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pendular/reports/plot.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

using testing::run_pendular;
using testing::TempFile;

TEST(CliCheck, WarnsWhenThePapersFittedDefaultsMeetOtherMaterials) {
  const std::string warning =
      "warning: model.min_separation_ratio: S_min = 1.01 (the default) is the paper's fit";
  const auto other = testing::run_pendular("check --set model.name=easo --set liquid.viscosity=1");
  EXPECT_EQ(other.exit_code, 0) << other.output;
  EXPECT_NE(other.output.find(warning), std::string::npos) << other.output;
  EXPECT_NE(other.output.find("the liquid (1 Pa s) is neither of the paper's silicone oils"),
            std::string::npos)
      << other.output;
  // Set by the user, or with the paper's spheres and oil: no warning.
  for (const char* quiet : {"check --set model.name=easo --set liquid.viscosity=1 --set "
                            "model.min_separation_ratio=1.01",
                            "check --set model.name=easo"}) {
    const auto r = testing::run_pendular(quiet);
    EXPECT_EQ(r.output.find("warning:"), std::string::npos) << quiet << "\n" << r.output;
  }
  const auto glass = testing::run_pendular(
      "check --set model.name=davis-pgt --set sphere2.density=2500 --set "
      "sphere2.film_thickness=2e-4");
  EXPECT_NE(glass.output.find("warning: model.glass_transition_pressure: P_GT = 5e+06 Pa"),
            std::string::npos)
      << glass.output;
}

TEST(Cli, CollideJsonHasTheContractFields) {
  const auto r = run_pendular("collide --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  for (const char* key :
       {"model", "stokes", "restitution", "outcome", "v1_initial", "v1_final", "v2_final",
        "min_gap", "contact_time", "steps", "simulated_time", "config"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["stokes"].is_null());
  EXPECT_EQ(j["outcome"], "rebound");
  EXPECT_NEAR(j["restitution"].get<double>(), 0.9, 2e-4);
  EXPECT_EQ(j["config"]["sphere1"]["speed"], 0.18);
}

TEST(Cli, ShippedExampleIsTheBuiltInDefault) {
  const auto a = run_pendular("collide --json");
  const auto b = run_pendular(std::string{"collide --json "} + PENDULAR_SOURCE_DIR +
                              "/examples/stokes-cradle-ss.toml");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const auto ja = nlohmann::json::parse(a.output);
  const auto jb = nlohmann::json::parse(b.output);
  EXPECT_EQ(ja["restitution"], jb["restitution"]);
  EXPECT_EQ(ja["steps"], jb["steps"]);
}

TEST(Cli, SetOverridesAKey) {
  const auto r = run_pendular("collide --json --set contact.restitution=0.5 --set sphere1.speed=1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_NEAR(j["restitution"].get<double>(), 0.5, 2e-4);
  EXPECT_EQ(j["v1_initial"], 1.0);
}

TEST(Cli, TrajectoryCsvRecordsConfigAndColumns) {
  TempFile dir("unused", "");
  const auto path = dir.dir() / "traj.csv";
  const auto r = run_pendular("collide --trajectory " + path.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string csv = ss.str();
  EXPECT_NE(csv.find("# speed = 0.18"), std::string::npos);
  EXPECT_NE(csv.find("t,x1,x2,v1,v2,gap,viscous,capillary,contact\n"), std::string::npos);
}

TEST(Cli, BadConfigExitsNonZeroWithLocation) {
  TempFile f("bad.toml", "[sphere1]\nradius = -1\n");
  const auto r = run_pendular("collide " + f.path().string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bad.toml:2:10: error: key 'sphere1.radius'"), std::string::npos)
      << r.output;
}

TEST(Cli, MissingConfigFile) {
  const auto r = run_pendular("collide /no/such/case.toml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/no/such/case.toml: error"), std::string::npos) << r.output;
}

TEST(Cli, TooLargeTimeStepIsRefusedWithTheLimit) {
  TempFile f("dt.toml", "[run]\ntime_step = 1e-5\n");
  const auto r = run_pendular("check " + f.path().string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("dt.toml:2:13: error: key 'run.time_step'"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("use run.time_step <="), std::string::npos) << r.output;
}

TEST(Cli, AnUnknownCommandIsNamedWithTheValidOnes) {
  const auto r = run_pendular("nosuch");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("error: unknown command 'nosuch'; the commands are analyze, check"),
            std::string::npos)
      << r.output;
}

TEST(Cli, CheckPrintsTheEffectiveConfig) {
  const auto r = run_pendular("check --set sphere1.speed=0.3");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("speed = 0.3  # m/s; --set sphere1.speed=0.3"), std::string::npos)
      << r.output;
}

TEST(Cli, ModelsListsLawsAndParameters) {
  const auto r = run_pendular("models");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("hertz"), std::string::npos);
  EXPECT_NE(r.output.find("hooke"), std::string::npos);
  EXPECT_NE(r.output.find("contact.restitution"), std::string::npos);
}

TEST(Cli, ModelsOverlayWritesOneTrajectoryPerModelAndFig3) {
  TempFile dir("unused", "");
  const auto png = dir.dir() / "figs" / "fig3.png";
  const std::string example =
      std::string{PENDULAR_SOURCE_DIR} + "/examples/stokes-cradle-ss-3000cp.toml";
  const bool plot = gnuplot_available();
  const auto r = run_pendular("collide " + example + " --json --models easo,davis-pgt" +
                              (plot ? " --plot " + png.string() : ""));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output.substr(r.output.find('[')));
  ASSERT_EQ(j.size(), 2U);
  EXPECT_EQ(j[0]["model"], "easo/hertz");
  EXPECT_EQ(j[1]["model"], "davis-pgt/hertz");
  EXPECT_NEAR(j[0]["stokes"].get<double>(), 2.70, 0.01);
  if (plot) {
    EXPECT_GT(std::filesystem::file_size(png), 1000U);
    EXPECT_TRUE(std::filesystem::exists(dir.dir() / "figs" / "fig3-easo.csv"));
    EXPECT_TRUE(std::filesystem::exists(dir.dir() / "figs" / "fig3-davis-pgt.csv"));
  }
}

TEST(Cli, UnknownModelInModelsListsTheValidOnes) {
  const auto r = run_pendular("collide --models easo,nase");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown model 'nase'; valid: dry, easo, washino, davis-og, davis-pgt"),
            std::string::npos)
      << r.output;
}

TEST(Cli, UnknownSubcommandIsAUsageError) {
  EXPECT_EQ(run_pendular("collid").exit_code, 2);
}

}  // namespace
}  // namespace pendular

namespace pendular {
namespace {

TEST(CliTimeStep, CheckReportsEveryLimitAndForceOverrides) {
  const std::string example =
      std::string{PENDULAR_SOURCE_DIR} + "/examples/stokes-cradle-ss-3000cp.toml";
  const auto ok = testing::run_pendular("check " + example + " --set model.name=easo");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  for (const char* limit : {"solid contact", "Rayleigh", "lubrication relaxation", "stable step"})
    EXPECT_NE(ok.output.find(limit), std::string::npos) << limit << "\n" << ok.output;
  // Davis: no solid contact, but the rebound gap must be resolved.
  const auto davis = testing::run_pendular("check " + example + " --set run.time_step=5e-5");
  EXPECT_EQ(davis.exit_code, 2);
  EXPECT_NE(davis.output.find("rebound-gap crossing time scale"), std::string::npos)
      << davis.output;
  const auto forced =
      testing::run_pendular("check " + example + " --set run.time_step=5e-5 --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_NE(forced.output.find("warning: --force: time step 5e-05 s is too large"),
            std::string::npos)
      << forced.output;
  const auto lub = testing::run_pendular(
      "check " + example +
      " --set model.name=easo --set model.min_separation_ratio=1e-6 --set liquid.viscosity=1000");
  EXPECT_EQ(lub.exit_code, 2);
  EXPECT_NE(lub.output.find("lubrication relaxation time scale"), std::string::npos) << lub.output;
}

}  // namespace
}  // namespace pendular
