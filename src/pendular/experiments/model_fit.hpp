#pragma once
// Fitting a pair model's free parameter(s) to measured restitution coefficients: Danczyk et al.'s
// "fitted h_min and P_GT by hand" as a weighted least-squares fit.
//
// Forward model: a measured point (St, e, sigma_e) is compared with the collision of the case
// (the config: materials, films, liquid) run with the model and parameters at the impact speed
// u0 = St 6 pi mu r_eff^2 / m_eff; chi^2 = sum ((e_model - e) / sigma_e)^2.
//
// e(St) jumps from 0 to a finite value at the critical Stokes number, so chi^2 jumps wherever a
// point changes outcome: a grid scan over the search range (log-spaced for pressures and gap
// ratios) finds the basin, then GSL refines it — Brent's method (gsl_min_fminimizer_brent) for
// one parameter, the Nelder-Mead simplex (gsl_multimin_fminimizer_nmsimplex2) for two. Neither
// needs derivatives. The 95% confidence interval is the profile-likelihood interval
// {p : chi^2_profile(p) - chi^2_min <= 3.84} (the other parameter, if any, minimised at each p),
// its ends located by bisection from the scan; an interval that reaches the search range is
// reported as open there.
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "pendular/experiments/collision.hpp"
#include "pendular/io/config.hpp"

namespace pendular {

class ProcessGroup;

/// One measured point.
struct Measurement {
  double stokes = 0.0;
  double restitution = 0.0;
  double restitution_error = 0.0;  ///< standard error, > 0
  /// Standard error of St (NaN: none). Taken to come from the measured approach speed alone, as
  /// in `pendular analyze`'s table, so that it correlates with e's error (e ~ 1/u0, St ~ u0).
  double stokes_error = std::numeric_limits<double>::quiet_NaN();
  std::string label;  ///< file name or "line N", for reports
};

/// A free parameter: a config key and its search range.
struct FitParameter {
  std::string key;  ///< e.g. "model.glass_transition_pressure"
  double lower = 0.0;
  double upper = 0.0;
  bool log_scale = false;  ///< scanned and refined in log10
  std::string unit;        ///< for reports ("Pa", "-")
  std::string symbol;      ///< for reports: "P_GT", "h_min/h_max", "S_min", "e_d"
};

/// The models `fit --model all` fits: easo, washino, davis-og, davis-pgt.
std::vector<std::string> fittable_models();

/// The key a model is fitted by: model.min_separation_ratio (easo, washino), model.min_gap_ratio
/// (davis-og), model.glass_transition_pressure (davis-pgt). Throws InputError for other models.
std::string primary_parameter(std::string_view model);

/// Parses `--param` text: a key or its last part (`glass_transition_pressure`,
/// `model.glass_transition_pressure`, `restitution` = `contact.restitution`), optionally with a
/// search range `=LO:HI`. Checks that `model` uses the key (unless `model` is empty). Throws
/// InputError naming --param.
FitParameter parse_fit_parameter(std::string_view text, std::string_view model);

/// The default search range of a key.
FitParameter default_fit_parameter(std::string_view key);

struct FitOptions {
  /// Free parameters (1 or 2); empty: the model's primary parameter.
  std::vector<FitParameter> parameters;
  /// Grid points per parameter for the initial scan; 0: 25 for one parameter, 13 for two.
  std::size_t grid_points = 0;
  unsigned threads = 0;      ///< 0: all cores
  double delta_chi2 = 3.84;  ///< 95% for one parameter of interest
  /// Weight each point by its effective variance, which adds the St error carried through the
  /// model's slope (where the data give one): sigma_eff^2 = sigma_e^2 - e^2 d^2
  /// + d^2 (e_model + s St)^2, d = sigma_St / St, s = the model's secant slope over
  /// St (1 +- d) (Orear's effective-variance method; the secant keeps it finite at the jump of
  /// e at the critical St). Costs two more collisions per point.
  bool use_stokes_errors = true;
  bool curve = true;  ///< compute the fitted e(St) curve for the plot
  std::size_t curve_points = 60;
  /// The processes that share every set of collisions (nullptr: this one alone); each runs
  /// the same optimiser on the results, so that every process holds the same fit.
  const ProcessGroup* group = nullptr;
};

struct ParameterFit {
  FitParameter parameter;
  double value = 0.0;
  double ci_lower = 0.0;
  double ci_upper = 0.0;
  bool lower_open = false;  ///< the interval reaches the lower end of the search range
  bool upper_open = false;
  bool at_bound = false;  ///< the best value lies at an end of the search range
};

/// The lowest St at which the fitted model rebounds (bisection between an agglomerating and a
/// rebounding St of a log-spaced scan).
struct CriticalStokes {
  std::optional<double> value;
  bool below_scan = false;  ///< it rebounds already at the lowest St scanned
  bool above_scan = false;  ///< it agglomerates up to the highest St scanned
  double scan_min = 0.0;
  double scan_max = 0.0;
  /// The critical St at the ends of the confidence interval (one free parameter only).
  std::optional<std::pair<double, double>> range;
};

struct ModelFit {
  std::string model;
  std::vector<ParameterFit> parameters;
  double chi2 = 0.0;
  std::size_t points = 0;
  std::size_t dof = 0;            ///< points - free parameters
  double aic = 0.0;               ///< chi^2 + 2 k
  std::vector<double> predicted;  ///< e of the model at each measured St
  /// The standard error each residual was weighed with (restitution_error, or the effective one).
  std::vector<double> weight_error;
  bool stokes_errors_used = false;
  std::vector<CollisionOutcome> predicted_outcome;
  CriticalStokes critical;
  std::vector<std::pair<double, double>> curve;  ///< (St, e), sorted, for the plot
  std::size_t collisions = 0;                    ///< collisions run in all
  /// Best-fit predictions whose collision hit run.max_time undecided (their e is that at the end).
  std::size_t undecided = 0;
  /// of those, how many ran at the stable step because run.time_step was too large for them
  std::size_t reduced_step = 0;
  double seconds = 0.0;  ///< wall-clock time of the fit
};

/// Fits `model` (any of fittable_models()) to the measurements with the case `config` (its
/// model.name is replaced). Throws InputError for bad input (no points, fewer points than
/// parameters, a St whose speed is out of range, a config the model cannot run).
ModelFit fit_model(const Config& config, std::string_view model,
                   const std::vector<Measurement>& data, const FitOptions& options = {});

/// Fits each model and returns them ranked by AIC (then chi^2). `extra` parameters (e.g.
/// contact.restitution) are freed in every model besides its primary one.
std::vector<ModelFit> fit_models(const Config& config, const std::vector<std::string>& models,
                                 const std::vector<Measurement>& data,
                                 const std::vector<FitParameter>& extra,
                                 const FitOptions& options = {});

/// Akaike weights exp(-dAIC/2) / sum of the fits, in the same order.
std::vector<double> akaike_weights(const std::vector<ModelFit>& fits);

/// e of `model` with the given parameter values at each St (the forward model, for tests and
/// for generating synthetic measurements).
std::vector<CollisionResult> predict_restitution(const Config& config, std::string_view model,
                                                 const std::vector<std::string>& keys,
                                                 const std::vector<double>& values,
                                                 const std::vector<double>& stokes,
                                                 unsigned threads = 0);

}  // namespace pendular
