// The pendular program end to end: exit codes, messages, JSON contract, outputs.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.hpp"

namespace pendular {
namespace {

using testing::run_pendular;
using testing::TempFile;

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

TEST(Cli, UnknownSubcommandIsAUsageError) {
  EXPECT_EQ(run_pendular("collid").exit_code, 2);
}

}  // namespace
}  // namespace pendular
