#include "pendular/scenario/analysis_repose_angle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pendular/core/constants.hpp"
#include "pendular/engine/flow_simulation.hpp"
#include "pendular/io/plot_support.hpp"
#include "pendular/io/toml_reader.hpp"
#include "pendular/scenario/analysis_statistics.hpp"
#include "pendular/scenario/scenario_spec.hpp"
#include "pendular/version.hpp"

namespace pendular {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double degrees = 180.0 / pi;

/// Unit vertical (against gravity, perpendicular to the axis) and the horizontal surface
/// direction cross(vertical, axis): with it the angle is positive for a drum turning at a
/// positive rate about `axis` (the material rises on the +horizontal side).
struct SurfaceFrame {
  Vec3 vertical;
  Vec3 horizontal;
};

std::optional<SurfaceFrame> frame_of(const Vec3& axis, const Vec3& gravity) {
  const Vec3 up = -(gravity - axis * dot(gravity, axis));
  const double n = norm(up);
  if (!(n > 0.0)) return std::nullopt;
  SurfaceFrame f;
  f.vertical = up * (1.0 / n);
  f.horizontal = cross(f.vertical, axis);
  return f;
}

}  // namespace

std::vector<std::string> ReposeAngleAnalysis::columns() const {
  return {"repose_angle_deg", "surface_height_m", "surface_bins"};
}

std::vector<double> ReposeAngleAnalysis::sample(const FlowSimulation& sim) const {
  const ParticleStore& p = sim.particles();
  const auto frame = frame_of(settings_.axis, sim.settings().gravity);
  if (!frame || p.empty()) return {nan, nan, 0.0};
  double r_max = 0.0;
  double u_lo = std::numeric_limits<double>::infinity();
  double u_hi = -u_lo;
  std::vector<double> u(p.size());
  std::vector<double> top(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3 rel = p.position[k] - settings_.axis_point;
    u[k] = dot(rel, frame->horizontal);
    top[k] = dot(rel, frame->vertical) + p.radius[k];
    r_max = std::max(r_max, p.radius[k]);
    u_lo = std::min(u_lo, u[k] - p.radius[k]);
    u_hi = std::max(u_hi, u[k] + p.radius[k]);
  }
  const double width = settings_.bin_width > 0.0 ? settings_.bin_width : 4.0 * r_max;
  const double middle = 0.5 * (u_lo + u_hi);
  const double half = 0.5 * settings_.central_fraction * (u_hi - u_lo);
  const auto bins = static_cast<std::size_t>(std::max(1.0, std::ceil(2.0 * half / width)));
  // The highest particle top of each bin marks the surface there.
  std::vector<double> best(bins, -std::numeric_limits<double>::infinity());
  std::vector<double> where(bins, nan);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double s = (u[k] - (middle - half)) / width;
    if (s < 0.0 || s >= static_cast<double>(bins)) continue;
    const auto b = static_cast<std::size_t>(s);
    if (top[k] > best[b]) {
      best[b] = top[k];
      where[b] = u[k];
    }
  }
  std::vector<double> x;
  std::vector<double> y;
  for (std::size_t b = 0; b < bins; ++b) {
    if (std::isnan(where[b])) continue;
    x.push_back(where[b]);
    y.push_back(best[b]);
  }
  if (x.size() < 3) return {nan, nan, static_cast<double>(x.size())};
  const analysis_support::Line line = analysis_support::fit_line(x, y);
  return {std::atan(line.slope) * degrees, line.intercept + line.slope * middle,
          static_cast<double>(x.size())};
}

std::vector<AnalysisResult> ReposeAngleAnalysis::results(const AnalysisTable& table,
                                                         const FlowSimulation& sim) const {
  const double from = settings_.average_from * sim.time();
  std::vector<double> angles;
  for (std::size_t k = 0; k < table.time.size(); ++k) {
    if (table.time[k] >= from && !table.rows[k].empty()) angles.push_back(table.rows[k][0]);
  }
  const analysis_support::MeanStd m = analysis_support::mean_std(angles);
  // The magnitude: a drum turning the other way tilts the surface the other way.
  return {{"repose_angle", std::abs(m.mean), "deg", ""},
          {"repose_angle_std", m.std, "deg", ""},
          {"repose_angle_samples", static_cast<double>(m.count), "-", ""},
          {"average_from", from, "s", ""}};
}

void ReposeAngleAnalysis::plot(const AnalysisTable& table,
                               const std::vector<AnalysisResult>& results,
                               const std::filesystem::path& dir, const PlotOptions& options) const {
  const std::filesystem::path png = dir / "repose_angle.png";
  const std::filesystem::path svg = dir / "repose_angle.svg";
  const PlotFiles files = plot_support::files_for(png, svg);
  const auto value = [&](std::string_view name) {
    for (const AnalysisResult& r : results)
      if (r.name == name) return r.value;
    return nan;
  };
  const double mean = value("repose_angle");
  const double sd = value("repose_angle_std");
  const double from = value("average_from");
  std::string data = fmt::format(
      "# pendular {}: dynamic angle of repose\n# columns: time (s), angle (deg)\n", version);
  double sign = 0.0;
  for (std::size_t k = 0; k < table.time.size(); ++k) {
    const double a = table.rows[k].empty() ? nan : table.rows[k][0];
    if (table.time[k] >= from && std::isfinite(a)) sign += a;
    data += fmt::format("{:.6g} {:.6g}\n", table.time[k], a);
  }
  // Plotted as magnitudes, like the result.
  const double flip = sign < 0.0 ? -1.0 : 1.0;
  const double t_end = table.time.empty() ? 1.0 : table.time.back();
  std::string s = plot_support::open_outputs("dynamic angle of repose against time", files.script,
                                             files.png, files.svg, 900, 540);
  s += "set border lw 1.2\n";
  s += plot_support::grid_style("xtics ytics");
  s += "set key bottom right box opaque\n";
  s += "set xlabel 'time t (s)'\nset ylabel 'angle of the free surface (deg)'\n";
  s += fmt::format("set xrange [0:{:.6g}]\n", t_end);
  s += fmt::format("set title {}\n",
                   plot_support::gp_text(fmt::format(
                       "dynamic angle of repose {:.1f} +- {:.1f} deg (mean, std for t >= {:.3g} s)",
                       mean, sd, from)));
  if (std::isfinite(from)) {
    s += fmt::format(
        "set object 1 rect from {:.6g}, graph 0 to {:.6g}, graph 1 fc rgb '#eeeeee' fs solid "
        "noborder behind\n",
        from, t_end);
  }
  const std::string d = plot_support::gp_quote(files.data.filename().string());
  s += fmt::format(
      "plot {} using 1:({:g}*$2) with linespoints pt 7 ps 0.5 lw 1.5 lc rgb '{}' title 'fitted "
      "surface angle', \\\n     {:.6g} with lines dt 2 lw 2 lc rgb '{}' title 'mean'\n",
      d, flip, plot_support::palette_colour(0), std::isfinite(mean) ? mean : 0.0,
      plot_support::palette_colour(1));
  s += plot_support::close_outputs();
  plot_support::render(options, files, s, data);
}

std::shared_ptr<const ScenarioAnalysis> read_repose_angle(TomlTableReader& r,
                                                          const ScenarioSpec& s) {
  ReposeAngleSettings a;
  const CylinderWall* drum = nullptr;
  for (const Wall& w : s.walls) {
    if (const auto* c = std::get_if<CylinderWall>(&w.shape)) {
      drum = c;
      break;
    }
  }
  const auto fallback = [&](const Vec3& v) {
    return drum != nullptr ? std::optional<Vec3>{v} : std::nullopt;
  };
  a.axis_point = r.vec3("axis_point", fallback(drum ? drum->axis_point : Vec3{}), "m");
  a.axis = r.direction("axis", fallback(drum ? drum->axis : Vec3{}));
  if (!frame_of(a.axis, s.gravity))
    r.fail("axis", "is parallel to gravity: the drum has no free-surface angle",
           "an axis not parallel to simulation.gravity");
  a.bin_width = r.real("bin_width", 0.0, {0.0, 1e3}, "m (0: two particle diameters)");
  a.central_fraction = r.real("central_fraction", 0.6, {0.0, 1.0, false, true}, "-");
  a.average_from = r.real("average_from", 0.5, {0.0, 1.0, true, false}, "- (of the final time)");
  return std::make_shared<const ReposeAngleAnalysis>(a);
}

}  // namespace pendular
