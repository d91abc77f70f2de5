#include "pendular/reports/analysis_output.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pendular/core/error.hpp"
#include "pendular/io/csv_table.hpp"
#include "pendular/version.hpp"

namespace pendular {

namespace {

std::string velocity(const Estimate& e) {
  return fmt::format("{:+.4f} ± {:.4f} m/s", e.value, e.error);
}

std::string window(const LineFit& f) {
  return fmt::format("{:8.2f} .. {:.2f} ms ({} frames)", f.t_begin * 1e3, f.t_end * 1e3, f.count);
}

void comment_block(std::string& out, std::string_view text) {
  std::istringstream in{std::string{text}};
  for (std::string line; std::getline(in, line);) out += line.empty() ? "#\n" : "# " + line + "\n";
}

/// The first of `names` the table has, or throws naming them all.
std::size_t column_of(const CsvTable& t, std::initializer_list<std::string_view> names) {
  for (const std::string_view n : names)
    if (const auto c = t.find_column(n)) return *c;
  std::vector<std::string> quoted;
  for (const std::string_view n : names) quoted.push_back(fmt::format("'{}'", n));
  t.fail(t.header(), fmt::format("no column {} (the header has: {}); a table written by "
                                 "`pendular analyze DIR` has them",
                                 fmt::join(quoted, " or "), t.header_names()));
}

}  // namespace

std::string analysis_summary(const TrackAnalysis& a) {
  std::string s = fmt::format("pendular analyze — {}\n", a.source);
  s += fmt::format("  frames          {} at {:.4g} fps ({:.4g} ms apart), axis {} sphere 1 → 2{}\n",
                   a.frames, 1.0 / a.frame_interval, a.frame_interval * 1e3,
                   a.direction > 0 ? "+x:" : "-x:", a.direction > 0 ? "" : " (flipped)");
  s += fmt::format("  noise           {:.3f} mm (pooled residual of the four line fits)\n",
                   a.noise * 1e3);
  s += a.collision_given
           ? fmt::format("  collision       t = {:.2f} ms (given)\n", a.collision_time * 1e3)
           : fmt::format(
                 "  collision       t = {:.2f} ms (peak relative acceleration; F = {:.3g})\n",
                 a.collision_time * 1e3, a.detection_f);
  s += fmt::format("  pre window   {}{}\n", window(a.pre1), a.pre_window_given ? ", given" : "");
  s += fmt::format("  post window  {}{}\n", window(a.post1), a.post_window_given ? ", given" : "");
  s += fmt::format("  v1i             {}\n", velocity(a.v1_initial));
  s += fmt::format("  v2i             {}\n", velocity(a.v2_initial));
  s += fmt::format("  v1f             {}\n", velocity(a.v1_final));
  s += fmt::format("  v2f             {}\n", velocity(a.v2_final));
  s += fmt::format("  e               {:.4f} ± {:.4f}   (v2f - v1f)/(v1i - v2i)\n",
                   a.restitution.value, a.restitution.error);
  if (a.stokes) {
    s += fmt::format("  St              {:.4g} ± {:.2g}\n", a.stokes->value, a.stokes->error);
  } else {
    s += "  St              (needs liquid.viscosity > 0 in the config)\n";
  }
  const double z = a.separation_speed.error > 0.0
                       ? a.separation_speed.value / a.separation_speed.error
                       : std::numeric_limits<double>::infinity();
  s += fmt::format(
      "  outcome         {} (v2f - v1f = {:.4f} ± {:.4f} m/s, {:.1f} standard errors)\n",
      to_string(a.outcome), a.separation_speed.value, a.separation_speed.error, z);
  for (const std::string& w : a.warnings) s += fmt::format("  warning: {}\n", w);
  return s;
}

nlohmann::json analysis_json(const TrackAnalysis& a) {
  nlohmann::json j;
  j["pendular_version"] = std::string{version};
  j["file"] = a.source;
  j["frames"] = a.frames;
  j["frame_interval"] = a.frame_interval;
  j["direction"] = a.direction;
  j["noise"] = a.noise;
  j["collision_time"] = a.collision_time;
  j["collision_given"] = a.collision_given;
  j["detection_f"] =
      std::isfinite(a.detection_f) ? nlohmann::json(a.detection_f) : nlohmann::json(nullptr);
  const auto win = [](const LineFit& f) {
    return nlohmann::json{{"t_begin", f.t_begin}, {"t_end", f.t_end}, {"frames", f.count}};
  };
  j["pre_window"] = win(a.pre1);
  j["post_window"] = win(a.post1);
  j["pre_window"]["given"] = a.pre_window_given;
  j["post_window"]["given"] = a.post_window_given;
  const auto put = [&](const char* name, const Estimate& e) {
    j[name] = e.value;
    j[std::string{name} + "_error"] = e.error;
  };
  put("v1_initial", a.v1_initial);
  put("v2_initial", a.v2_initial);
  put("v1_final", a.v1_final);
  put("v2_final", a.v2_final);
  put("restitution", a.restitution);
  if (a.stokes) {
    put("stokes", *a.stokes);
  } else {
    j["stokes"] = nullptr;
    j["stokes_error"] = nullptr;
  }
  j["outcome"] = std::string{to_string(a.outcome)};
  j["warnings"] = a.warnings;
  return j;
}

std::string measurements_csv(const std::vector<TrackAnalysis>& analyses, const std::string& command,
                             const std::string& provenance) {
  std::string out = fmt::format(
      "# pendular {} analyze: one row per track file (SI units; *_error = standard "
      "error; nan = not available)\n",
      version);
  out += fmt::format("# command: {}\n", command);
  comment_block(out, provenance);
  out += measurements_csv_header;
  out += '\n';
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const TrackAnalysis& a : analyses) {
    out += fmt::format(
        "{},{:.6g},{:.3g},{:.6g},{:.3g},{},{:.6g},{:.3g},{:.6g},{:.3g},{:.6g},{:.3g},{:.6g},{:.3g},"
        "{:.6g},{:.3g}\n",
        csv_field(a.source), a.stokes ? a.stokes->value : nan, a.stokes ? a.stokes->error : nan,
        a.restitution.value, a.restitution.error, to_string(a.outcome), a.v1_initial.value,
        a.v1_initial.error, a.v2_initial.value, a.v2_initial.error, a.v1_final.value,
        a.v1_final.error, a.v2_final.value, a.v2_final.error, a.collision_time, a.noise);
  }
  return out;
}

std::vector<Measurement> read_measurements(const std::filesystem::path& file) {
  const CsvTable t = CsvTable::read(file);
  const std::size_t cs = column_of(t, {"stokes", "St"});
  const std::size_t ce = column_of(t, {"restitution", "e"});
  const std::size_t cr = column_of(t, {"restitution_error", "sigma_e", "e_error"});
  const auto label_column = t.find_column("file");
  std::optional<std::size_t> cse = t.find_column("stokes_error");
  if (!cse) cse = t.find_column("sigma_St");
  std::vector<Measurement> out;
  for (const CsvRow& row : t.rows()) {
    Measurement m;
    const std::string& st_text = row.cells[cs].text;
    if (st_text == "nan") {
      t.fail(row, cs,
             "column 'stokes': no Stokes number (the analysis had no liquid.viscosity; rerun "
             "`pendular analyze` with --config)");
    }
    m.stokes = t.number(row, cs);
    m.restitution = t.number(row, ce);
    m.restitution_error = t.number(row, cr);
    if (!(m.stokes > 0.0))
      t.fail(row, cs, fmt::format("the Stokes number {} is not positive", row.cells[cs].text));
    if (!(m.restitution_error > 0.0)) {
      t.fail(row, cr,
             fmt::format("the standard error {} of e is not positive", row.cells[cr].text));
    }
    if (cse && row.cells[*cse].text != "nan" && !row.cells[*cse].text.empty()) {
      m.stokes_error = t.number(row, *cse);
      if (!(m.stokes_error >= 0.0)) {
        t.fail(row, *cse,
               fmt::format("the standard error {} of St is negative", row.cells[*cse].text));
      }
    }
    m.label = label_column
                  ? fmt::format("{} ({}:{})", row.cells[*label_column].text, t.name(), row.line)
                  : fmt::format("{}:{}", t.name(), row.line);
    out.push_back(std::move(m));
  }
  if (out.empty()) {
    throw InputError(fmt::format("{}: error: no measured points after the header (line {})",
                                 t.name(), t.header().line));
  }
  return out;
}

}  // namespace pendular
