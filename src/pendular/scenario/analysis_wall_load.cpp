#include "pendular/scenario/analysis_wall_load.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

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

/// The axis a wall turns about (its angular velocity's direction), if it turns.
std::optional<Vec3> rotation_axis(const Wall& w) {
  Vec3 spin;
  if (const auto* mesh = std::get_if<MeshWall>(&w.shape)) spin = mesh->angular_velocity;
  if (const auto* cylinder = std::get_if<CylinderWall>(&w.shape))
    spin = cylinder->axis * cylinder->angular_velocity;
  if (const auto* plane = std::get_if<PlaneWall>(&w.shape)) spin = plane->angular_velocity;
  const double n = norm(spin);
  return n > 0.0 ? std::optional<Vec3>{spin * (1.0 / n)} : std::nullopt;
}

}  // namespace

std::vector<std::string> WallLoadAnalysis::columns() const {
  return {"force_x_N",   "force_y_N",   "force_z_N",      "torque_x_Nm",
          "torque_y_Nm", "torque_z_Nm", "torque_axis_Nm", "power_W"};
}

std::vector<double> WallLoadAnalysis::sample(const FlowSimulation& sim) const {
  const std::vector<Wall>& walls = sim.walls();
  const auto it = std::find_if(walls.begin(), walls.end(),
                               [&](const Wall& w) { return w.name == settings_.wall; });
  const auto w = static_cast<std::size_t>(it - walls.begin());
  // Absent (a stage removed it, or added it later) or before the first force evaluation.
  if (it == walls.end() || sim.wall_loads().size() != walls.size()) {
    std::vector<double> absent(columns().size(), nan);
    return absent;
  }
  const WallLoad& load = sim.wall_loads()[w];
  return {load.force.x,
          load.force.y,
          load.force.z,
          load.torque.x,
          load.torque.y,
          load.torque.z,
          dot(load.torque, settings_.axis),
          drive_power(sim.walls_now()[w], load)};
}

std::vector<AnalysisResult> WallLoadAnalysis::results(const AnalysisTable& table,
                                                      const FlowSimulation& /*sim*/) const {
  const double end = table.time.empty() ? nan : table.time.back();
  const double from = std::isnan(settings_.average_from) ? 0.5 * end : settings_.average_from;
  std::vector<double> torque;
  std::vector<double> power;
  std::vector<double> force;
  for (std::size_t k = 0; k < table.time.size(); ++k) {
    if (table.time[k] < from) continue;
    const std::vector<double>& row = table.rows[k];
    torque.push_back(row[6]);
    power.push_back(row[7]);
    force.push_back(std::sqrt(row[0] * row[0] + row[1] * row[1] + row[2] * row[2]));
  }
  const analysis_support::MeanStd t = analysis_support::mean_std(torque);
  const analysis_support::MeanStd p = analysis_support::mean_std(power);
  const analysis_support::MeanStd f = analysis_support::mean_std(force);
  return {{"mean_torque", t.mean, "N m", ""},
          {"torque_std", t.std, "N m", ""},
          {"mean_power", p.mean, "W", ""},
          {"power_std", p.std, "W", ""},
          {"mean_force", f.mean, "N", ""},
          {"average_from", from, "s", ""},
          {"average_samples", static_cast<double>(t.count), "-", ""}};
}

void WallLoadAnalysis::plot(const AnalysisTable& table, const std::vector<AnalysisResult>& results,
                            const std::filesystem::path& dir, const PlotOptions& options) const {
  const PlotFiles files = plot_support::files_for(dir / "wall_load.png", dir / "wall_load.svg");
  const double from = result_value(results, "average_from");
  const double torque = result_value(results, "mean_torque");
  const double power = result_value(results, "mean_power");
  std::string data = fmt::format(
      "# pendular {}: the load on wall '{}'\n# columns: time (s), torque about the axis (mN m), "
      "drive power (mW)\n",
      version, settings_.wall);
  for (std::size_t k = 0; k < table.time.size(); ++k) {
    data += fmt::format("{:.6g} {:.6g} {:.6g}\n", table.time[k], table.rows[k][6] * 1e3,
                        table.rows[k][7] * 1e3);
  }
  const double t_end = table.time.empty() ? 1.0 : table.time.back();
  std::string s = plot_support::open_outputs("the load on a wall against time", files.script,
                                             files.png, files.svg, 900, 540);
  s += "set border lw 1.2\n";
  s += plot_support::grid_style("xtics ytics");
  s += "set key top left box opaque\n";
  s += "set xlabel 'time t (s)'\nset ylabel 'torque about the axis (mN m)'\n";
  s += "set y2label 'drive power (mW)'\nset y2tics\nset ytics nomirror\n";
  s += fmt::format("set xrange [0:{:.6g}]\n", t_end);
  if (std::isfinite(from))
    s += fmt::format("set arrow from {0:.6g}, graph 0 to {0:.6g}, graph 1 nohead dt 3\n", from);
  s += fmt::format("set title {}\n",
                   plot_support::gp_text(fmt::format(
                       "wall '{}': mean torque {:.4g} mN m, mean power {:.4g} mW (from {:.3g} s)",
                       settings_.wall, torque * 1e3, power * 1e3, from)));
  const std::string d = plot_support::gp_quote(files.data.filename().string());
  s += fmt::format(
      "plot {} using 1:2 with lines lw 1.5 lc rgb '{}' title 'torque', \\\n     "
      "{} using 1:3 axes x1y2 with lines lw 1.5 lc rgb '{}' title 'power'\n",
      d, plot_support::palette_colour(0), d, plot_support::palette_colour(1));
  s += plot_support::close_outputs();
  plot_support::render(options, files, s, data);
}

std::shared_ptr<const ScenarioAnalysis> read_wall_load(TomlTableReader& r, const ScenarioSpec& s) {
  std::vector<std::string> names;
  const Wall* reported = nullptr;
  std::size_t reported_count = 0;
  for (const Wall& w : s.walls) {
    names.push_back(w.name);
    if (w.report_load) {
      reported = &w;
      ++reported_count;
    }
  }
  if (names.empty()) r.fail("kind", "the scenario has no [[wall]] to take the load of");
  WallLoadSettings a;
  a.wall = r.text("wall",
                  reported_count == 1 ? std::optional<std::string>{reported->name} : std::nullopt,
                  names);
  const Wall& wall = *std::find_if(s.walls.begin(), s.walls.end(),
                                   [&](const Wall& w) { return w.name == a.wall; });
  a.axis = r.direction("axis", rotation_axis(wall).value_or(Vec3{0, 0, 1}));
  a.average_from = r.has("average_from")
                       ? r.real("average_from", std::nullopt, {0.0, 1e12, true, true}, "s")
                       : nan;
  return std::make_shared<const WallLoadAnalysis>(a);
}

}  // namespace pendular
