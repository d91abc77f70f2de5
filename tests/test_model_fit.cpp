// Model fitting: (St, e) points generated from davis-pgt with a known P_GT plus noise must give
// a 95% interval containing it; davis-og likewise for h_min/h_max; the ranking of --model all;
// parameter and data-file errors; the effective variance of points with St errors; the `fit`
// command.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pendular/core/error.hpp"
#include "pendular/experiments/model_fit.hpp"
#include "pendular/experiments/track_synthesis.hpp"
#include "pendular/reports/analysis_output.hpp"
#include "pendular/reports/plot.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

using testing::run_pendular;
using testing::TempFile;

const std::string example =
    std::string{PENDULAR_SOURCE_DIR} + "/examples/stokes-cradle-ss-3000cp.toml";

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return {};
}

std::vector<double> stokes_axis(double lo, double hi, std::size_t n) {
  std::vector<double> st;
  for (std::size_t i = 0; i < n; ++i)
    st.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / static_cast<double>(n - 1)));
  return st;
}

/// e of `model` with `key` = `value` at each St, plus Gaussian noise of `sigma`.
std::vector<Measurement> synthetic_points(const Config& c, const std::string& model,
                                          const std::string& key, double value,
                                          const std::vector<double>& st, double sigma,
                                          std::uint64_t seed) {
  const std::vector<CollisionResult> r = predict_restitution(c, model, {key}, {value}, st);
  PortableRandom random(seed);
  std::vector<Measurement> data;
  for (std::size_t i = 0; i < st.size(); ++i) {
    Measurement m;
    m.stokes = st[i];
    m.restitution = r[i].restitution + sigma * random.gaussian();
    m.restitution_error = sigma;
    m.label = fmt::format("point {}", i + 1);
    data.push_back(m);
  }
  return data;
}

std::string points_csv(const std::vector<Measurement>& data) {
  std::string s = "file,stokes,restitution,restitution_error\n";
  for (const Measurement& m : data)
    s += fmt::format("{},{:.17g},{:.17g},{:.17g}\n", m.label, m.stokes, m.restitution,
                     m.restitution_error);
  return s;
}

TEST(ModelFit, DavisPgtRoundTripIntervalContainsTheTruePressure) {
  const Config c = Config::load(example);
  constexpr double truth = 8e6;  // Pa; the paper fitted 5 MPa
  const std::vector<Measurement> data = synthetic_points(
      c, "davis-pgt", "model.glass_transition_pressure", truth, stokes_axis(1.2, 8.0, 10), 0.02, 1);
  const ModelFit f = fit_model(c, "davis-pgt", data);
  ASSERT_EQ(f.parameters.size(), 1U);
  const ParameterFit& p = f.parameters[0];
  std::cout << fmt::format(
      "[ fit ] davis-pgt: true P_GT {:.4g} Pa, fitted {:.4g} Pa, 95% CI [{:.4g}, {:.4g}], chi2 "
      "{:.3g} / {} dof, St_c {:.4g}, {} collisions in {:.2f} s\n",
      truth, p.value, p.ci_lower, p.ci_upper, f.chi2, f.dof, f.critical.value.value_or(-1.0),
      f.collisions, f.seconds);
  EXPECT_EQ(p.parameter.key, "model.glass_transition_pressure");
  EXPECT_LE(p.ci_lower, truth);
  EXPECT_GE(p.ci_upper, truth);
  EXPECT_LT(p.ci_lower, p.value);
  EXPECT_GT(p.ci_upper, p.value);
  EXPECT_FALSE(p.lower_open || p.upper_open || p.at_bound);
  EXPECT_NEAR(p.value / truth, 1.0, 0.15);
  EXPECT_LT(p.ci_upper / p.ci_lower, 1.5);
  EXPECT_EQ(f.dof, 9U);
  EXPECT_DOUBLE_EQ(f.aic, f.chi2 + 2.0);
  EXPECT_LT(f.chi2, 25.0);
  // The predicted critical St lies between the last agglomerate and the first rebound.
  ASSERT_TRUE(f.critical.value);
  ASSERT_TRUE(f.critical.range);
  EXPECT_LE(f.critical.range->first, *f.critical.value);
  EXPECT_GE(f.critical.range->second, *f.critical.value);
  const auto below = predict_restitution(c, "davis-pgt", {p.parameter.key}, {p.value},
                                         {*f.critical.value * 0.99, *f.critical.value * 1.01});
  EXPECT_EQ(below[0].outcome, CollisionOutcome::agglomerate);
  EXPECT_EQ(below[1].outcome, CollisionOutcome::rebound);
  ASSERT_EQ(f.predicted.size(), data.size());
  ASSERT_FALSE(f.curve.empty());
  EXPECT_FALSE(f.stokes_errors_used);
}

TEST(ModelFit, DavisOgRoundTripIntervalContainsTheTrueGapRatio) {
  const Config c = Config::load(example);
  constexpr double truth = 0.3;
  FitOptions o;
  o.grid_points = 15;
  o.curve = false;
  const std::vector<Measurement> data = synthetic_points(c, "davis-og", "model.min_gap_ratio",
                                                         truth, stokes_axis(0.6, 6.0, 8), 0.02, 2);
  const ModelFit f = fit_model(c, "davis-og", data, o);
  const ParameterFit& p = f.parameters[0];
  std::cout << fmt::format(
      "[ fit ] davis-og: true h_min/h_max {}, fitted {:.4g}, 95% CI [{:.4g}, "
      "{:.4g}]\n",
      truth, p.value, p.ci_lower, p.ci_upper);
  EXPECT_LE(p.ci_lower, truth);
  EXPECT_GE(p.ci_upper, truth);
  EXPECT_TRUE(f.curve.empty());
}

TEST(ModelFit, AllModelsAreRankedByAic) {
  const Config c = Config::load(example);
  const std::vector<Measurement> data = synthetic_points(
      c, "davis-pgt", "model.glass_transition_pressure", 5e6, stokes_axis(1.3, 7.0, 6), 0.02, 3);
  FitOptions o;
  o.grid_points = 7;
  o.curve = false;
  const std::vector<ModelFit> fits = fit_models(c, fittable_models(), data, {}, o);
  ASSERT_EQ(fits.size(), 4U);
  EXPECT_EQ(fits.front().model, "davis-pgt");
  for (std::size_t i = 1; i < fits.size(); ++i) EXPECT_LE(fits[i - 1].aic, fits[i].aic);
  const std::vector<double> w = akaike_weights(fits);
  double sum = 0.0;
  for (const double x : w) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_GT(w.front(), 0.9);
}

TEST(ModelFit, TwoParametersWithTheDryRestitution) {
  const Config c = Config::load(example);
  const std::vector<Measurement> data = synthetic_points(
      c, "davis-pgt", "model.glass_transition_pressure", 5e6, stokes_axis(1.5, 6.0, 6), 0.02, 4);
  FitOptions o;
  o.grid_points = 7;
  o.curve = false;
  o.parameters = {default_fit_parameter("model.glass_transition_pressure"),
                  parse_fit_parameter("restitution=0.7:1", "davis-pgt")};
  const ModelFit f = fit_model(c, "davis-pgt", data, o);
  ASSERT_EQ(f.parameters.size(), 2U);
  EXPECT_EQ(f.dof, 4U);
  EXPECT_DOUBLE_EQ(f.aic, f.chi2 + 4.0);
  EXPECT_LE(f.parameters[1].ci_lower, 0.9);
  EXPECT_GE(f.parameters[1].ci_upper, 0.9);
  EXPECT_LE(f.parameters[0].ci_lower, 5e6);
  EXPECT_GE(f.parameters[0].ci_upper, 5e6);
}

TEST(ModelFit, StokesErrorsWidenTheWeightsNearTheJump) {
  const Config c = Config::load(example);
  std::vector<Measurement> data = synthetic_points(
      c, "davis-pgt", "model.glass_transition_pressure", 5e6, {1.5, 1.8, 2.2, 3.0, 5.0}, 0.02, 5);
  for (Measurement& m : data) m.stokes_error = 0.02 * m.stokes;
  FitOptions o;
  o.grid_points = 7;
  o.curve = false;
  const ModelFit f = fit_model(c, "davis-pgt", data, o);
  EXPECT_TRUE(f.stokes_errors_used);
  // Beside the critical St (about 1.7) the slope is steep: the weight error grows well beyond
  // sigma_e; on the plateau it stays close to it.
  EXPECT_GT(f.weight_error[1], 2.0 * data[1].restitution_error);
  EXPECT_LT(f.weight_error[4], 1.5 * data[4].restitution_error);
  o.use_stokes_errors = false;
  const ModelFit plain = fit_model(c, "davis-pgt", data, o);
  EXPECT_FALSE(plain.stokes_errors_used);
  EXPECT_DOUBLE_EQ(plain.weight_error[1], data[1].restitution_error);
}

TEST(FitParameters, NamesRangesAndErrors) {
  EXPECT_EQ(primary_parameter("davis-pgt"), "model.glass_transition_pressure");
  EXPECT_EQ(primary_parameter("davis-og"), "model.min_gap_ratio");
  EXPECT_EQ(primary_parameter("easo"), "model.min_separation_ratio");
  EXPECT_EQ(primary_parameter("washino"), "model.min_separation_ratio");
  EXPECT_NE(error_of([] { (void)primary_parameter("dry"); }).find("no parameter to fit"),
            std::string::npos);
  const FitParameter p = parse_fit_parameter("glass_transition_pressure=1e6:1e8", "davis-pgt");
  EXPECT_EQ(p.key, "model.glass_transition_pressure");
  EXPECT_EQ(p.lower, 1e6);
  EXPECT_EQ(p.upper, 1e8);
  EXPECT_TRUE(p.log_scale);
  EXPECT_EQ(parse_fit_parameter("contact.restitution", "easo").key, "contact.restitution");
  EXPECT_FALSE(parse_fit_parameter("restitution", "easo").log_scale);
  EXPECT_EQ(error_of([] { (void)parse_fit_parameter("min_gap_ratio", "davis-pgt"); }),
            "--param min_gap_ratio: error: model davis-pgt does not use model.min_gap_ratio; its "
            "parameter is model.glass_transition_pressure");
  EXPECT_NE(error_of([] {
              (void)parse_fit_parameter("viscosity", "easo");
            }).find("unknown parameter 'viscosity'"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              (void)parse_fit_parameter("restitution=0.9:0.5", "easo");
            }).find("LO must be below HI"),
            std::string::npos);
  EXPECT_NE(
      error_of([] { (void)parse_fit_parameter("restitution=0.5:2", "easo"); }).find("valid values"),
      std::string::npos);
  EXPECT_NE(error_of([] {
              (void)parse_fit_parameter("restitution=x:1", "easo");
            }).find("'x' is not a number"),
            std::string::npos);
}

TEST(FitInput, TooFewPointsAndBadFiles) {
  const Config c = Config::load(example);
  const std::vector<Measurement> one = {{2.0, 0.3, 0.02, NAN, "p"}};
  EXPECT_NE(error_of([&] {
              (void)fit_model(c, "davis-pgt", one);
            }).find("1 measured point cannot determine 1 parameter"),
            std::string::npos);
  EXPECT_NE(error_of([&] { (void)fit_model(c, "davis-pgt", {}); }).find("no measured points"),
            std::string::npos);

  TempFile missing("m.csv", "stokes,e_measured\n1,0.2\n");
  EXPECT_EQ(error_of([&] { (void)read_measurements(missing.path()); }),
            missing.path().string() +
                ":1: error: no column 'restitution' or 'e' (the header has: stokes, e_measured); "
                "a table written by `pendular analyze DIR` has them");
  TempFile bad_sigma("s.csv", "St,e,sigma_e\n1,0.2,0\n");
  EXPECT_EQ(error_of([&] { (void)read_measurements(bad_sigma.path()); }),
            bad_sigma.path().string() + ":2:7: error: the standard error 0 of e is not positive");
  TempFile text("t.csv", "St,e,sigma_e\n1,zero,0.1\n");
  EXPECT_EQ(error_of([&] { (void)read_measurements(text.path()); }),
            text.path().string() + ":2:3: error: column 'e': 'zero' is not a number");
  TempFile no_st("n.csv", "stokes,restitution,restitution_error\nnan,0.2,0.1\n");
  EXPECT_NE(error_of([&] {
              (void)read_measurements(no_st.path());
            }).find("n.csv:2:1: error: column 'stokes': no Stokes number"),
            std::string::npos);
  TempFile ok("ok.csv", "St,e,sigma_e\n1.5,0.0,0.02\n3,0.6,0.02\n");
  const std::vector<Measurement> m = read_measurements(ok.path());
  ASSERT_EQ(m.size(), 2U);
  EXPECT_EQ(m[1].stokes, 3.0);
  EXPECT_TRUE(std::isnan(m[1].stokes_error));
}

TEST(FitCommand, JsonReportAndPlot) {
  const Config c = Config::load(example);
  const std::vector<Measurement> data = synthetic_points(
      c, "davis-pgt", "model.glass_transition_pressure", 5e6, stokes_axis(1.3, 6.0, 6), 0.02, 6);
  TempFile f("points.csv", points_csv(data));
  const bool plot = gnuplot_available();
  const auto png = f.dir() / "fig" / "fit.png";
  auto r = run_pendular(fmt::format("fit {} --model davis-pgt --config {} --grid 11 --json {}",
                                    f.path().string(), example,
                                    plot ? "--plot " + png.string() : std::string{"--no-plot"}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["models"].size(), 1U);
  const auto& m = j["models"][0];
  EXPECT_EQ(m["model"], "davis-pgt");
  EXPECT_EQ(m["parameters"][0]["key"], "model.glass_transition_pressure");
  EXPECT_LE(m["parameters"][0]["ci_lower"].get<double>(), 5e6);
  EXPECT_GE(m["parameters"][0]["ci_upper"].get<double>(), 5e6);
  EXPECT_TRUE(m["critical_stokes"]["value"].is_number());
  EXPECT_EQ(m["residuals"].size(), data.size());
  if (plot) {
    std::ifstream in(png, std::ios::binary);
    std::string head(4, '\0');
    in.read(head.data(), 4);
    EXPECT_EQ(head, "\x89PNG");
  }
  r = run_pendular(fmt::format("fit {} --model davis-pgt --config {} --grid 11 --no-plot",
                               f.path().string(), example));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("95% CI ["), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("critical St"), std::string::npos) << r.output;
}

TEST(FitCommand, BadArgumentsExitWithCode2) {
  TempFile f("points.csv", "St,e,sigma_e\n1.5,0.0,0.02\n3,0.6,0.02\n");
  auto r = run_pendular(fmt::format("fit {} --model nosuch --no-plot", f.path().string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown or unfittable model 'nosuch'"), std::string::npos) << r.output;
  r =
      run_pendular(fmt::format("fit {} --model davis-pgt --param min_gap_ratio --config {} "
                               "--no-plot",
                               f.path().string(), example));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("model davis-pgt does not use model.min_gap_ratio"), std::string::npos)
      << r.output;
  r =
      run_pendular(fmt::format("fit {} --model all --param glass_transition_pressure --config {} "
                               "--no-plot",
                               f.path().string(), example));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("only the shared dry restitution"), std::string::npos) << r.output;
  // The built-in default case has no film, which the Davis models need.
  r = run_pendular(fmt::format("fit {} --model davis-pgt --no-plot", f.path().string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("model davis-pgt with case 'default' (<built-in default>)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("film"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace pendular
