// The few-body scenarios and the [study] machinery: chain and pair layouts, the Stokes' cradle
// chain outcome (momentum conservation, Donahue et al.'s order of outcomes), the oblique
// restitution against the Davis OG closed form at the normal Stokes number, studies with their
// restart, and bad study input.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pendular/core/constants.hpp"
#include "pendular/scenario/few_body_layout.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

using testing::run_pendular;
using testing::TempFile;
namespace fs = std::filesystem;

using testing::slurp;

nlohmann::json summary_of(const fs::path& dir) {
  return nlohmann::json::parse(slurp(dir / "summary.json"));
}

/// The analysis result `name` of a run's summary.json.
nlohmann::json result_of(const nlohmann::json& summary, const std::string& name) {
  for (const auto& r : summary.at("analysis").at("results"))
    if (r.at("name") == name) return r;
  ADD_FAILURE() << "no result " << name;
  return {};
}

std::string run_args(const fs::path& scenario, const fs::path& out, const std::string& extra) {
  return fmt::format("run {} --quiet --set 'output.directory=\"{}\"' {}", scenario.string(),
                     out.string(), extra);
}

const std::string examples = PENDULAR_SOURCE_DIR "/examples/scenarios/";

TEST(FewBodyLayout, ChainSpheresAreSpacedByTheGivenGaps) {
  ChainLayout c;
  c.count = 4;
  c.radius = 0.01;
  c.origin = {1.0, 2.0, 3.0};
  c.axis = {0.0, 1.0, 0.0};
  c.striker_gap = 1e-3;
  c.target_gap = 2e-6;
  c.striker_speed = 0.3;
  const auto s = chain_spheres(c);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_NEAR(norm(s[1].position - s[0].position) - 0.02, 1e-3, 1e-15);
  for (std::size_t k = 2; k < 4; ++k)
    EXPECT_NEAR(norm(s[k].position - s[k - 1].position) - 0.02, 2e-6, 1e-15);
  EXPECT_NEAR(norm(s[1].position - c.origin), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(s[0].velocity.y, 0.3);
  EXPECT_DOUBLE_EQ(norm(s[2].velocity), 0.0);
}

TEST(FewBodyLayout, PairMeetsAtTheImpactAngle) {
  PairLayout p;
  p.radius = 0.01;
  p.start_gap = 5e-4;
  p.impact_angle = 0.6;
  p.impact_speed = 1.0;
  const auto s = oblique_pair_spheres(p);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(norm(s[1].position - s[0].position) - 0.02, 5e-4, 1e-15);
  // The line of motion passes the target's centre at b = 2 r sin(angle): at first contact the
  // line of centres makes the impact angle with the velocity.
  const Vec3 d = s[1].position - s[0].position;
  const double along = dot(d, p.axis);
  const double b = std::sqrt(dot(d, d) - along * along);
  EXPECT_NEAR(b, 0.02 * std::sin(0.6), 1e-15);
  EXPECT_NEAR(std::asin(b / 0.02), 0.6, 1e-12);
}

TEST(StokesCradleChain, ConservesMomentumAndFollowsDonahuesOrderOfOutcomes) {
  TempFile marker("x", "");
  const fs::path out = marker.dir() / "chain";
  // Four speeds spanning the study of the shipped example.
  const auto ran = run_pendular(run_args(examples + "stokes-cradle-chain.toml", out,
                                         "--set 'study.values=[0.05, 0.16, 0.5, 2.0]'"));
  ASSERT_EQ(ran.exit_code, 0) << ran.output;
  std::vector<std::string> outcomes;
  for (int k = 0; k < 4; ++k) {
    const nlohmann::json s = summary_of(out / fmt::format("study-{:02}", k));
    double momentum = 0.0;  // equal masses: the sum of v_k / v0 is conserved, = 1
    for (int q = 1; q <= 3; ++q)
      momentum += result_of(s, fmt::format("v{}_over_v0", q)).at("value").get<double>();
    EXPECT_NEAR(momentum, 1.0, 1e-9) << "run " << k;
    outcomes.push_back(result_of(s, "outcome").at("text").get<std::string>());
  }
  // Far below the critical Stokes number everything sticks: all three move at v0/3.
  EXPECT_EQ(outcomes[0], "agglomerated");
  const nlohmann::json slow = summary_of(out / "study-00");
  for (int q = 1; q <= 3; ++q) {
    EXPECT_NEAR(result_of(slow, fmt::format("v{}_over_v0", q)).at("value").get<double>(), 1.0 / 3.0,
                1e-6);
  }
  // Donahue et al. (2010): agglomerated, then the reverse Newton's cradle, then separated as the
  // striker speed rises; far above it the collisions are nearly dry and everything separates.
  EXPECT_EQ(outcomes[1], "reverse_newtons_cradle");
  EXPECT_EQ(outcomes[3], "separated");
  const std::string table = slurp(out / "study.csv");
  EXPECT_EQ(table.rfind("insert[0].striker_speed,outcome,pattern,", 0), 0u) << table;
  EXPECT_TRUE(fs::exists(out / "study.png"));
  EXPECT_TRUE(fs::exists(out / "study-01" / "chain_outcome.png"));
  EXPECT_TRUE(fs::exists(out / "study-01" / "chain_outcome.csv"));
}

/// Two SS spheres with 0.1 mm films colliding at 0.5 m/s at `angle` under Davis OG (no solid
/// contact and no tangential force: the normal motion is the head-on problem at u0 cos(angle)).
std::string oblique_davis(double angle) {
  return fmt::format(R"(name = "oblique-davis"
[domain]
lo = [-0.08, -0.05, -0.05]
hi = [0.12, 0.08, 0.05]
[particles]
density = 7960.0
youngs_modulus = 2e11
poisson_ratio = 0.35
restitution = 0.9
[model]
name = "davis-og"
min_gap_ratio = 0.2
[liquid]
viscosity = 3.0
[simulation]
time_step = 1e-6
duration = 0.01
gravity = [0.0, 0.0, 0.0]
[output]
vtk_interval = 0.0
checkpoint_interval = 0.0
progress = false
[[insert]]
method = "pair"
radius = 0.0127
start_gap = 0.3e-3
impact_speed = 0.5
impact_angle = {}
film_thickness = 0.1e-3
[analysis]
kind = "restitution"
interval = 1e-6
)",
                     angle);
}

TEST(ObliqueCollision, NormalRestitutionIsTheHeadOnClosedFormAtTheNormalStokesNumber) {
  const double r = 0.0127;
  const double m = 7960.0 * 4.0 / 3.0 * pi * r * r * r;
  const double m_eff = m / 2.0;
  const double r_eff = r / 2.0;
  const double integral = 0.4894;  // I(h_min = 0.2 H), docs/physics.md §5
  for (const double angle : {0.0, 0.5, 1.0}) {
    TempFile scenario("oblique.toml", oblique_davis(angle));
    const fs::path out = scenario.dir() / "out";
    const auto ran = run_pendular(run_args(scenario.path(), out, ""));
    ASSERT_EQ(ran.exit_code, 0) << ran.output;
    const nlohmann::json s = summary_of(out);
    const double st = m_eff * 0.5 * std::cos(angle) / (6.0 * pi * 3.0 * r_eff * r_eff);
    const double expected = 0.9 * (1.0 - integral / st) - integral / st;
    EXPECT_EQ(result_of(s, "outcome").at("text"), "rebound") << angle;
    // The line of centres turns by about 1e-2 rad during the film contact at 1 rad; 5e-3 covers
    // that and the sampling of the closest approach.
    EXPECT_NEAR(result_of(s, "normal_restitution").at("value").get<double>(), expected, 5e-3)
        << "angle " << angle << ", St_n " << st;
    if (angle > 0.0) {
      // No tangential force acts: the contact points keep their tangential speed.
      EXPECT_NEAR(result_of(s, "tangential_restitution").at("value").get<double>(), 1.0, 1e-2)
          << angle;
    } else {
      EXPECT_TRUE(result_of(s, "tangential_restitution").at("value").is_null());
    }
    EXPECT_TRUE(fs::exists(out / "restitution.csv"));
    EXPECT_TRUE(fs::exists(out / "restitution.png"));
  }
}

TEST(Study, RestartSkipsCompletedRunsAndKeepsTheTable) {
  TempFile scenario("oblique.toml", oblique_davis(0.3) + R"(
[study]
key = "insert[0].impact_speed"
values = [0.3, 0.6]
)");
  const fs::path out = scenario.dir() / "out";
  const auto first = run_pendular(run_args(scenario.path(), out, ""));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string table = slurp(out / "study.csv");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 3) << table;
  const auto written = fs::last_write_time(out / "study-00" / "summary.json");
  const auto again = run_pendular(run_args(scenario.path(), out, "--restart"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(fs::last_write_time(out / "study-00" / "summary.json"), written);
  EXPECT_EQ(slurp(out / "study.csv"), table);
  // A faster impact rebounds with a larger restitution (the closed form grows with St).
  const double slow = result_of(summary_of(out / "study-00"), "normal_restitution")["value"];
  const double fast = result_of(summary_of(out / "study-01"), "normal_restitution")["value"];
  EXPECT_LT(slow, fast);
}

// [study] replicates = K: each value run K times, replicate r with every random insertion's
// seed moved on by r; study.csv holds each value's mean and standard error (s/√K) of every
// numeric result, study-runs.csv every run.
/// A column of the first row of a study's study.csv.
double study_value(const fs::path& out, const std::string& name) {
  std::istringstream table(slurp(out / "study.csv"));
  std::string header;
  std::string first;
  std::getline(table, header);
  std::getline(table, first);
  std::istringstream h(header);
  std::istringstream row(first);
  std::string cell;
  std::string value;
  while (std::getline(h, cell, ',') && std::getline(row, value, ','))
    if (cell == name) return std::stod(value);
  ADD_FAILURE() << "no column " << name << " in " << header;
  return std::nan("");
}

TEST(Study, ReplicatesRunEachValueWithMovedSeedsAndReportMeanAndStandardError) {
  TempFile scenario("bed.toml", R"(
[domain]
lo = [0.0, 0.0, -0.001]
hi = [0.006, 0.006, 0.012]
periodic = [true, true, false]
[particles]
density = 2500.0
youngs_modulus = 1e7
poisson_ratio = 0.3
restitution = 0.5
friction = 0.5
[model]
name = "dry"
[simulation]
time_step = 4e-6
steps = 300
[[wall]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
[[insert]]
method = "random"
region = "box"
lo = [0.0, 0.0, 0.0005]
hi = [0.006, 0.006, 0.011]
radius = 0.0005
count = 40
[analysis]
kind = "profile"
lo = [0.0, 0.0, 0.0]
hi = [0.006, 0.006, 0.005]
bins = 1
[study]
key = "particles.friction"
values = [0.2, 0.8]
replicates = 3
)");
  const fs::path out = scenario.dir() / "out";
  const auto r = run_pendular(run_args(scenario.path(), out, ""));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* dir : {"study-00-r0", "study-00-r2", "study-01-r1"})
    EXPECT_TRUE(fs::exists(out / dir / "summary.json")) << dir;
  EXPECT_EQ(slurp(out / "study-00-r0" / "scenario.toml").find("seed ="), std::string::npos);
  EXPECT_NE(slurp(out / "study-00-r2" / "scenario.toml").find("seed = 3"), std::string::npos);
  // The replicates differ (other draws: the packing fraction of the lower half counts the
  // spheres centred there), and study.csv holds their mean and standard error.
  std::vector<double> fractions;
  for (const char* dir : {"study-00-r0", "study-00-r1", "study-00-r2"})
    fractions.push_back(result_of(summary_of(out / dir), "packing_fraction")["value"]);
  EXPECT_NE(fractions[0], fractions[1]);
  const double mean = (fractions[0] + fractions[1] + fractions[2]) / 3.0;
  double squares = 0.0;
  for (const double f : fractions) squares += (f - mean) * (f - mean);
  const double sem = std::sqrt(squares / 2.0 / 3.0);
  const auto column = [&](const std::string& name) { return study_value(out, name); };
  EXPECT_EQ(column("replicates"), 3.0);
  EXPECT_NEAR(column("packing_fraction"), mean, 1e-8 * mean);
  EXPECT_NEAR(column("packing_fraction_sem"), sem, 1e-6 * mean);
  const std::string runs = slurp(out / "study-runs.csv");
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 7) << runs;
  EXPECT_EQ(runs.substr(0, runs.find(',', runs.find(',') + 1)), "particles.friction,replicate");
}

// The drum of triangles (rotating-drum-mesh.toml, a 72-sided prism) against the analytic
// cylinder (rotating-drum.toml), dry, each three times with the lattice's jitter drawn again, in
// a thinner slab (6 mm, ~980 beads) and 0.6 s (the angle averaged over 0.3-0.6 s) to be brief:
// the two mean angles of repose agree within twice the standard error of their difference. One
// thread: each run repeats bit for bit, so the check does too.
TEST(Study, ADrumOfTrianglesHasTheAnalyticDrumsAngleOfRepose) {
  TempFile dir("drums", "");
  const std::string smaller =
      "--set 'study.values=[0.0]' --set study.replicates=3 --set simulation.threads=1 "
      "--set 'domain.hi=[0.031, 0.006, 0.031]' --set insert[0].height=0.006 "
      "--set insert[0].count=1200 --set simulation.duration=0.6 --set analysis.average_from=0.5";
  std::array<double, 2> angle{};
  std::array<double, 2> error{};
  const std::array<std::string, 2> files = {"rotating-drum.toml", "rotating-drum-mesh.toml"};
  for (std::size_t k = 0; k < 2; ++k) {
    const fs::path out = dir.dir() / files[k];
    const auto r = run_pendular(run_args(examples + files[k], out, smaller));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    angle[k] = study_value(out, "repose_angle_deg");
    error[k] = study_value(out, "repose_angle_sem_deg");
    EXPECT_GT(angle[k], 25.0);  // a dry glass-bead drum's angle: a real surface was measured
    EXPECT_LT(angle[k], 38.0);
    EXPECT_GT(error[k], 0.0);
  }
  const double difference = std::abs(angle[1] - angle[0]);
  EXPECT_LT(difference, 2.0 * std::hypot(error[0], error[1]))
      << "cylinder " << angle[0] << " +- " << error[0] << ", triangles " << angle[1] << " +- "
      << error[1];
}

TEST(Study, AResultNameThatIsNoneOfTheAnalysisIsRefusedAfterTheFirstRun) {
  TempFile scenario("oblique.toml", oblique_davis(0.3) + R"(
[study]
key = "insert[0].impact_speed"
values = [0.3, 0.6]
plot = ["nope"]
)");
  const fs::path out = scenario.dir() / "out";
  const auto r = run_pendular(run_args(scenario.path(), out, ""));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("key 'study.plot': 'nope' is not a result of the restitution analysis; "
                          "its results are normal_restitution"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out / "study-01"));  // stopped after the first run
}

TEST(Study, BadKeysAndValuesAreRefusedBeforeTheFirstRun) {
  TempFile scenario("oblique.toml", oblique_davis(0.3) + R"(
[study]
key = "insert[0].impact_sped"
values = [0.3, 0.6]
)");
  const auto misspelt = run_pendular(run_args(scenario.path(), scenario.dir() / "out", ""));
  EXPECT_EQ(misspelt.exit_code, 2) << misspelt.output;
  EXPECT_NE(misspelt.output.find("insert[0].impact_sped"), std::string::npos) << misspelt.output;
  EXPECT_NE(misspelt.output.find("did you mean 'impact_speed'"), std::string::npos)
      << misspelt.output;
  EXPECT_FALSE(fs::exists(scenario.dir() / "out" / "study-00"));

  const auto out_of_range = run_pendular(
      run_args(scenario.path(), scenario.dir() / "out",
               "--set study.key=insert[0].impact_angle --set 'study.values=[0.1, 2.0]'"));
  EXPECT_EQ(out_of_range.exit_code, 2) << out_of_range.output;
  EXPECT_NE(out_of_range.output.find("insert[0].impact_angle"), std::string::npos)
      << out_of_range.output;
  EXPECT_NE(out_of_range.output.find("out of range"), std::string::npos) << out_of_range.output;

  const auto no_table = run_pendular(
      run_args(scenario.path(), scenario.dir() / "out", "--set insert[3].radius=0.01"));
  EXPECT_EQ(no_table.exit_code, 2) << no_table.output;
  EXPECT_NE(no_table.output.find("there are 1 [[insert]] tables"), std::string::npos)
      << no_table.output;
}

TEST(Analysis, NeedsTheInsertionMethodItAnalyses) {
  std::string text = oblique_davis(0.3);
  text.replace(text.find("kind = \"restitution\""), 20, "kind = \"chain_outcome\"");
  TempFile scenario("wrong.toml", text);
  const auto ran = run_pendular("check " + scenario.path().string());
  EXPECT_EQ(ran.exit_code, 2) << ran.output;
  EXPECT_NE(ran.output.find("analysis.kind"), std::string::npos) << ran.output;
  EXPECT_NE(ran.output.find("method = \"chain\""), std::string::npos) << ran.output;
}

}  // namespace
}  // namespace pendular

namespace pendular {
namespace {

// The shipped oblique scenario in small: two angles of its study. Head-on the easo pair is the
// constant dashpot of docs/physics.md §5, e = e_d - 0.40/St at St = 7.5; at 40 degrees e_n is lower
// (normal St 5.7) and the contact points slide back (e_t < 0, the sticking regime).
TEST(ObliqueCollision, ShippedScenarioInSmall) {
  TempFile marker("x", "");
  const fs::path out = marker.dir() / "oblique";
  const auto ran = run_pendular(run_args(examples + "oblique-wet-collision.toml", out,
                                         "--set 'study.values=[0.0, 0.69813]'"));
  ASSERT_EQ(ran.exit_code, 0) << ran.output;
  const nlohmann::json head_on = summary_of(out / "study-00");
  const nlohmann::json oblique = summary_of(out / "study-01");
  EXPECT_NEAR(result_of(head_on, "normal_restitution")["value"].get<double>(), 0.9 - 0.40 / 7.5,
              5e-3);
  EXPECT_LT(result_of(oblique, "normal_restitution")["value"].get<double>(),
            result_of(head_on, "normal_restitution")["value"].get<double>());
  EXPECT_LT(result_of(oblique, "tangential_restitution")["value"].get<double>(), 0.0);
  EXPECT_EQ(result_of(oblique, "outcome")["text"], "rebound");
  EXPECT_TRUE(fs::exists(out / "study.png"));
  EXPECT_TRUE(fs::exists(out / "study-01" / "restitution.png"));
}

}  // namespace
}  // namespace pendular
