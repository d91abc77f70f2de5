#pragma once
// Figures of the scenario analyses and studies (gnuplot, through io/plot_support.hpp): columns of
// an analysis table against time, and a study's results against the studied value.
#include <filesystem>
#include <string>
#include <vector>

#include "pendular/scenario/analysis.hpp"

namespace pendular {

/// One curve of a time-series figure: column `column` of the table, scaled by `scale`.
struct SeriesCurve {
  std::size_t column = 0;
  std::string title;
  double scale = 1.0;
};

/// DIR/STEM.png/.svg: the curves against time (s), on one axis labelled `ylabel`.
void plot_time_series(const AnalysisTable& table, const std::vector<SeriesCurve>& curves,
                      const std::string& ylabel, const std::string& title,
                      const std::filesystem::path& dir, const std::string& stem,
                      const PlotOptions& options = {});

/// One run of a study: the studied value (TOML text) and the run's results.
struct StudyPoint {
  std::string value;
  std::vector<AnalysisResult> results;
};

/// DIR/study.png/.svg: one panel per result (numbers on a linear axis, categories as labelled
/// levels) against the studied value (numeric axis if every value is a number, else one tic per
/// value).
/// `shown` selects the results to plot (empty: all); a non-empty `x_result` names a numeric
/// result to use as the x axis instead of the value.
void plot_study(const std::vector<StudyPoint>& points, const std::string& key,
                const std::vector<std::string>& shown, const std::string& x_result,
                const std::filesystem::path& dir, const PlotOptions& options = {});

}  // namespace pendular
