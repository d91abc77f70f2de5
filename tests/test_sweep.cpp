// The sweep: Stokes-range parsing, job building, parallel = serial, the CSV contract, the plots
// and the `pendular sweep` command.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "pendular/core/atomic_file.hpp"
#include "pendular/core/constants.hpp"
#include "pendular/core/error.hpp"
#include "pendular/experiments/sweep.hpp"
#include "pendular/experiments/sweep_critical.hpp"
#include "pendular/experiments/sweep_output.hpp"
#include "pendular/liquid/viscous.hpp"
#include "pendular/reports/collision_output.hpp"
#include "pendular/reports/plot.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

using testing::run_pendular;
using testing::TempFile;

using testing::slurp;

bool is_png(const std::filesystem::path& p) {
  const std::string bytes = slurp(p);
  return bytes.size() > 1000 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

SweepCase dry_case(const std::string& name, double restitution) {
  Config c = Config::defaults();
  c.apply_override(fmt::format("contact.restitution={}", restitution));
  c.validate();
  return {name, c};
}

std::vector<double> few_speeds() {
  return {0.05, 0.1, 0.2, 0.4, 0.8};
}

TEST(StokesRange, ParsesMinMaxCount) {
  const StokesRange r = parse_stokes_range("0.2:12:24");
  EXPECT_EQ(r.min, 0.2);
  EXPECT_EQ(r.max, 12.0);
  EXPECT_EQ(r.count, 24U);
  const StokesRange one = parse_stokes_range("2.7:2.7:1");
  EXPECT_EQ(one.count, 1U);
  EXPECT_EQ(parse_stokes_range("1e-1:1E1:3").max, 10.0);
}

TEST(StokesRange, ValuesAreLogSpacedWithExactEnds) {
  const std::vector<double> v = stokes_values(parse_stokes_range("0.2:12:24"));
  ASSERT_EQ(v.size(), 24U);
  EXPECT_EQ(v.front(), 0.2);
  EXPECT_EQ(v.back(), 12.0);
  const double ratio = std::pow(12.0 / 0.2, 1.0 / 23.0);
  for (std::size_t i = 1; i < v.size(); ++i) EXPECT_NEAR(v[i] / v[i - 1], ratio, 1e-12);
  EXPECT_EQ(stokes_values(parse_stokes_range("3:3:1")), std::vector<double>{3.0});
}

TEST(StokesRange, BadSyntaxIsAClearInputError) {
  for (const char* bad : {"", "1:2", "1:2:3:4", "a:2:3", "1:b:3", "1:2:c", "0:2:3", "-1:2:3",
                          "2:1:3", "1:2:0", "1:2:-3", "1:2:1.5", "1:2:1", "1:inf:3", "1::3"}) {
    try {
      (void)parse_stokes_range(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("--stokes"), std::string::npos) << msg;
      EXPECT_NE(msg.find("MIN:MAX:N"), std::string::npos) << msg;
    }
  }
}

TEST(Sweep, SpeedForStokesInvertsTheStokesNumber) {
  // docs/physics.md §4: 25.4 mm stainless-steel spheres, 3 Pa s, 0.18 m/s give St = 2.70.
  Config c = Config::defaults();
  c.apply_override("liquid.viscosity=3");
  const double r = 0.0127;
  const double m = 4.0 / 3.0 * pi * r * r * r * 7960.0;
  EXPECT_DOUBLE_EQ(effective_mass(c), m / 2.0);
  EXPECT_DOUBLE_EQ(effective_radius(c), r / 2.0);
  const double st = (m / 2.0) * 0.18 / (6.0 * pi * 3.0 * (r / 2.0) * (r / 2.0));
  EXPECT_NEAR(st, 2.70, 0.005);
  EXPECT_NEAR(speed_for_stokes(c, st), 0.18, 1e-12);
  EXPECT_NEAR(speed_for_stokes(c, 2.0 * st), 0.36, 1e-12);
}

TEST(Sweep, JobsNestCasesThenModelsThenPoints) {
  const std::vector<SweepCase> cases = {dry_case("a", 0.9), dry_case("b", 0.5)};
  const auto jobs = sweep_jobs(cases, {}, {.speeds = few_speeds(), .stokes = {}});
  ASSERT_EQ(jobs.size(), 10U);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(jobs[i].case_name, i < 5 ? "a" : "b");
    EXPECT_EQ(jobs[i].spec.impact_speed, few_speeds()[i % 5]);
    EXPECT_EQ(jobs[i].spec.restitution, i < 5 ? 0.9 : 0.5);
  }
  // No points: each case's own sphere1.speed.
  const auto own = sweep_jobs(cases, {}, {});
  ASSERT_EQ(own.size(), 2U);
  EXPECT_EQ(own[0].spec.impact_speed, 0.18);
}

TEST(Sweep, ParallelResultsEqualSerialRunsInJobOrder) {
  const std::vector<SweepCase> cases = {dry_case("a", 0.9), dry_case("b", 0.5)};
  const auto jobs = sweep_jobs(cases, {}, {.speeds = few_speeds(), .stokes = {}});
  std::vector<std::pair<std::size_t, std::size_t>> calls;
  const auto points = run_sweep(
      jobs, 3, [&](std::size_t done, std::size_t total) { calls.emplace_back(done, total); });
  ASSERT_EQ(points.size(), jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const CollisionResult serial = run_collision(jobs[i].spec);
    const SweepPoint& p = points[i];
    EXPECT_EQ(p.case_name, jobs[i].case_name);
    EXPECT_EQ(p.model, "dry");
    EXPECT_EQ(p.speed, jobs[i].spec.impact_speed);
    EXPECT_EQ(p.restitution, serial.restitution) << i;  // bitwise: same code, same inputs
    EXPECT_EQ(p.steps, serial.steps) << i;
    EXPECT_EQ(p.outcome, CollisionOutcome::rebound);
    EXPECT_NEAR(p.restitution, jobs[i].spec.restitution, 2e-4);
    EXPECT_TRUE(std::isnan(p.stokes)) << "a dry run at a given speed has no St";
    EXPECT_EQ(p.film_thickness1, 0.0);
    EXPECT_EQ(p.film_thickness2, 0.0);
  }
  // One thread gives the same table.
  const auto one = run_sweep(jobs, 1);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(one[i].restitution, points[i].restitution);
    EXPECT_EQ(one[i].steps, points[i].steps);
  }
  // Progress: (0, n) first, then every count up to n once, serialized.
  ASSERT_EQ(calls.size(), jobs.size() + 1);
  for (std::size_t i = 0; i < calls.size(); ++i) {
    EXPECT_EQ(calls[i].first, i);
    EXPECT_EQ(calls[i].second, jobs.size());
  }
}

TEST(Sweep, BadPointsAreInputErrorsBeforeAnythingRuns) {
  const std::vector<SweepCase> cases = {dry_case("a", 0.9)};
  EXPECT_THROW((void)sweep_jobs(cases, {}, {.speeds = {0.1}, .stokes = {1.0}}), InputError);
  EXPECT_THROW((void)sweep_jobs(cases, {}, {.speeds = {-0.1}, .stokes = {}}), InputError);
  EXPECT_THROW((void)sweep_jobs(cases, {}, {.speeds = {std::nan("")}, .stokes = {}}), InputError);
  try {
    (void)sweep_jobs(cases, {}, {.speeds = {0.1, 500.0}, .stokes = {}});
    ADD_FAILURE() << "accepted 500 m/s";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("case 'a'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("speed 500 m/s"), std::string::npos) << msg;
    EXPECT_NE(msg.find("(0, 100] m/s"), std::string::npos) << msg;
  }
}

SweepCase wet_case() {
  Config c =
      Config::load(std::string{PENDULAR_SOURCE_DIR} + "/examples/stokes-cradle-ss-3000cp.toml");
  c.validate();
  return {"ss", c};
}

// A --models entry may name a composition by its parts, the name results give it: it runs as
// the case file with every slot set, bit for bit, and sweep.csv names it so.
TEST(Sweep, ACompositionByItsPartsRunsAsTheSlotsSetInTheFile) {
  const std::string composition = "davis+glass-transition+washino+rabinovich+none";
  const std::vector<double> stokes = {1.2, 2.5, 6.0};
  const auto by_name =
      run_sweep(sweep_jobs({wet_case()}, {composition}, {.speeds = {}, .stokes = stokes}), 1);
  Config file = wet_case().config;
  for (const char* a : {"model.capillary=rabinovich", "model.bridge_volume=washino"})
    file.apply_override(a);
  file.validate();
  const auto by_file =
      run_sweep(sweep_jobs({{"ss", file}}, {}, {.speeds = {}, .stokes = stokes}), 1);
  ASSERT_EQ(by_name.size(), by_file.size());
  for (std::size_t k = 0; k < by_name.size(); ++k) {
    EXPECT_EQ(by_name[k].model, composition);
    EXPECT_EQ(by_file[k].model, "davis-pgt");  // the case's own model keeps its name
    EXPECT_EQ(by_name[k].restitution, by_file[k].restitution) << k;
    EXPECT_EQ(by_name[k].steps, by_file[k].steps) << k;
  }
  EXPECT_GT(by_name.back().restitution, 0.0);
}

TEST(Sweep, ABadCompositionNamesThePartAndTheForm) {
  const auto message = [](const std::string& model) {
    try {
      (void)sweep_jobs({wet_case()}, {model}, {.speeds = {}, .stokes = {2.0}});
    } catch (const InputError& e) {
      return std::string{e.what()};
    }
    return std::string{"accepted"};
  };
  EXPECT_NE(message("davis+contact").find("has 2 parts"), std::string::npos);
  const std::string wrong = message("davis+glass+washino+rabinovich+none");
  EXPECT_NE(wrong.find("part 2 (model.rebound) is 'glass'"), std::string::npos) << wrong;
  EXPECT_NE(wrong.find("glass-transition"), std::string::npos) << wrong;
  EXPECT_NE(message("nase+contact+none+none+none").find("acts through a liquid bridge"),
            std::string::npos);
}

TEST(Sweep, RunFailuresNameTheJob) {
  std::vector<SweepCase> cases = {dry_case("a", 0.9)};
  auto jobs = sweep_jobs(cases, {}, {.speeds = {0.1, 0.2}, .stokes = {}});
  jobs[1].spec.time_step = 1e-3;  // refused by run_collision
  try {
    (void)run_sweep(jobs, 2);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string{e.what()}.find("case 'a', model 'dry', speed 0.2 m/s"), std::string::npos)
        << e.what();
  }
}

TEST(SweepCsv, HeaderColumnsCommentsAndRoundTrip) {
  const std::vector<SweepCase> cases = {dry_case("a", 0.9), dry_case("b, quoted", 0.5)};
  const auto jobs = sweep_jobs(cases, {}, {.speeds = {0.1, 0.3}, .stokes = {}});
  const auto points = run_sweep(jobs, 2);
  const std::string csv = sweep_csv(points, cases, {"pendular sweep --speeds 0.1,0.3", 1.5, 2});

  std::istringstream in(csv);
  std::vector<std::string> comments;
  std::string header;
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with('#')) {
      ASSERT_TRUE(header.empty()) << "comment after the header: " << line;
      comments.push_back(line);
    } else if (header.empty()) {
      header = line;
    } else {
      rows.push_back(line);
    }
  }
  EXPECT_EQ(header,
            "case,model,viscosity,film_thickness1,film_thickness2,speed,stokes,restitution,outcome,"
            "rebound_time,steps");
  ASSERT_EQ(rows.size(), 4U);
  EXPECT_TRUE(rows[0].starts_with("a,dry,")) << rows[0];
  EXPECT_TRUE(rows[2].starts_with("\"b, quoted\",dry,")) << rows[2];
  EXPECT_NE(csv.find("# command: pendular sweep --speeds 0.1,0.3\n"), std::string::npos);
  EXPECT_NE(csv.find("# timing: 4 runs in 1.500 s"), std::string::npos);
  EXPECT_NE(csv.find("# case 'a'"), std::string::npos);
  EXPECT_NE(csv.find("# restitution = 0.5  # --set contact.restitution=0.5"), std::string::npos);

  TempFile file("sweep.csv", csv);
  const auto back = read_sweep_csv(file.path());
  ASSERT_EQ(back.size(), points.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].case_name, points[i].case_name);
    EXPECT_EQ(back[i].model, points[i].model);
    EXPECT_EQ(back[i].outcome, points[i].outcome);
    EXPECT_EQ(back[i].steps, points[i].steps);
    EXPECT_NEAR(back[i].restitution, points[i].restitution, 1e-9);
    EXPECT_EQ(back[i].speed, points[i].speed);
    EXPECT_TRUE(std::isnan(back[i].stokes));
  }
}

TEST(SweepCsv, MalformedTableNamesFileAndLine) {
  TempFile file("bad.csv", "# c\nnot,the,header\n");
  try {
    (void)read_sweep_csv(file.path());
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string{e.what()}.find("bad.csv:2: error"), std::string::npos) << e.what();
  }
}

TEST(Plot, SweepFigureIsANonEmptyPng) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  const std::vector<SweepCase> cases = {dry_case("a", 0.9), dry_case("b", 0.5)};
  const auto points = run_sweep(sweep_jobs(cases, {}, {.speeds = few_speeds(), .stokes = {}}), 2);
  TempFile file("sweep.csv", sweep_csv(points, cases, {"test", 0.0, 2}));
  const auto dir = file.dir();
  const PlotFiles f = plot_sweep(file.path(), dir / "fig4.png", dir / "fig4.svg");
  EXPECT_TRUE(is_png(dir / "fig4.png"));
  EXPECT_NE(slurp(dir / "fig4.svg").find("<svg"), std::string::npos);
  EXPECT_EQ(f.script, dir / "fig4.gp");
  EXPECT_NE(slurp(f.script).find("set multiplot layout 1,2"), std::string::npos);
  EXPECT_NE(slurp(f.data).find("# case 'b', model 'dry'"), std::string::npos);
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST(Plot, TrajectoryFigureIsANonEmptyPng) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  const Config config = Config::defaults();
  std::vector<TrajectorySample> samples;
  (void)run_collision(collision_spec_from(config), &samples);
  TempFile file("dry.csv", trajectory_csv(samples, config));
  const auto dir = file.dir();
  const PlotFiles f = plot_trajectories({{file.path(), ""}, {file.path(), "again"}},
                                        dir / "fig3.png", dir / "fig3.svg");
  EXPECT_TRUE(is_png(dir / "fig3.png"));
  const std::string script = slurp(f.script);
  EXPECT_NE(script.find("title 'dry'"), std::string::npos) << "label from model.name";
  EXPECT_NE(script.find("title 'again'"), std::string::npos);
  EXPECT_NE(script.find("dt 2"), std::string::npos) << "sphere 2 dashed";
}

TEST(Plot, MissingGnuplotIsARuntimeFailureAfterWritingTheScript) {
  const std::vector<SweepCase> cases = {dry_case("a", 0.9)};
  const auto points = run_sweep(sweep_jobs(cases, {}, {.speeds = {0.1}, .stokes = {}}), 1);
  TempFile file("sweep.csv", sweep_csv(points, cases, {"test", 0.0, 1}));
  const auto dir = file.dir();
  try {
    (void)plot_sweep(file.path(), dir / "fig4.png", dir / "fig4.svg",
                     {.gnuplot = "/no/such/gnuplot"});
    ADD_FAILURE() << "no error";
  } catch (const RuntimeFailure& e) {
    EXPECT_NE(std::string{e.what()}.find("'/no/such/gnuplot' not found"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "fig4.gp"));
  EXPECT_FALSE(std::filesystem::exists(dir / "fig4.png"));
}

TEST(Plot, GnuplotErrorsAreReported) {
  // `false` runs but fails: the message names the script.
  const std::vector<SweepCase> cases = {dry_case("a", 0.9)};
  const auto points = run_sweep(sweep_jobs(cases, {}, {.speeds = {0.1}, .stokes = {}}), 1);
  TempFile file("sweep.csv", sweep_csv(points, cases, {"test", 0.0, 1}));
  const auto dir = file.dir();
  if (!gnuplot_available("false")) GTEST_SKIP() << "no `false` program";
  try {
    (void)plot_sweep(file.path(), dir / "fig4.png", dir / "fig4.svg", {.gnuplot = "false"});
    ADD_FAILURE() << "no error";
  } catch (const RuntimeFailure& e) {
    EXPECT_NE(std::string{e.what()}.find("gnuplot failed on"), std::string::npos) << e.what();
    EXPECT_NE(std::string{e.what()}.find("exit status 1"), std::string::npos) << e.what();
  }
}

TEST(CliSweep, WritesTheTableAndTheFigure) {
  // An explicit case: the built-in default sweep (no CONFIG) is the paper's, too long for a test.
  TempFile dir("unused", "");
  const auto out = dir.dir() / "sweep-out";
  const bool plot = gnuplot_available();
  const std::string example = std::string{PENDULAR_SOURCE_DIR} + "/examples/stokes-cradle-ss.toml";
  const auto r =
      run_pendular("sweep " + example + " --speeds 0.1,0.2 --set contact.restitution=0.8 --out " +
                   out.string() + (plot ? "" : " --no-plot"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 case × 1 model × 2 points = 2 runs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find((out / "sweep.csv").string()), std::string::npos) << r.output;
  const std::string csv = slurp(out / "sweep.csv");
  EXPECT_NE(csv.find("# command: pendular sweep " + example +
                     " --speeds 0.1,0.2 --set contact.restitution=0.8"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("\nstokes-cradle-ss,dry,"), std::string::npos) << csv;
  if (plot) {
    EXPECT_TRUE(is_png(out / "fig4.png"));
  }
  EXPECT_EQ(r.output.find('\r'), std::string::npos) << "no progress bar when stderr is no tty";
}

TEST(CliSweep, AWetCaseAloneRunsThePapersGridAndSaysSo) {
  TempFile dir("unused", "");
  const std::string examples = std::string{PENDULAR_SOURCE_DIR} + "/examples/";
  const auto wet =
      run_pendular("sweep " + examples + "stokes-cradle-ss-3000cp.toml --no-plot --out " +
                   (dir.dir() / "wet").string());
  ASSERT_EQ(wet.exit_code, 0) << wet.output;
  EXPECT_NE(wet.output.find("1 case × 4 models × 40 points = 160 runs"), std::string::npos)
      << wet.output;
  EXPECT_NE(wet.output.find("the paper's grid: no --models or --stokes given"), std::string::npos)
      << wet.output;
  // One point only when asked; a dry case (no film) runs its own model at its own speed.
  const auto one = run_pendular("sweep " + examples +
                                "stokes-cradle-ss-3000cp.toml --models easo "
                                "--speeds 0.2 --no-plot --out " +
                                (dir.dir() / "one").string());
  EXPECT_NE(one.output.find("1 case × 1 model × 1 point = 1 run"), std::string::npos) << one.output;
  EXPECT_EQ(one.output.find("the paper's grid"), std::string::npos) << one.output;
  const auto dry = run_pendular("sweep " + examples + "stokes-cradle-ss.toml --no-plot --out " +
                                (dir.dir() / "dry").string());
  EXPECT_NE(dry.output.find("1 case × 1 model × 1 point = 1 run"), std::string::npos) << dry.output;
}

TEST(SweepCritical, TheBracketHoldsTheOutcomeChangeWithinTheTolerance) {
  // The paper's 3000 cP case: a coarse grid, then bisection to 1e-3; the collisions at the
  // bracket's ends must agglomerate and rebound, as the bisection says.
  std::vector<SweepCase> cases = {default_sweep_cases().front()};
  const std::vector<SweepJob> jobs = sweep_jobs(
      cases, {"easo", "davis-pgt"}, {.speeds = {}, .stokes = stokes_values({0.3, 6.0, 5})});
  const std::vector<SweepPoint> grid = run_sweep(jobs, 2);
  const std::vector<SweepCriticalStokes> found = find_critical_stokes(cases, grid, 1e-3, false, 2);
  ASSERT_EQ(found.size(), 2U);
  for (const SweepCriticalStokes& k : found) {
    SCOPED_TRACE(k.model);
    EXPECT_TRUE(k.note.empty()) << k.note;
    ASSERT_TRUE(std::isfinite(k.critical()));
    EXPECT_LE(k.upper / k.lower - 1.0, 1e-3);
    EXPECT_GT(k.collisions, 0U);
    const auto outcome_at = [&](double stokes) {
      return run_sweep_job(sweep_jobs(cases, {k.model}, {.speeds = {}, .stokes = {stokes}}).at(0))
          .outcome;
    };
    EXPECT_EQ(outcome_at(k.lower), CollisionOutcome::agglomerate);
    EXPECT_EQ(outcome_at(k.upper), CollisionOutcome::rebound);
  }
  // The table: the geometric mean of the bracket.
  const std::string csv = critical_stokes_csv(found);
  EXPECT_NE(csv.find(fmt::format("ss-3000cp,easo,{:.9g},", found[0].critical())), std::string::npos)
      << csv;
}

// davis-og in closed form (docs/physics.md §5): the films slow the approach from H to
// h_min = ratio H by u0 I/St with I = int_{h_min}^{H} (1 - h/H)^2/h dh, the rebound keeps
// e_dry of what is left and the return loses u0 I/St again, so the spheres part for
// St > St_c = I (1 + 1/e_dry). The bracket of `sweep --critical` (its default tolerance, 1e-3)
// holds St_c to within the integrator's own error, 5e-4 relative (measured: 2e-4).
TEST(SweepCritical, DavisOgFindsTheClosedFormCriticalStokes) {
  const std::vector<SweepCase> cases = default_sweep_cases();
  const std::vector<SweepJob> jobs =
      sweep_jobs(cases, {"davis-og"}, {.speeds = {}, .stokes = stokes_values({0.3, 6.0, 6})});
  const std::vector<SweepCriticalStokes> found =
      find_critical_stokes(cases, run_sweep(jobs, 2), 1e-3, false, 2);
  ASSERT_EQ(found.size(), cases.size());
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const Config& config = cases[c].config;
    const double film =
        config.real("sphere1.film_thickness") + config.real("sphere2.film_thickness");
    const double h_min = config.real("model.min_gap_ratio") * film;
    const double e_dry = config.real("contact.restitution");
    const double closed = davis_phi_integral(h_min, film, film) * (1.0 + 1.0 / e_dry);
    SCOPED_TRACE(cases[c].name);
    EXPECT_TRUE(found[c].note.empty()) << found[c].note;
    EXPECT_LE(found[c].upper / found[c].lower - 1.0, 1e-3);
    EXPECT_GE(closed, found[c].lower * (1.0 - 5e-4)) << "upper " << found[c].upper;
    EXPECT_LE(closed, found[c].upper * (1.0 + 5e-4)) << "lower " << found[c].lower;
  }
}

TEST(CliSweep, CriticalNeedsWetCases) {
  const auto r = run_pendular("sweep " PENDULAR_SOURCE_DIR
                              "/examples/stokes-cradle-ss.toml --critical --no-plot --out "
                              "/tmp/pendular-unused-critical");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--critical: error: the critical Stokes number needs wet cases"),
            std::string::npos)
      << r.output;
}

TEST(CliSweep, BadStokesSyntaxExitsWithUsage) {
  const auto r = run_pendular("sweep --stokes 0.2:12 --no-plot --out /tmp/pendular-unused");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--stokes 0.2:12: error"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("MIN:MAX:N"), std::string::npos) << r.output;
}

TEST(CliSweep, StokesAndSpeedsExcludeEachOther) {
  const auto r = run_pendular("sweep --stokes 1:2:2 --speeds 0.1 --no-plot");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

TEST(CliSweep, CaseFilesAreNamedByStem) {
  TempFile f("soft.toml", "[contact]\nrestitution = 0.6\n");
  const auto out = f.dir() / "o";
  const auto r =
      run_pendular("sweep " + f.path().string() + " --speeds 0.2 --no-plot --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = slurp(out / "sweep.csv");
  EXPECT_NE(csv.find("\nsoft,dry,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("# restitution = 0.6  # " + f.path().string() + ":2:15"), std::string::npos)
      << csv;
}

}  // namespace
}  // namespace pendular
