#include "pendular/scenario/analysis_runout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pendular/engine/flow_simulation.hpp"
#include "pendular/io/plot_support.hpp"
#include "pendular/io/toml_reader.hpp"
#include "pendular/scenario/scenario_spec.hpp"
#include "pendular/version.hpp"

namespace pendular {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// The q-quantile of the values (nearest rank; NaN for none).
double quantile(std::vector<double> values, double q) {
  if (values.empty()) return nan;
  const auto rank =
      static_cast<std::size_t>(std::min(static_cast<double>(values.size() - 1),
                                        std::ceil(q * static_cast<double>(values.size())) - 1.0));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank),
                   values.end());
  return values[rank];
}

/// The first row at or after the release, and the last row.
struct Ends {
  std::size_t release = 0;
  std::size_t last = 0;
  bool found = false;
};

Ends ends_of(const AnalysisTable& table, double release_time) {
  Ends e;
  for (std::size_t k = 0; k < table.time.size(); ++k) {
    if (table.time[k] >= release_time * (1.0 - 1e-12)) {
      e.release = k;
      e.found = true;
      break;
    }
  }
  if (!table.time.empty()) e.last = table.time.size() - 1;
  return e;
}

}  // namespace

std::vector<std::string> RunoutAnalysis::columns() const {
  return {"front_m", "height_m"};
}

std::vector<double> RunoutAnalysis::sample(const FlowSimulation& sim) const {
  const ParticleStore& p = sim.particles();
  const Vec3 g = sim.settings().gravity;
  const double gn = norm(g);
  const Vec3 up = gn > 0.0 ? g * (-1.0 / gn) : Vec3{0.0, 0.0, 1.0};
  std::vector<double> fronts(p.size());
  std::vector<double> tops(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3 rel = p.position[k] - settings_.origin;
    fronts[k] = dot(rel, settings_.axis) + p.radius[k];
    tops[k] = dot(rel, up) + p.radius[k];
  }
  return {quantile(std::move(fronts), settings_.front_quantile),
          quantile(std::move(tops), settings_.front_quantile)};
}

std::vector<AnalysisResult> RunoutAnalysis::results(const AnalysisTable& table,
                                                    const FlowSimulation& /*sim*/) const {
  const Ends e = ends_of(table, settings_.release_time);
  const auto at = [&](std::size_t row, std::size_t column) {
    return e.found && row < table.rows.size() ? table.rows[row][column] : nan;
  };
  const double length0 = at(e.release, 0);
  const double height0 = at(e.release, 1);
  const double length = at(e.last, 0);
  const double height = at(e.last, 1);
  return {{"initial_length", length0, "m", ""},
          {"initial_height", height0, "m", ""},
          {"aspect_ratio", height0 / length0, "-", ""},
          {"final_length", length, "m", ""},
          {"final_height", height, "m", ""},
          {"runout", length - length0, "m", ""},
          {"normalized_runout", (length - length0) / length0, "-", ""},
          {"release_time", settings_.release_time, "s", ""}};
}

void RunoutAnalysis::plot(const AnalysisTable& table, const std::vector<AnalysisResult>& results,
                          const std::filesystem::path& dir, const PlotOptions& options) const {
  const PlotFiles files = plot_support::files_for(dir / "runout.png", dir / "runout.svg");
  const auto value = [&](std::string_view name) {
    for (const AnalysisResult& r : results)
      if (r.name == name) return r.value;
    return nan;
  };
  std::string data = fmt::format(
      "# pendular {}: column collapse\n# columns: time since release (s), front (mm), "
      "height (mm)\n",
      version);
  for (std::size_t k = 0; k < table.time.size(); ++k) {
    data += fmt::format("{:.6g} {:.6g} {:.6g}\n", table.time[k] - settings_.release_time,
                        1e3 * table.rows[k][0], 1e3 * table.rows[k][1]);
  }
  std::string s = plot_support::open_outputs("column collapse: front and height against time",
                                             files.script, files.png, files.svg, 900, 540);
  s += "set border lw 1.2\n";
  s += plot_support::grid_style("xtics ytics");
  s += "set key top right box opaque\n";
  s += "set xlabel 'time since the gate was lifted, t - t0 (s)'\n";
  s += "set ylabel 'length and height of the column (mm)'\n";
  s += fmt::format(
      "set title {}\n",
      plot_support::gp_text(fmt::format(
          "column collapse: L0 = {:.1f} mm, H0 = {:.1f} mm, normalised runout (L - L0)/L0 "
          "= {:.2f}",
          1e3 * value("initial_length"), 1e3 * value("initial_height"),
          value("normalized_runout"))));
  s += "set arrow 1 from 0, graph 0 to 0, graph 1 nohead dt 2 lc rgb '#777777'\n";
  const std::string d = plot_support::gp_quote(files.data.filename().string());
  s += fmt::format(
      "plot {0} using 1:2 with lines lw 2 lc rgb '{1}' title 'front L (along the floor)', \\\n"
      "     {0} using 1:3 with lines lw 2 lc rgb '{2}' title 'height H'\n",
      d, plot_support::palette_colour(0), plot_support::palette_colour(1));
  s += plot_support::close_outputs();
  plot_support::render(options, files, s, data);
}

std::shared_ptr<const ScenarioAnalysis> read_runout(TomlTableReader& r, const ScenarioSpec& s) {
  RunoutSettings a;
  a.origin = r.vec3("origin", Vec3{}, "m");
  a.axis = r.direction("axis", Vec3{1.0, 0.0, 0.0});
  const double g = norm(s.gravity);
  if (g > 0.0 && std::abs(dot(a.axis, s.gravity)) > 1e-9 * g)
    r.fail("axis", "is not horizontal", "a direction perpendicular to simulation.gravity");
  a.front_quantile = r.real("front_quantile", 0.95, {0.5, 1.0, true, true}, "-");
  const double first_stage =
      s.stages.empty() ? 0.0 : static_cast<double>(s.stages.front().first_step) * s.time_step;
  a.release_time =
      r.real("release_time", first_stage,
             {0.0, static_cast<double>(s.steps) * s.time_step, true, true}, "s (within the run)");
  return std::make_shared<const RunoutAnalysis>(a);
}

}  // namespace pendular
