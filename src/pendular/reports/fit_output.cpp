#include "pendular/reports/fit_output.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "pendular/reports/analysis_plot.hpp"
#include "pendular/version.hpp"

namespace pendular {

namespace {

std::string number(double v, const std::string& unit) {
  return unit.empty() || unit == "-" ? fmt::format("{:.4g}", v) : fmt::format("{:.4g} {}", v, unit);
}

std::string interval(const ParameterFit& p) {
  const std::string lo =
      p.lower_open ? fmt::format("<= {:.4g}", p.ci_lower) : fmt::format("{:.4g}", p.ci_lower);
  const std::string hi =
      p.upper_open ? fmt::format(">= {:.4g}", p.ci_upper) : fmt::format("{:.4g}", p.ci_upper);
  return fmt::format("[{}, {}]", lo, hi);
}

std::string critical_text(const CriticalStokes& c) {
  if (c.value) {
    std::string s = fmt::format("{:.4g}", *c.value);
    if (c.range)
      s += fmt::format(" ({:.4g} .. {:.4g} over the interval)", c.range->first, c.range->second);
    return s;
  }
  if (c.below_scan) return fmt::format("below {:.3g} (rebounds at every St scanned)", c.scan_min);
  return fmt::format("above {:.3g} (agglomerates at every St scanned)", c.scan_max);
}

std::string short_critical(const CriticalStokes& c) {
  if (c.value) return fmt::format("{:.3g}", *c.value);
  return c.below_scan ? fmt::format("<{:.3g}", c.scan_min) : fmt::format(">{:.3g}", c.scan_max);
}

std::string notes(const ModelFit& f) {
  std::string s;
  for (const ParameterFit& p : f.parameters) {
    if (p.at_bound) {
      s += fmt::format(
          "  note: {} lies at the end of its search range [{:.4g}, {:.4g}]; widen it with "
          "--param {}=LO:HI\n",
          p.parameter.key, p.parameter.lower, p.parameter.upper,
          p.parameter.key.substr(p.parameter.key.find('.') + 1));
    } else if (p.lower_open || p.upper_open) {
      s += fmt::format(
          "  note: the interval of {} reaches the search range: the data bound it on one side "
          "only\n",
          p.parameter.key);
    }
  }
  if (f.dof > 0 && f.chi2 / static_cast<double>(f.dof) > 3.0) {
    s += fmt::format(
        "  note: chi2/dof = {:.3g}: the model does not describe the data within their errors; "
        "the interval then understates the uncertainty\n",
        f.chi2 / static_cast<double>(f.dof));
  }
  if (f.undecided > 0) {
    s += fmt::format(
        "  warning: {} of the best fit's collisions were undecided within run.max_time (their e "
        "is that at the end); raise run.max_time\n",
        f.undecided);
  }
  if (f.reduced_step > 0) {
    s += fmt::format(
        "  note: {} collisions ran at the stable time step, smaller than run.time_step, which "
        "their parameter values needed\n",
        f.reduced_step);
  }
  return s;
}

}  // namespace

std::string fit_summary(const ModelFit& f, const std::vector<Measurement>& data,
                        const FitContext& c) {
  std::string s = fmt::format("pendular fit — {}: {} points, case '{}' ({}), model {}\n",
                              c.data_file, f.points, c.case_name, c.config_source, f.model);
  for (const ParameterFit& p : f.parameters) {
    s += fmt::format("  {:<15} {} ({})   95% CI {}{}\n",
                     p.parameter.symbol.empty() ? p.parameter.key : p.parameter.symbol,
                     number(p.value, p.parameter.unit), p.parameter.key, interval(p),
                     p.parameter.unit.empty() || p.parameter.unit == "-" ? std::string{}
                                                                         : " " + p.parameter.unit);
  }
  const double rms = std::sqrt(f.chi2 / static_cast<double>(f.points));
  s += fmt::format(
      "  chi2            {:.4g} for {} degree{} of freedom (chi2/dof {:.3g}; RMS "
      "residual {:.3g} sigma)\n",
      f.chi2, f.dof, f.dof == 1 ? "" : "s", f.dof > 0 ? f.chi2 / static_cast<double>(f.dof) : 0.0,
      rms);
  s += fmt::format("  AIC             {:.4g} (chi2 + 2k, k = {})\n", f.aic, f.parameters.size());
  s += fmt::format("  critical St     {}\n", critical_text(f.critical));
  s += fmt::format(
      "  method          weighted least squares{}; grid scan, then GSL {}; 95% CI by profile "
      "likelihood (delta chi2 = 3.84)\n",
      f.stokes_errors_used ? " (effective variance: sigma_e with the St error through the "
                             "model's slope)"
                           : "",
      f.parameters.size() == 1 ? "Brent" : "Nelder-Mead simplex");
  s += fmt::format("  collisions      {} in {:.2f} s\n", f.collisions, f.seconds);
  s += fmt::format("  residuals       {:<9} {:<15} {:>7} {:>8}  (model - measured)/sigma\n", "St",
                   "e measured", "e model", "sigma");
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Measurement& m = data[i];
    s +=
        fmt::format("                  {:<9.4g} {:6.3f} ± {:.3f}  {:7.3f} {:8.3f}  {:+6.2f}   {}\n",
                    m.stokes, m.restitution, m.restitution_error, f.predicted[i], f.weight_error[i],
                    (f.predicted[i] - m.restitution) / f.weight_error[i], m.label);
  }
  s += notes(f);
  return s;
}

std::string fit_ranking(const std::vector<ModelFit>& fits, const FitContext& c) {
  std::string s = fmt::format(
      "pendular fit — {}: {} points, case '{}' ({}), {} models ranked "
      "by AIC = chi2 + 2k\n",
      c.data_file, fits.empty() ? 0 : fits.front().points, c.case_name, c.config_source,
      fits.size());
  const std::vector<double> w = akaike_weights(fits);
  const double best = fits.empty() ? 0.0 : fits.front().aic;
  s += fmt::format("  {:<4} {:<10} {:<52} {:>8} {:>4} {:>8} {:>7} {:>7} {:>7}\n", "rank", "model",
                   "fitted parameters (95% CI)", "chi2", "dof", "AIC", "dAIC", "weight", "St_c");
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const ModelFit& f = fits[i];
    std::vector<std::string> params;
    for (const ParameterFit& p : f.parameters)
      params.push_back(fmt::format("{} {}", parameter_label(p), interval(p)));
    s += fmt::format("  {:<4} {:<10} {:<52} {:>8.4g} {:>4} {:>8.4g} {:>7.3g} {:>7.3f} {:>7}\n",
                     i + 1, f.model, fmt::format("{}", fmt::join(params, "; ")), f.chi2, f.dof,
                     f.aic, f.aic - best, w[i], short_critical(f.critical));
  }
  for (const ModelFit& f : fits) {
    const std::string n = notes(f);
    if (!n.empty()) s += fmt::format("  {}:\n{}", f.model, n);
  }
  if (!fits.empty()) {
    s += fmt::format("  best: {} (", fits.front().model);
    s += fits.size() > 1 ? fmt::format("dAIC to the next {:.3g})\n", fits[1].aic - best)
                         : std::string{"the only model)\n"};
  }
  return s;
}

nlohmann::json fit_json(const std::vector<ModelFit>& fits, const std::vector<Measurement>& data,
                        const FitContext& c) {
  nlohmann::json j;
  j["pendular_version"] = std::string{version};
  j["data"] = c.data_file;
  j["case"] = c.case_name;
  j["config"] = c.config_source;
  j["method"] =
      "weighted least squares: grid scan, then GSL Brent (1 parameter) or Nelder-Mead (2); 95% "
      "confidence interval by profile likelihood (delta chi2 = 3.84)";
  const std::vector<double> w = akaike_weights(fits);
  j["models"] = nlohmann::json::array();
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const ModelFit& f = fits[i];
    nlohmann::json m;
    m["model"] = f.model;
    m["rank"] = i + 1;
    m["parameters"] = nlohmann::json::array();
    for (const ParameterFit& p : f.parameters) {
      m["parameters"].push_back({{"key", p.parameter.key},
                                 {"symbol", p.parameter.symbol},
                                 {"unit", p.parameter.unit},
                                 {"value", p.value},
                                 {"ci_lower", p.ci_lower},
                                 {"ci_upper", p.ci_upper},
                                 {"lower_open", p.lower_open},
                                 {"upper_open", p.upper_open},
                                 {"at_bound", p.at_bound},
                                 {"search_range", {p.parameter.lower, p.parameter.upper}},
                                 {"log_scale", p.parameter.log_scale}});
    }
    m["chi2"] = f.chi2;
    m["stokes_errors_used"] = f.stokes_errors_used;
    m["points"] = f.points;
    m["dof"] = f.dof;
    m["aic"] = f.aic;
    m["akaike_weight"] = w[i];
    nlohmann::json crit;
    crit["value"] = f.critical.value ? nlohmann::json(*f.critical.value) : nlohmann::json(nullptr);
    crit["range"] = f.critical.range
                        ? nlohmann::json{f.critical.range->first, f.critical.range->second}
                        : nlohmann::json(nullptr);
    crit["below_scan"] = f.critical.below_scan;
    crit["above_scan"] = f.critical.above_scan;
    crit["scan"] = {f.critical.scan_min, f.critical.scan_max};
    m["critical_stokes"] = crit;
    m["residuals"] = nlohmann::json::array();
    for (std::size_t k = 0; k < data.size(); ++k) {
      m["residuals"].push_back(
          {{"label", data[k].label},
           {"stokes", data[k].stokes},
           {"restitution", data[k].restitution},
           {"restitution_error", data[k].restitution_error},
           {"stokes_error", std::isfinite(data[k].stokes_error)
                                ? nlohmann::json(data[k].stokes_error)
                                : nlohmann::json(nullptr)},
           {"weight_error", f.weight_error[k]},
           {"predicted", f.predicted[k]},
           {"predicted_outcome", std::string{to_string(f.predicted_outcome[k])}},
           {"residual", (f.predicted[k] - data[k].restitution) / f.weight_error[k]}});
    }
    m["curve"] = nlohmann::json::array();
    for (const auto& [st, e] : f.curve) m["curve"].push_back({st, e});
    m["collisions"] = f.collisions;
    m["undecided"] = f.undecided;
    m["reduced_time_step"] = f.reduced_step;
    m["seconds"] = f.seconds;
    j["models"].push_back(std::move(m));
  }
  return j;
}

}  // namespace pendular
