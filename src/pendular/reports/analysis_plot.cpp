#include "pendular/reports/analysis_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pendular/core/error.hpp"
#include "pendular/io/plot_support.hpp"
#include "pendular/version.hpp"

namespace pendular {

namespace fs = std::filesystem;
using plot_support::close_outputs;
using plot_support::files_for;
using plot_support::gp_quote;
using plot_support::gp_text;
using plot_support::grid_style;
using plot_support::log_tics;
using plot_support::open_outputs;
using plot_support::palette_colour;
using plot_support::render;

namespace {

std::string value_text(double v, const std::string& unit) {
  return unit.empty() || unit == "-" ? fmt::format("{:.4g}", v) : fmt::format("{:.4g} {}", v, unit);
}

/// x range and tics of a log Stokes axis covering [lo, hi].
std::string log_axis(double lo, double hi) {
  const double a = lo / 1.25;
  const double b = hi * 1.25;
  std::string s =
      fmt::format("set logscale x\nset xrange [{:.6g}:{:.6g}]\nset format x '%g'\n", a, b);
  const std::vector<std::string> tics = log_tics(a, b);
  if (!tics.empty()) s += fmt::format("set xtics ({})\n", fmt::join(tics, ", "));
  return s;
}

}  // namespace

std::string parameter_label(const ParameterFit& p) {
  const std::string& name = p.parameter.symbol.empty() ? p.parameter.key : p.parameter.symbol;
  return fmt::format("{} = {}", name, value_text(p.value, p.parameter.unit));
}

PlotFiles plot_track_analysis(const Tracks& tr, const TrackAnalysis& a, const fs::path& png,
                              const fs::path& svg, const PlotOptions& options) {
  PlotFiles files = files_for(png, svg);
  const double tc = a.collision_time;
  // Displacement of each sphere (projected on the axis 1 -> 2) from its pre-collision line at the
  // collision instant, in mm; time from the collision in ms.
  const double d1 = a.pre1.at(tc);
  const double d2 = a.pre2.at(tc);
  std::string data = fmt::format(
      "# pendular {}: tracks of {} and the fitted lines\n# columns: t - t_collision (ms), "
      "displacement (mm) along the axis sphere 1 -> sphere 2\n",
      version, a.source);
  std::vector<std::size_t> keep;
  plot_support::decimate(keep, 0, tr.t.size(), 5000);
  data += "# index 0: sphere 1 measured\n";
  for (const std::size_t k : keep)
    data +=
        fmt::format("{:.6g} {:.6g}\n", (tr.t[k] - tc) * 1e3, (a.direction * tr.x1[k] - d1) * 1e3);
  data += "\n\n# index 1: sphere 2 measured\n";
  for (const std::size_t k : keep)
    data +=
        fmt::format("{:.6g} {:.6g}\n", (tr.t[k] - tc) * 1e3, (a.direction * tr.x2[k] - d2) * 1e3);
  // index 2..5: fitted lines over their windows; 6..9: their extensions to the collision.
  const LineFit* fits[4] = {&a.pre1, &a.post1, &a.pre2, &a.post2};
  const double offsets[4] = {d1, d1, d2, d2};
  const auto segment = [&](const LineFit& f, double offset, double t0, double t1) {
    return fmt::format("{:.6g} {:.6g}\n{:.6g} {:.6g}\n", (t0 - tc) * 1e3, (f.at(t0) - offset) * 1e3,
                       (t1 - tc) * 1e3, (f.at(t1) - offset) * 1e3);
  };
  for (int i = 0; i < 4; ++i) {
    data += fmt::format("\n\n# index {}: fitted line\n", 2 + i);
    data += segment(*fits[i], offsets[i], fits[i]->t_begin, fits[i]->t_end);
  }
  for (int i = 0; i < 4; ++i) {
    data += fmt::format("\n\n# index {}: extension to the collision\n", 6 + i);
    const bool pre = i % 2 == 0;
    data += pre ? segment(*fits[i], offsets[i], fits[i]->t_end, tc)
                : segment(*fits[i], offsets[i], tc, fits[i]->t_begin);
  }

  std::string s = open_outputs(
      fmt::format("tracks of {} with the fitted velocity lines (Fig. 3 style)", a.source),
      files.script, files.png, files.svg, 900, 600);
  s += "set border lw 1.2\n";
  s += grid_style("xtics ytics");
  s += "set key top left box opaque samplen 4 spacing 1.2\n";
  s += fmt::format("set xrange [{:.6g}:{:.6g}]\n", (tr.t.front() - tc) * 1e3,
                   (tr.t.back() - tc) * 1e3);
  s += "set xlabel 'time from the collision t - t_c (ms)'\n";
  s += "set ylabel 'displacement along sphere 1 -> 2 (mm)'\n";
  std::string title =
      fmt::format("{}: e = {:.3f} +- {:.3f}", fs::path{a.source}.filename().string(),
                  a.restitution.value, a.restitution.error);
  if (a.stokes) title += fmt::format(", St = {:.3g} +- {:.2g}", a.stokes->value, a.stokes->error);
  title += fmt::format(", {}", to_string(a.outcome));
  s += fmt::format("set title {}\n", gp_text(title));
  s += "# the fit windows (grey) and the collision instant (dashed)\n";
  s += fmt::format(
      "set object 1 rect from {:.6g}, graph 0 to {:.6g}, graph 1 fc rgb '#eeeeee' fs solid "
      "noborder behind\n",
      (a.pre1.t_begin - tc) * 1e3, (a.pre1.t_end - tc) * 1e3);
  s += fmt::format(
      "set object 2 rect from {:.6g}, graph 0 to {:.6g}, graph 1 fc rgb '#eeeeee' fs solid "
      "noborder behind\n",
      (a.post1.t_begin - tc) * 1e3, (a.post1.t_end - tc) * 1e3);
  s += "set arrow 1 from 0, graph 0 to 0, graph 1 nohead dt 2 lc rgb '#666666'\n";
  const std::string c1{palette_colour(0)};
  const std::string c2{palette_colour(1)};
  const std::string d = gp_quote(files.data.filename().string());
  std::vector<std::string> curves = {
      fmt::format("{} index 0 using 1:2 with points pt 6 ps 0.6 lc rgb '{}' title 'sphere 1 "
                  "(striker) measured'",
                  d, c1),
      fmt::format("{} index 1 using 1:2 with points pt 4 ps 0.6 lc rgb '{}' title 'sphere 2 "
                  "(target) measured'",
                  d, c2),
      fmt::format("{} index 2 using 1:2 with lines lw 2.5 lc rgb '{}' dt 1 title 'fitted "
                  "lines, sphere 1'",
                  d, c1),
      fmt::format("{} index 3 using 1:2 with lines lw 2.5 lc rgb '{}' dt 1 notitle", d, c1),
      fmt::format("{} index 4 using 1:2 with lines lw 2.5 lc rgb '{}' dt 2 title 'fitted "
                  "lines, sphere 2'",
                  d, c2),
      fmt::format("{} index 5 using 1:2 with lines lw 2.5 lc rgb '{}' dt 2 notitle", d, c2)};
  for (int i = 0; i < 4; ++i) {
    curves.push_back(fmt::format("{} index {} using 1:2 with lines lw 1 lc rgb '{}' dt 3 notitle",
                                 d, 6 + i, i < 2 ? c1 : c2));
  }
  s += fmt::format("plot {}\n", fmt::join(curves, ", \\\n     "));
  s += close_outputs();
  plot_support::render(options, files, s, data);
  return files;
}

PlotFiles plot_measurements(const std::vector<TrackAnalysis>& analyses, const fs::path& png,
                            const fs::path& svg, const PlotOptions& options) {
  if (analyses.empty()) throw InputError("error: no analysed records to plot");
  PlotFiles files = files_for(png, svg);
  const bool by_stokes = std::all_of(analyses.begin(), analyses.end(),
                                     [](const TrackAnalysis& a) { return a.stokes.has_value(); });
  std::string data = fmt::format(
      "# pendular {}: measured e against {}\n# columns: x x_error e e_error; index 0 rebound, "
      "index 1 agglomerate\n",
      version, by_stokes ? "St" : "the approach speed (m/s)");
  double lo = std::numeric_limits<double>::infinity();
  double hi = 0.0;
  for (const CollisionOutcome outcome :
       {CollisionOutcome::rebound, CollisionOutcome::agglomerate}) {
    data += outcome == CollisionOutcome::rebound ? "# rebound\n" : "\n\n# agglomerate\n";
    std::size_t rows = 0;
    for (const TrackAnalysis& a : analyses) {
      if (a.outcome != outcome) continue;
      const Estimate x = by_stokes ? *a.stokes : a.approach_speed;
      data += fmt::format("{:.6g} {:.4g} {:.6g} {:.4g}  # {}\n", x.value, x.error,
                          a.restitution.value, a.restitution.error, a.source);
      lo = std::min(lo, x.value);
      hi = std::max(hi, x.value);
      ++rows;
    }
    if (rows == 0) data += "nan nan nan nan\n";  // keeps the block (and its index) present
  }
  std::string s =
      open_outputs(fmt::format("measured coefficient of restitution against {} ({} records)",
                               by_stokes ? "Stokes number" : "approach speed", analyses.size()),
                   files.script, files.png, files.svg, 900, 600);
  s += "set border lw 1.2\n";
  s += grid_style(by_stokes ? "xtics ytics mxtics" : "xtics ytics");
  s += "set key top left box opaque samplen 2 spacing 1.2\n";
  s += "set yrange [-0.05:1]\nset ytics 0.2\nset mytics 2\n";
  if (by_stokes) {
    s += log_axis(lo, hi);
    s += "set xlabel 'Stokes number St = m_{eff} u_0 / (6{/Symbol p}{/Symbol m} r_{eff}^2)'\n";
  } else {
    s += "set xlabel 'approach speed v_{1i} - v_{2i} (m/s)'\n";
  }
  s += "set ylabel 'coefficient of restitution e'\n";
  s += fmt::format(
      "set title {}\n",
      gp_text(fmt::format("measured restitution e against St ({} records)", analyses.size())));
  const std::string d = gp_quote(files.data.filename().string());
  s += fmt::format(
      "plot {} index 0 using 1:3:2:4 with xyerrorbars pt 7 ps 1.2 lc rgb '{}' title 'rebound', "
      "\\\n     {} index 1 using 1:3:2:4 with xyerrorbars pt 6 ps 1.2 lc rgb '{}' title "
      "'agglomerate'\n",
      d, palette_colour(0), d, palette_colour(1));
  s += close_outputs();
  render(options, files, s, data);
  return files;
}

PlotFiles plot_fit(const std::vector<Measurement>& points, const std::vector<ModelFit>& fits,
                   const fs::path& png, const fs::path& svg, const PlotOptions& options) {
  if (points.empty()) throw InputError("error: no measured points to plot");
  PlotFiles files = files_for(png, svg);
  std::string data = fmt::format(
      "# pendular {}: measured e against St and the fitted models\n# index 0: St e e_error "
      "St_error (measured; 0 = none); index 1..: St e of each model\n",
      version);
  double lo = std::numeric_limits<double>::infinity();
  double hi = 0.0;
  for (const Measurement& m : points) {
    data += fmt::format("{:.6g} {:.6g} {:.4g} {:.4g}  # {}\n", m.stokes, m.restitution,
                        m.restitution_error, std::isfinite(m.stokes_error) ? m.stokes_error : 0.0,
                        m.label);
    lo = std::min(lo, m.stokes);
    hi = std::max(hi, m.stokes);
  }
  for (const ModelFit& f : fits) {
    data += fmt::format("\n\n# model {}\n", f.model);
    if (f.curve.empty()) data += "nan nan\n";
    for (const auto& [st, e] : f.curve) {
      data += fmt::format("{:.6g} {:.6g}\n", st, e);
      lo = std::min(lo, st);
      hi = std::max(hi, st);
    }
  }
  std::string s = open_outputs("measured e against St with the fitted models", files.script,
                               files.png, files.svg, 900, 640);
  s += "set border lw 1.2\n";
  s += grid_style("xtics ytics mxtics");
  s += "# the key sits above e = 1, in room made for it, so that it hides no data\n";
  s += "set key top left Left reverse box opaque samplen 3 spacing 1.2\n";
  s += fmt::format("set yrange [-0.05:{:.3f}]\nset ytics 0, 0.2, 1\nset mytics 2\n",
                   1.02 + 0.075 * static_cast<double>(fits.size() + 1));
  s += log_axis(lo * 1.2, hi / 1.2);
  s += "set xlabel 'Stokes number St = m_{eff} u_0 / (6{/Symbol p}{/Symbol m} r_{eff}^2)'\n";
  s += "set ylabel 'coefficient of restitution e'\n";
  s += fmt::format(
      "set title {}\n",
      gp_text(fits.size() == 1
                  ? fmt::format("{} fitted to the measured e", fits.front().model)
                  : fmt::format("{} models fitted to the measured e, ranked by AIC", fits.size())));
  const std::string d = gp_quote(files.data.filename().string());
  std::vector<std::string> curves;
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const ModelFit& f = fits[i];
    std::vector<std::string> labels;
    for (const ParameterFit& p : f.parameters) {
      labels.push_back(
          fmt::format("{} [{:.3g}, {:.3g}]", parameter_label(p), p.ci_lower, p.ci_upper));
    }
    const std::string title =
        fmt::format("{}: {}, chi2 = {:.3g}", f.model, fmt::join(labels, ", "), f.chi2);
    curves.push_back(
        fmt::format("{} index {} using 1:2 with lines lw {} lc rgb '{}' dt {} title {}", d, i + 1,
                    i == 0 ? 2.5 : 1.8, palette_colour(i), i == 0 ? 1 : 2, gp_text(title)));
  }
  curves.push_back(fmt::format(
      "{} index 0 using 1:2:4:3 with xyerrorbars pt 7 ps 1.1 lc rgb 'black' title 'measured'", d));
  s += fmt::format("plot {}\n", fmt::join(curves, ", \\\n     "));
  s += close_outputs();
  render(options, files, s, data);
  return files;
}

}  // namespace pendular
