#include "pendular/scenario/analysis_profile.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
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
/// The quantities per bin, in column order.
constexpr std::array<const char*, 6> quantities{"packing_fraction", "velocity_x_m/s",
                                                "velocity_y_m/s",   "velocity_z_m/s",
                                                "coordination",     "liquid_content"};

}  // namespace

double sphere_slab_volume(double c, double r, double a, double b) noexcept {
  const double lo = std::max(a, c - r) - c;
  const double hi = std::min(b, c + r) - c;
  if (!(hi > lo)) return 0.0;
  const auto antiderivative = [r](double u) { return r * r * u - u * u * u / 3.0; };
  return pi * (antiderivative(hi) - antiderivative(lo));
}

std::vector<std::string> ProfileAnalysis::columns() const {
  std::vector<std::string> names;
  for (int b = 0; b < settings_.bins; ++b)
    for (const char* q : quantities) names.push_back(fmt::format("bin{:02}_{}", b, q));
  return names;
}

std::vector<double> ProfileAnalysis::sample(const FlowSimulation& sim) const {
  const ParticleStore& p = sim.particles();
  const std::vector<std::uint32_t> z = sim.coordination();
  const auto bins = static_cast<std::size_t>(settings_.bins);
  const int a = settings_.axis;
  const double lo = component(settings_.lo, a);
  const double width = (component(settings_.hi, a) - lo) / static_cast<double>(bins);
  double cross_section = 1.0;
  for (int c = 0; c < 3; ++c)
    if (c != a) cross_section *= component(settings_.hi, c) - component(settings_.lo, c);
  std::vector<double> solid(bins, 0.0);
  std::vector<double> mass(bins, 0.0);
  std::vector<Vec3> momentum(bins);
  std::vector<double> count(bins, 0.0);
  std::vector<double> links(bins, 0.0);
  std::vector<double> liquid(bins, 0.0);
  std::vector<double> volume(bins, 0.0);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3& x = p.position[k];
    bool across = true;  // inside the region across the axis
    for (int c = 0; c < 3; ++c) {
      if (c == a) continue;
      across = across && component(x, c) >= component(settings_.lo, c) &&
               component(x, c) < component(settings_.hi, c);
    }
    if (!across) continue;
    const double u = component(x, a);
    const double r = p.radius[k];
    // The sphere's volume in each slab it reaches.
    const auto first = static_cast<std::ptrdiff_t>(std::floor((u - r - lo) / width));
    const auto last = static_cast<std::ptrdiff_t>(std::floor((u + r - lo) / width));
    for (std::ptrdiff_t b = std::max<std::ptrdiff_t>(first, 0);
         b <= std::min<std::ptrdiff_t>(last, static_cast<std::ptrdiff_t>(bins) - 1); ++b) {
      const double from = lo + static_cast<double>(b) * width;
      solid[static_cast<std::size_t>(b)] += sphere_slab_volume(u, r, from, from + width);
    }
    const double s = (u - lo) / width;
    if (s < 0.0 || s >= static_cast<double>(bins)) continue;
    const auto b = static_cast<std::size_t>(s);
    mass[b] += p.mass[k];
    momentum[b] += p.velocity[k] * p.mass[k];
    count[b] += 1.0;
    links[b] += z[k];
    liquid[b] += p.liquid_volume[k];
    volume[b] += sphere_volume(r);
  }
  std::vector<double> row;
  row.reserve(bins * quantities.size());
  for (std::size_t b = 0; b < bins; ++b) {
    const Vec3 v = mass[b] > 0.0 ? momentum[b] * (1.0 / mass[b]) : Vec3{nan, nan, nan};
    row.push_back(solid[b] / (width * cross_section));
    row.push_back(v.x);
    row.push_back(v.y);
    row.push_back(v.z);
    row.push_back(count[b] > 0.0 ? links[b] / count[b] : nan);
    row.push_back(volume[b] > 0.0 ? liquid[b] / volume[b] : nan);
  }
  return row;
}

std::vector<AnalysisResult> ProfileAnalysis::results(const AnalysisTable& table,
                                                     const FlowSimulation& sim) const {
  const double from = settings_.average_from * sim.time();
  std::array<std::vector<double>, quantities.size()> means;
  for (std::size_t k = 0; k < table.time.size(); ++k) {
    if (table.time[k] < from || table.rows[k].empty()) continue;
    for (std::size_t q = 0; q < quantities.size(); ++q) {
      // The region's value: the slabs' mean (they have equal volumes).
      double sum = 0.0;
      std::size_t n = 0;
      for (int b = 0; b < settings_.bins; ++b) {
        const double v = table.rows[k][static_cast<std::size_t>(b) * quantities.size() + q];
        if (std::isfinite(v)) {
          sum += v;
          ++n;
        }
      }
      if (n > 0) means[q].push_back(sum / static_cast<double>(n));
    }
  }
  const auto mean = [&](std::size_t q) { return analysis_support::mean_std(means[q]).mean; };
  return {{"packing_fraction", mean(0), "-", ""}, {"velocity_x", mean(1), "m/s", ""},
          {"velocity_y", mean(2), "m/s", ""},     {"velocity_z", mean(3), "m/s", ""},
          {"coordination", mean(4), "-", ""},     {"liquid_content", mean(5), "-", ""},
          {"average_from", from, "s", ""}};
}

void ProfileAnalysis::plot(const AnalysisTable& table, const std::vector<AnalysisResult>& results,
                           const std::filesystem::path& dir, const PlotOptions& options) const {
  const PlotFiles files = plot_support::files_for(dir / "profile.png", dir / "profile.svg");
  double from = nan;
  for (const AnalysisResult& r : results)
    if (r.name == "average_from") from = r.value;
  const auto bins = static_cast<std::size_t>(settings_.bins);
  const int a = settings_.axis;
  const double lo = component(settings_.lo, a);
  const double width = (component(settings_.hi, a) - lo) / static_cast<double>(bins);
  std::string data = fmt::format(
      "# pendular {}: profiles averaged over t >= {:.6g} s\n# columns: position (mm), packing "
      "fraction, |mean velocity| (m/s), coordination, liquid content\n",
      version, from);
  for (std::size_t b = 0; b < bins; ++b) {
    std::array<std::vector<double>, quantities.size()> v;
    for (std::size_t k = 0; k < table.time.size(); ++k) {
      if (table.time[k] < from || table.rows[k].empty()) continue;
      for (std::size_t q = 0; q < quantities.size(); ++q)
        v[q].push_back(table.rows[k][b * quantities.size() + q]);
    }
    const auto m = [&](std::size_t q) { return analysis_support::mean_std(v[q]).mean; };
    const double speed = std::sqrt(m(1) * m(1) + m(2) * m(2) + m(3) * m(3));
    data +=
        fmt::format("{:.6g} {:.6g} {:.6g} {:.6g} {:.6g}\n",
                    1e3 * (lo + (static_cast<double>(b) + 0.5) * width), m(0), speed, m(4), m(5));
  }
  std::string s = plot_support::open_outputs("profiles along the region", files.script, files.png,
                                             files.svg, 1100, 420);
  s += "set border lw 1.2\nset multiplot layout 1,4\n";
  s += plot_support::grid_style("xtics ytics");
  const std::string d = plot_support::gp_quote(files.data.filename().string());
  const char* labels[] = {"packing fraction", "|mean velocity| (m/s)", "coordination",
                          "liquid content"};
  for (int q = 0; q < 4; ++q) {
    s += fmt::format("set xlabel {}\nset ylabel '{} (mm)'\nunset key\n",
                     plot_support::gp_text(labels[q]), "xyz"[a]);
    s += fmt::format("plot {} using {}:1 with linespoints pt 7 ps 0.6 lw 1.5 lc rgb '{}'\n", d,
                     q + 2, plot_support::palette_colour(static_cast<std::size_t>(q)));
  }
  s += "unset multiplot\n";
  s += plot_support::close_outputs();
  plot_support::render(options, files, s, data);
}

std::shared_ptr<const ScenarioAnalysis> read_profile(TomlTableReader& r, const ScenarioSpec& s) {
  ProfileSettings a;
  a.lo = r.vec3("lo", s.domain.lo, "m");
  a.hi = r.vec3("hi", s.domain.hi, "m");
  if (!(a.hi.x > a.lo.x && a.hi.y > a.lo.y && a.hi.z > a.lo.z))
    r.fail("hi", "must exceed lo in x, y and z", "hi > lo componentwise");
  const std::string axis = r.text("axis", "z", {"x", "y", "z"});
  a.axis = axis[0] - 'x';
  a.bins = static_cast<int>(r.integer("bins", 10, {1.0, 1000.0}));
  a.average_from = r.real("average_from", 0.5, {0.0, 1.0, true, false}, "- (of the final time)");
  return std::make_shared<const ProfileAnalysis>(a);
}

}  // namespace pendular
