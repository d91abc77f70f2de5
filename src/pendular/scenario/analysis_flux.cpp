#include "pendular/scenario/analysis_flux.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pendular/engine/flow_simulation.hpp"
#include "pendular/io/plot_support.hpp"
#include "pendular/io/toml_reader.hpp"
#include "pendular/scenario/analysis_statistics.hpp"
#include "pendular/scenario/scenario_spec.hpp"
#include "pendular/version.hpp"

namespace pendular {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

}  // namespace

std::vector<std::string> FluxAnalysis::columns() const {
  return {"mass_flux_kg/s", "particles_in_slab"};
}

std::vector<double> FluxAnalysis::sample(const FlowSimulation& sim) const {
  const ParticleStore& p = sim.particles();
  const Domain& domain = sim.settings().domain;
  const double half = 0.5 * settings_.thickness;
  double carried = 0.0;
  std::size_t inside = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    Vec3 d = p.position[k] - settings_.point;
    // The nearest image across periodic faces: a slab at a periodic face wraps round.
    for (int a = 0; a < 3; ++a) {
      if (!domain.periodic[static_cast<std::size_t>(a)]) continue;
      const double length = component(domain.length(), a);
      component(d, a) -= length * std::round(component(d, a) / length);
    }
    if (std::abs(dot(d, settings_.normal)) >= half) continue;
    carried += p.mass[k] * dot(p.velocity[k], settings_.normal);
    ++inside;
  }
  return {carried / settings_.thickness, static_cast<double>(inside)};
}

std::vector<AnalysisResult> FluxAnalysis::results(const AnalysisTable& table,
                                                  const FlowSimulation& sim) const {
  const double from = settings_.average_from * sim.time();
  std::vector<double> flux;
  for (std::size_t k = 0; k < table.time.size(); ++k)
    if (table.time[k] >= from && !table.rows[k].empty()) flux.push_back(table.rows[k][0]);
  const analysis_support::MeanStd m = analysis_support::mean_std(flux);
  return {{"mass_flux", m.mean, "kg/s", ""},
          {"mass_flux_std", m.std, "kg/s", ""},
          {"flux_samples", static_cast<double>(m.count), "-", ""},
          {"average_from", from, "s", ""}};
}

void FluxAnalysis::plot(const AnalysisTable& table, const std::vector<AnalysisResult>& results,
                        const std::filesystem::path& dir, const PlotOptions& options) const {
  const PlotFiles files = plot_support::files_for(dir / "flux.png", dir / "flux.svg");
  const auto value = [&](std::string_view name) {
    for (const AnalysisResult& r : results)
      if (r.name == name) return r.value;
    return nan;
  };
  std::string data = fmt::format(
      "# pendular {}: mass flux through a plane\n# columns: time (s), flux (g/s)\n", version);
  for (std::size_t k = 0; k < table.time.size(); ++k)
    data += fmt::format("{:.6g} {:.6g}\n", table.time[k], 1e3 * table.rows[k][0]);
  const double mean = value("mass_flux");
  std::string s = plot_support::open_outputs("mass flux through the plane", files.script, files.png,
                                             files.svg, 900, 540);
  s += "set border lw 1.2\n";
  s += plot_support::grid_style("xtics ytics");
  s += "set key top right box opaque\n";
  s += "set xlabel 'time t (s)'\nset ylabel 'mass flux through the plane (g/s)'\n";
  s += fmt::format("set title {}\n",
                   plot_support::gp_text(fmt::format(
                       "mean mass flux {:.4g} +- {:.2g} g/s (t >= {:.3g} s)", 1e3 * mean,
                       1e3 * value("mass_flux_std"), value("average_from"))));
  const std::string d = plot_support::gp_quote(files.data.filename().string());
  s += fmt::format(
      "plot {} using 1:2 with lines lw 1.5 lc rgb '{}' title 'slab estimate', \\\n     {:.6g} "
      "with lines dt 2 lw 2 lc rgb '{}' title 'mean'\n",
      d, plot_support::palette_colour(0), std::isfinite(mean) ? 1e3 * mean : 0.0,
      plot_support::palette_colour(1));
  s += plot_support::close_outputs();
  plot_support::render(options, files, s, data);
}

std::shared_ptr<const ScenarioAnalysis> read_flux(TomlTableReader& r, const ScenarioSpec& s) {
  FluxSettings a;
  a.point = r.vec3("point", std::nullopt, "m");
  a.normal = r.direction("normal", std::nullopt);
  double largest = 0.0;
  for (const InsertionGroup& g : s.groups) {
    if (g.method == InsertionGroup::Method::lattice || g.method == InsertionGroup::Method::random)
      largest = std::max(largest, g.radii.max_possible_radius());
  }
  for (const PourSpec& pour : s.pours)
    largest = std::max(largest, pour.group.radii.max_possible_radius());
  a.thickness = r.real("thickness", largest > 0.0 ? 4.0 * largest : std::optional<double>{},
                       {0.0, 1e3, false, true}, "m (the slab about the plane)");
  a.average_from = r.real("average_from", 0.5, {0.0, 1.0, true, false}, "- (of the final time)");
  return std::make_shared<const FluxAnalysis>(a);
}

}  // namespace pendular
