#include "pendular/scenario/analysis_discharge.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "pendular/engine/flow_simulation.hpp"
#include "pendular/io/plot_support.hpp"
#include "pendular/io/toml_reader.hpp"
#include "pendular/scenario/analysis_statistics.hpp"
#include "pendular/scenario/scenario_spec.hpp"
#include "pendular/version.hpp"

namespace pendular {

using analysis_support::result_value;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

}  // namespace

std::vector<std::string> DischargeAnalysis::columns() const {
  return {"discharged_mass_kg", "discharged_particles"};
}

std::vector<double> DischargeAnalysis::sample(const FlowSimulation& sim) const {
  const ParticleStore& p = sim.particles();
  double mass = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (dot(p.position[k] - settings_.outlet_point, settings_.outlet_normal) >= 0.0) continue;
    mass += p.mass[k];
    ++count;
  }
  return {mass, static_cast<double>(count)};
}

std::vector<AnalysisResult> DischargeAnalysis::results(const AnalysisTable& table,
                                                       const FlowSimulation& sim) const {
  double total = 0.0;
  for (const double m : sim.particles().mass) total += m;
  const double final_mass = table.rows.empty() ? 0.0 : table.rows.back()[0];
  // The steady part: between fit_from and fit_to of what was finally discharged.
  std::vector<double> t;
  std::vector<double> m;
  double t_from = nan;
  double t_to = nan;
  for (std::size_t k = 0; k < table.time.size(); ++k) {
    const double mass = table.rows[k][0];
    if (mass < settings_.fit_from * final_mass || mass > settings_.fit_to * final_mass) continue;
    if (t.empty()) t_from = table.time[k];
    t_to = table.time[k];
    t.push_back(table.time[k]);
    m.push_back(mass);
  }
  const analysis_support::Line line = analysis_support::fit_line(t, m);
  const double rate = final_mass > 0.0 ? line.slope : 0.0;
  return {{"mass_flow_rate", rate, "kg/s", ""},
          {"discharged_mass", final_mass, "kg", ""},
          {"discharged_fraction", total > 0.0 ? final_mass / total : 0.0, "-", ""},
          {"fit_points", static_cast<double>(t.size()), "-", ""},
          {"fit_from_time", t_from, "s", ""},
          {"fit_to_time", t_to, "s", ""},
          {"fit_intercept", line.intercept, "kg", ""}};
}

void DischargeAnalysis::plot(const AnalysisTable& table, const std::vector<AnalysisResult>& results,
                             const std::filesystem::path& dir, const PlotOptions& options) const {
  const PlotFiles files = plot_support::files_for(dir / "discharge.png", dir / "discharge.svg");
  const double rate = result_value(results, "mass_flow_rate");
  const double from = result_value(results, "fit_from_time");
  const double to = result_value(results, "fit_to_time");
  const double intercept = result_value(results, "fit_intercept");
  std::string data = fmt::format(
      "# pendular {}: discharged mass\n# index 0 columns: time (s), discharged mass (g)\n",
      version);
  for (std::size_t k = 0; k < table.time.size(); ++k)
    data += fmt::format("{:.6g} {:.6g}\n", table.time[k], table.rows[k][0] * 1e3);
  data += "\n\n# index 1: the fitted line over the fit window (time s, mass g)\n";
  if (std::isfinite(rate) && std::isfinite(from) && std::isfinite(intercept)) {
    for (const double t : {from, to})
      data += fmt::format("{:.6g} {:.6g}\n", t, (intercept + rate * t) * 1e3);
  } else {
    data += "nan nan\n";
  }
  const double t_end = table.time.empty() ? 1.0 : table.time.back();
  std::string s = plot_support::open_outputs("discharged mass against time", files.script,
                                             files.png, files.svg, 900, 540);
  s += "set border lw 1.2\n";
  s += plot_support::grid_style("xtics ytics");
  s += "set key top left box opaque\n";
  s += "set xlabel 'time t (s)'\nset ylabel 'discharged mass (g)'\n";
  s += fmt::format("set xrange [0:{:.6g}]\n", t_end);
  s += fmt::format(
      "set title {}\n",
      plot_support::gp_text(fmt::format(
          "mass flow rate W = {:.4g} g/s (fit from {:.3g} to {:.3g} s)", rate * 1e3, from, to)));
  const std::string d = plot_support::gp_quote(files.data.filename().string());
  s += fmt::format(
      "plot {} index 0 using 1:2 with lines lw 2 lc rgb '{}' title 'discharged mass', \\\n     "
      "{} index 1 using 1:2 with lines dt 2 lw 2.5 lc rgb '{}' title 'least-squares fit'\n",
      d, plot_support::palette_colour(0), d, plot_support::palette_colour(1));
  s += plot_support::close_outputs();
  plot_support::render(options, files, s, data);
}

std::shared_ptr<const ScenarioAnalysis> read_discharge(TomlTableReader& r, const ScenarioSpec& s) {
  DischargeSettings a;
  const PlaneWall* floor = nullptr;
  for (const Wall& w : s.walls) {
    const auto* p = std::get_if<PlaneWall>(&w.shape);
    if (p != nullptr && p->hole_radius > 0.0) {
      floor = p;
      break;
    }
  }
  const auto fallback = [&](const Vec3& v) {
    return floor != nullptr ? std::optional<Vec3>{v} : std::nullopt;
  };
  a.outlet_point = r.vec3("outlet_point", fallback(floor ? floor->point : Vec3{}), "m");
  a.outlet_normal = r.direction("outlet_normal", fallback(floor ? floor->normal : Vec3{}));
  a.fit_from = r.real("fit_from", 0.2, {0.0, 1.0, true, false}, "- (of the discharged mass)");
  a.fit_to = r.real("fit_to", 0.8, {0.0, 1.0, false, true}, "- (of the discharged mass)");
  if (a.fit_to <= a.fit_from) r.fail("fit_to", "must exceed fit_from", "(fit_from, 1]");
  return std::make_shared<const DischargeAnalysis>(a);
}

}  // namespace pendular
