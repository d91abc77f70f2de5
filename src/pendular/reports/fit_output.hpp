#pragma once
// Reports of `pendular fit`: the summary of one model's fit (best value, 95% profile-likelihood
// interval, chi^2, critical St, residuals), the ranking of several (chi^2, AIC, Akaike weights),
// and the JSON of either.
#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

#include "pendular/experiments/model_fit.hpp"

namespace pendular {

/// Where the fit came from, for the reports.
struct FitContext {
  std::string data_file;
  std::string case_name;
  std::string config_source;
};

std::string fit_summary(const ModelFit& fit, const std::vector<Measurement>& data,
                        const FitContext& context);

/// The ranking table of fits already sorted by AIC.
std::string fit_ranking(const std::vector<ModelFit>& fits, const FitContext& context);

/// {"data", "case", "config", "models": [...]} with the fits in the given order; each with its
/// Akaike weight among them.
nlohmann::json fit_json(const std::vector<ModelFit>& fits, const std::vector<Measurement>& data,
                        const FitContext& context);

}  // namespace pendular
