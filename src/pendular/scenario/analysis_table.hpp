#pragma once
// The analysis rows as CSV (time plus the kind's columns) and the results as JSON: writing them,
// and reading back an earlier run's rows on restart.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pendular/scenario/analysis.hpp"

namespace pendular {

/// Header and rows; values with 12 significant digits, time with 9 (as series.csv).
std::string analysis_csv(const AnalysisTable& table);
/// Appends one sample.
void append_sample(AnalysisTable& table, double time, std::vector<double> row);
/// The rows of `file` (written by analysis_csv for the same columns) up to time t; an absent file
/// gives no rows. Throws InputError if its header does not match.
AnalysisTable read_analysis_rows(const std::filesystem::path& file,
                                 const std::vector<std::string>& columns, double t);

nlohmann::json results_json(const std::vector<AnalysisResult>& results);
std::vector<AnalysisResult> results_from_json(const nlohmann::json& j);

}  // namespace pendular
