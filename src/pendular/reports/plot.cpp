#include "pendular/reports/plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <utility>

#include "pendular/core/error.hpp"
#include "pendular/core/real_from_chars.hpp"
#include "pendular/experiments/sweep_output.hpp"
#include "pendular/io/plot_support.hpp"
#include "pendular/version.hpp"

namespace pendular {

namespace fs = std::filesystem;

using plot_support::close_outputs;
using plot_support::decimate;
using plot_support::files_for;
using plot_support::gp_quote;
using plot_support::gp_text;
using plot_support::grid_style;
using plot_support::line_styles;
using plot_support::log_tics;
using plot_support::open_outputs;
using plot_support::render;

namespace {

constexpr int panel_width = 640;   // px
constexpr int panel_height = 500;  // px

struct Trajectory {
  std::string label;
  std::vector<double> t, x1, x2, v1, v2;  // s, m, m, m/s, m/s
};

Trajectory read_trajectory(const TrajectorySeries& series) {
  std::ifstream in(series.csv);
  if (!in) {
    throw InputError(
        fmt::format("{}: error: cannot read the trajectory file", series.csv.string()));
  }
  constexpr std::string_view header = "t,x1,x2,v1,v2,gap,viscous,capillary,contact";
  Trajectory tr;
  std::string model_name;
  std::string table;
  bool seen_header = false;
  std::size_t line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line.front() == '#') {
      // The effective config: "# [model]" opens a table, "# name = "easo"  # ..." in it.
      const std::string_view body =
          std::string_view{line}.substr(std::min<std::size_t>(2, line.size()));
      if (body.starts_with('[') && body.find(']') != std::string_view::npos) {
        table = std::string{body.substr(1, body.find(']') - 1)};
      } else if (table == "model" && body.starts_with("name = \"")) {
        const auto end = body.find('"', 8);
        if (end != std::string_view::npos) model_name = std::string{body.substr(8, end - 8)};
      }
      continue;
    }
    if (!seen_header) {
      if (line != header) {
        throw InputError(fmt::format("{}:{}: error: expected the trajectory header '{}'",
                                     series.csv.string(), line_no, header));
      }
      seen_header = true;
      continue;
    }
    std::array<double, 5> v{};
    std::string_view rest = line;
    for (double& x : v) {
      const auto comma = rest.find(',');
      const std::string_view f = rest.substr(0, comma);
      const auto [ptr, ec] = real_from_chars(f.data(), f.data() + f.size(), x);
      if (f.empty() || ec != std::errc{} || ptr != f.data() + f.size()) {
        throw InputError(
            fmt::format("{}:{}: error: '{}' is not a number", series.csv.string(), line_no, f));
      }
      rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    }
    tr.t.push_back(v[0]);
    tr.x1.push_back(v[1]);
    tr.x2.push_back(v[2]);
    tr.v1.push_back(v[3]);
    tr.v2.push_back(v[4]);
  }
  if (tr.t.empty()) {
    throw InputError(
        fmt::format("{}: error: no trajectory rows (expected the header '{}' and data)",
                    series.csv.string(), header));
  }
  tr.label = !series.label.empty() ? series.label
             : !model_name.empty() ? model_name
                                   : series.csv.stem().string();
  return tr;
}

/// The first time after t = 0 at which the approach v1 - v2 stopped being positive, or NaN.
double reversal_time(const Trajectory& tr) {
  for (std::size_t i = 1; i < tr.t.size(); ++i) {
    if (tr.t[i] > 0.0 && tr.v1[i - 1] - tr.v2[i - 1] > 0.0 && tr.v1[i] - tr.v2[i] <= 0.0)
      return tr.t[i];
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// x at t = 0, interpolated linearly (the first sample if the trajectory starts later).
double at_time_zero(const std::vector<double>& t, const std::vector<double>& x) {
  const auto it = std::lower_bound(t.begin(), t.end(), 0.0);
  if (it == t.begin()) return x.front();
  if (it == t.end()) return x.back();
  const auto j = static_cast<std::size_t>(it - t.begin());
  const double w = (0.0 - t[j - 1]) / (t[j] - t[j - 1]);
  return x[j - 1] + w * (x[j] - x[j - 1]);
}

/// A panel's title: the case and its liquid, from its rows ("ss-3000cp: oil 3 Pa s, films 0 and
/// 0.2 mm"; a dry case says so). Text for gp_text: the symbols are spelt out.
std::string case_title(const std::string& name, const std::vector<SweepPoint>& points) {
  for (const SweepPoint& p : points) {
    if (p.case_name != name) continue;
    const bool wet = p.viscosity > 0.0 && (p.film_thickness1 > 0.0 || p.film_thickness2 > 0.0);
    if (!wet) return fmt::format("{}: dry", name);
    return fmt::format("{}: liquid of {:g} Pa s, films {:g} and {:g} mm", name, p.viscosity,
                       1e3 * p.film_thickness1, 1e3 * p.film_thickness2);
  }
  return name;
}

}  // namespace

PlotFiles plot_sweep(const fs::path& csv, const fs::path& png, const fs::path& svg,
                     const PlotOptions& options, const std::vector<SweepCriticalStokes>& critical) {
  const std::vector<SweepPoint> points = read_sweep_csv(csv);
  if (points.empty())
    throw InputError(fmt::format("{}: error: the sweep table has no rows to plot", csv.string()));
  PlotFiles files = files_for(png, svg);

  // Cases and models in order of first appearance; a model keeps its colour in every panel.
  std::vector<std::string> cases;
  std::vector<std::string> models;
  for (const SweepPoint& p : points) {
    if (std::find(cases.begin(), cases.end(), p.case_name) == cases.end())
      cases.push_back(p.case_name);
    if (std::find(models.begin(), models.end(), p.model) == models.end()) models.push_back(p.model);
  }
  const bool by_stokes = std::all_of(points.begin(), points.end(), [](const SweepPoint& p) {
    return std::isfinite(p.stokes) && p.stokes > 0.0;
  });
  const auto x_of = [&](const SweepPoint& p) { return by_stokes ? p.stokes : p.speed; };

  // The data: one block per (case, model) with decided runs, sorted by x.
  std::string data = fmt::format(
      "# pendular {}: e against {} from {}; one block per case and model (undecided runs left "
      "out)\n# columns: {} restitution outcome(1 rebound, 0 agglomerate)\n",
      version, by_stokes ? "St" : "impact speed", csv.filename().string(),
      by_stokes ? "stokes" : "speed_m_per_s");
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> block_of;  // (case, model) -> index
  double x_min = std::numeric_limits<double>::infinity();
  double x_max = -x_min;
  std::size_t undecided = 0;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    for (std::size_t m = 0; m < models.size(); ++m) {
      std::vector<const SweepPoint*> rows;
      for (const SweepPoint& p : points) {
        if (p.case_name != cases[c] || p.model != models[m]) continue;
        if (p.outcome == CollisionOutcome::undecided) {
          ++undecided;
          continue;
        }
        rows.push_back(&p);
      }
      if (rows.empty()) continue;
      std::stable_sort(rows.begin(), rows.end(), [&](const SweepPoint* a, const SweepPoint* b) {
        return x_of(*a) < x_of(*b);
      });
      if (!block_of.empty()) data += "\n\n";
      block_of[{c, m}] = block_of.size();
      data += fmt::format("# case '{}', model '{}'\n", cases[c], models[m]);
      for (const SweepPoint* p : rows) {
        data += fmt::format("{:.10g} {:.10g} {}\n", x_of(*p), p->restitution,
                            p->outcome == CollisionOutcome::rebound ? 1 : 0);
        x_min = std::min(x_min, x_of(*p));
        x_max = std::max(x_max, x_of(*p));
      }
    }
  }
  if (block_of.empty()) {
    throw InputError(
        fmt::format("{}: error: every run is undecided; nothing to plot", csv.string()));
  }

  const std::size_t cols = cases.size() <= 3 ? cases.size() : 2;
  const std::size_t rows = (cases.size() + cols - 1) / cols;
  const int width = std::max(800, static_cast<int>(cols) * panel_width);
  const int height = std::max(560, static_cast<int>(rows) * panel_height);

  std::string xrange;
  if (by_stokes) {
    xrange = fmt::format("[{:.6g}:{:.6g}]", x_min / 1.25, x_max * 1.25);
  } else {
    const double pad = x_max > x_min ? 0.05 * (x_max - x_min) : 0.1 * x_max;
    xrange = fmt::format("[{:.6g}:{:.6g}]", x_min - pad, x_max + pad);
  }

  std::string s = open_outputs(
      fmt::format("coefficient of restitution against {} (Fig. 4 of Danczyk, Fullard & "
                  "Holland) from {}",
                  by_stokes ? "Stokes number" : "impact speed", csv.filename().string()),
      files.script, files.png, files.svg, width, height);
  s += line_styles(models.size());
  s += "set border lw 1.2\n";
  s += grid_style("xtics ytics mxtics");
  s += "set key top left box opaque samplen 2 spacing 1.2\n";
  s += "set yrange [0:1]\nset ytics 0.2\nset mytics 2\n";
  s += fmt::format("set xrange {}\n", xrange);
  if (by_stokes) {
    s += "set logscale x\nset format x '%g'\n";
    s += fmt::format("set xtics ({})\n", fmt::join(log_tics(x_min / 1.25, x_max * 1.25), ", "));
    s += "set xlabel 'Stokes number St = m_{eff} u_0 / (6{/Symbol p}{/Symbol m} r_{eff}^2)'\n";
  } else {
    s += "unset logscale x\nset format x '%g'\n";
    s += "set xlabel 'impact speed u_0 (m/s)'\n";
  }
  s += "set ylabel 'effective restitution e = (v_{2f} - v_{1f}) / v_{1i}'\n";
  if (undecided > 0) s += fmt::format("# {} undecided runs are left out\n", undecided);
  s += fmt::format("set multiplot layout {},{} title '{}'\n", rows, cols,
                   by_stokes ? "effective restitution e against the Stokes number St (head-on "
                               "collisions of two spheres through their films)"
                             : "effective restitution e against the impact speed u_0");
  const std::string data_name = gp_quote(files.data.filename().string());
  for (std::size_t c = 0; c < cases.size(); ++c) {
    s += fmt::format("# panel {}: case '{}'\n", c + 1, cases[c]);
    s += fmt::format("set title {}\n", gp_text(case_title(cases[c], points)));
    std::vector<std::string> curves;
    for (std::size_t m = 0; m < models.size(); ++m) {
      const auto it = block_of.find({c, m});
      if (it == block_of.end()) continue;
      curves.push_back(fmt::format("{} index {} using 1:2 with linespoints ls {} title {}",
                                   data_name, it->second, m + 1, gp_text(models[m])));
    }
    if (curves.empty()) curves.emplace_back("NaN notitle");
    // The critical St of each model, where found, as a dashed line in the model's colour.
    int arrows = 0;
    for (const SweepCriticalStokes& k : critical) {
      const auto m = std::find(models.begin(), models.end(), k.model);
      const double st = k.critical();
      if (k.case_name != cases[c] || m == models.end() || !by_stokes || !std::isfinite(st))
        continue;
      s += fmt::format(
          "set arrow {} from {:.6g}, graph 0 to {:.6g}, graph 1 nohead lw 1.5 dt 2 lc rgb '{}'\n",
          ++arrows, st, st,
          plot_support::palette_colour(static_cast<std::size_t>(m - models.begin())));
    }
    s += fmt::format("plot {}\n", fmt::join(curves, ", \\\n     "));
    if (arrows > 0) s += "unset arrow\n";
  }
  s += "unset multiplot\n";
  s += close_outputs();
  render(options, files, s, data);
  return files;
}

PlotFiles plot_trajectories(const std::vector<TrajectorySeries>& series, const fs::path& png,
                            const fs::path& svg, const PlotOptions& options,
                            const std::string& caption) {
  if (series.empty()) throw InputError("error: no trajectory files to plot");
  PlotFiles files = files_for(png, svg);
  std::string data = fmt::format(
      "# pendular {}: displacement of both spheres against the time since the films touched\n"
      "# columns: t_ms displacement1_mm displacement2_mm (x - x at t = 0); one block per file\n",
      version);
  std::vector<Trajectory> trajectories;
  trajectories.reserve(series.size());
  for (const TrajectorySeries& one : series) trajectories.push_back(read_trajectory(one));
  // Default time axis: up to where the shortest run ends (or 1.5 times the latest reversal of the
  // approach, if later), so that the early rebound of one model is not squeezed by the long
  // bridge of another; never past the longest run.
  double shortest_end = std::numeric_limits<double>::infinity();
  double longest_end = 0.0;
  double latest_reversal = 0.0;
  for (const Trajectory& tr : trajectories) {
    shortest_end = std::min(shortest_end, tr.t.back());
    longest_end = std::max(longest_end, tr.t.back());
    const double reversal = reversal_time(tr);
    if (std::isfinite(reversal)) latest_reversal = std::max(latest_reversal, reversal);
  }
  const double t_max = std::min(longest_end, std::max(shortest_end, 1.5 * latest_reversal));

  for (std::size_t i = 0; i < trajectories.size(); ++i) {
    const Trajectory& tr = trajectories[i];
    const double x1_0 = at_time_zero(tr.t, tr.x1);
    const double x2_0 = at_time_zero(tr.t, tr.x2);
    // At most 1000 points of the approach, 4000 on the default time axis and 1000 beyond.
    const auto index_of = [&](double time) {
      return static_cast<std::size_t>(std::lower_bound(tr.t.begin(), tr.t.end(), time) -
                                      tr.t.begin());
    };
    const std::size_t zero = index_of(0.0);
    const std::size_t shown = std::max(zero, index_of(t_max));
    std::vector<std::size_t> keep;
    decimate(keep, 0, zero, 1000);
    decimate(keep, zero, shown, 4000);
    decimate(keep, shown, tr.t.size(), 1000);
    if (i > 0) data += "\n\n";
    data += fmt::format("# {} ({})\n", tr.label, series[i].csv.string());
    for (const std::size_t k : keep) {
      data += fmt::format("{:.9g} {:.9g} {:.9g}\n", tr.t[k] * 1e3, (tr.x1[k] - x1_0) * 1e3,
                          (tr.x2[k] - x2_0) * 1e3);
    }
  }

  std::string s = open_outputs(
      "displacement of both spheres against the time since the films touched (Fig. 3 of "
      "Danczyk, Fullard & Holland)",
      files.script, files.png, files.svg, 900, 600);
  s += line_styles(series.size());
  s += "set border lw 1.2\n";
  s += grid_style("xtics ytics");
  s += "set key top left box opaque samplen 3 spacing 1.2\n";
  s += "# t < 0 is the approach; set xrange [*:*] shows everything\n";
  s += fmt::format("set xrange [0:{:.6g}]\n", t_max * 1e3);
  s += "set xlabel 'time since the films touched t (ms)'\n";
  s += "set ylabel 'displacement x - x(t = 0) (mm)'\n";
  s += fmt::format("set title {}\n",
                   gp_text(caption.empty() ? std::string{"sphere 1 (striker) solid, sphere 2 "
                                                         "(target) dashed"}
                                           : caption + "; sphere 1 (striker) solid, sphere 2 "
                                                       "(target) dashed"));
  const std::string data_name = gp_quote(files.data.filename().string());
  std::vector<std::string> curves;
  for (std::size_t i = 0; i < series.size(); ++i) {
    curves.push_back(fmt::format("{} index {} using 1:2 with lines ls {} dt 1 title {}", data_name,
                                 i, i + 1, gp_text(trajectories[i].label)));
    curves.push_back(
        fmt::format("{} index {} using 1:3 with lines ls {} dt 2 notitle", data_name, i, i + 1));
  }
  curves.emplace_back("NaN with lines lc rgb 'black' lw 2 dt 1 title 'sphere 1'");
  curves.emplace_back("NaN with lines lc rgb 'black' lw 2 dt 2 title 'sphere 2'");
  s += fmt::format("plot {}\n", fmt::join(curves, ", \\\n     "));
  s += close_outputs();
  render(options, files, s, data);
  return files;
}

}  // namespace pendular
