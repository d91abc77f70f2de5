#include "pendular/scenario/study_run.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pendular/core/atomic_file.hpp"
#include "pendular/core/error.hpp"
#include "pendular/core/output_lock.hpp"
#include "pendular/io/plot_support.hpp"
#include "pendular/scenario/analysis_table.hpp"

namespace pendular {

namespace fs = std::filesystem;

namespace {

/// The results of a completed run read back from its summary.json, if it completed.
std::optional<std::vector<AnalysisResult>> completed_results(const ScenarioSpec& run) {
  std::ifstream in(run.output.directory / summary_file_name);
  if (!in) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("interrupted").get<bool>() || j.at("step_count").get<std::uint64_t>() != run.steps)
      return std::nullopt;
    if (!j.contains("analysis")) return std::vector<AnalysisResult>{};
    return results_from_json(j["analysis"].at("results"));
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable: run it again
  }
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string quoted = "\"";
  for (const char c : s) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

std::string study_csv(const std::string& key, const std::vector<StudyPoint>& points) {
  std::string out = csv_cell(key);
  if (!points.empty()) {
    for (const AnalysisResult& r : points.front().results) {
      out += ",";
      out += csv_cell(r.unit.empty() || r.unit == "-" || !r.text.empty()
                          ? r.name
                          : fmt::format("{}_{}", r.name, r.unit));
    }
  }
  out += '\n';
  for (const StudyPoint& p : points) {
    // TOML strings are written without their quotes.
    std::string value = p.value;
    if (value.size() >= 2 && (value.front() == '"' || value.front() == '\''))
      value = value.substr(1, value.size() - 2);
    out += csv_cell(value);
    for (const AnalysisResult& r : p.results) {
      out += ',';
      out += r.text.empty() ? fmt::format("{:.9g}", r.value) : csv_cell(r.text);
    }
    out += '\n';
  }
  return out;
}

/// study.plot and study.x name results of the analysis: known once the first run has them,
/// so a misspelt name stops the study then, instead of a figure silently left out at its end.
void check_plotted_names(const ScenarioSpec& study, const std::vector<AnalysisResult>& results) {
  const StudySpec& st = study.study.value();
  std::vector<std::string> names;
  names.reserve(results.size());
  for (const AnalysisResult& r : results) names.push_back(r.name);
  const auto known = [&](const std::string& n) {
    return std::find(names.begin(), names.end(), n) != names.end();
  };
  std::vector<std::string> asked = st.plot;
  if (!st.x_result.empty()) asked.push_back(st.x_result);
  for (const std::string& name : asked) {
    if (known(name)) continue;
    throw InputError(fmt::format(
        "{}: error: key 'study.{}': '{}' is not a result of the {} analysis; its results are {}",
        study.source.string(), name == st.x_result ? "x" : "plot", name,
        study.analysis != nullptr ? std::string{study.analysis->kind()} : std::string{"(none)"},
        fmt::join(names, ", ")));
  }
}

}  // namespace

StudySummary run_study(
    const ScenarioSpec& study, const RunOptions& options,
    const std::function<void(std::size_t, std::size_t, const ScenarioSpec&)>& announce) {
  const StudySpec& st = study.study.value();
  StudySummary summary;
  const OutputDirectoryLock lock(study.output.directory);
  remove_stale_temporaries(study.output.directory);
  write_file_atomically(study.output.directory / "scenario.toml", study.effective_toml);
  const std::size_t count = st.values.size();
  for (std::size_t k = 0; k < count; ++k) {
    const ScenarioSpec run = study_run_scenario(study, k);
    std::optional<std::vector<AnalysisResult>> done;
    RunOptions run_options = options;
    if (options.restart) {
      done = completed_results(run);
      std::error_code ec;
      run_options.restart = !done && fs::exists(run.output.directory / checkpoint_file_name, ec);
      // A run killed before its first checkpoint left nothing to continue: it starts again.
      run_options.overwrite = !done && !run_options.restart;
    }
    if (!done) {
      if (announce) announce(k, count, run);
      RunSummary r = run_scenario(run, run_options);
      for (std::string& w : r.warnings) summary.warnings.push_back(std::move(w));
      if (r.interrupted) {
        summary.runs.push_back(std::move(r));
        summary.interrupted = true;
        break;
      }
      done = r.results;
      summary.runs.push_back(std::move(r));
    }
    if (k == 0) check_plotted_names(study, *done);
    summary.points.push_back({st.values[k], *done});
    write_file_atomically(study.output.directory / study_file_name,
                          study_csv(st.key, summary.points));
  }
  if (!summary.interrupted && options.plot && study.analysis != nullptr) {
    if (gnuplot_available()) {
      plot_study(summary.points, st.key, st.plot, st.x_result, study.output.directory);
    } else {
      summary.warnings.emplace_back("gnuplot not found: study.png not plotted");
    }
  }
  return summary;
}

}  // namespace pendular
