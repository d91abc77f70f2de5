#include "pendular/experiments/sweep_output.hpp"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <limits>
#include <sstream>

#include "pendular/core/error.hpp"
#include "pendular/core/input_file.hpp"
#include "pendular/core/real_from_chars.hpp"
#include "pendular/io/csv_table.hpp"
#include "pendular/version.hpp"

namespace pendular {

namespace {

void comment_block(std::string& out, std::string_view text) {
  std::istringstream in{std::string{text}};
  for (std::string line; std::getline(in, line);) out += line.empty() ? "#\n" : "# " + line + "\n";
}

/// Splits one CSV record; quoted fields may hold commas and doubled quotes.
std::vector<std::string> split_record(std::string_view line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        fields.back() += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      fields.emplace_back();
    } else {
      fields.back() += ch;
    }
  }
  return fields;
}

}  // namespace

std::string sweep_csv(const std::vector<SweepPoint>& points, const std::vector<SweepCase>& cases,
                      const SweepRecord& record) {
  std::string out = fmt::format("# pendular {} sweep: one row per collision\n", version);
  out += fmt::format("# command: {}\n", record.command);
  out += fmt::format("# timing: {} runs in {:.3f} s wall-clock on {} threads\n", points.size(),
                     record.elapsed_seconds, record.threads);
  out +=
      "# units: viscosity Pa s, film_thickness m, speed m/s, rebound_time s since the films "
      "touched; nan = not applicable\n";
  for (const SweepCase& c : cases) {
    out += fmt::format("#\n# case '{}' ({})\n", c.name, c.config.source_name());
    comment_block(out, c.config.to_toml());
  }
  out += sweep_csv_header;
  out += '\n';
  for (const SweepPoint& p : points) {
    out += fmt::format("{},{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{},{:.10g},{}\n",
                       csv_field(p.case_name), csv_field(p.model), p.viscosity, p.film_thickness1,
                       p.film_thickness2, p.speed, p.stokes, p.restitution, to_string(p.outcome),
                       p.rebound_time, p.steps);
  }
  return out;
}

std::vector<SweepPoint> read_sweep_csv(const std::filesystem::path& file) {
  // A table of 10^6 points is about 150 MB.
  return parse_sweep_csv(read_input_file(file, "the sweep table", std::uintmax_t{1} << 30), file);
}

std::vector<SweepPoint> parse_sweep_csv(const std::string& text,
                                        const std::filesystem::path& file) {
  std::istringstream in(text);
  std::vector<SweepPoint> points;
  bool header = false;
  std::size_t line_no = 0;
  const auto fail = [&](std::string_view what) {
    throw InputError(fmt::format("{}:{}: error: {}", file.string(), line_no, what));
  };
  const auto real = [&](const std::string& s, std::string_view column) {
    if (s == "nan" || s == "-nan" || s.empty()) return std::numeric_limits<double>::quiet_NaN();
    double v = 0.0;
    const auto [ptr, ec] = real_from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc{} || ptr != s.data() + s.size())
      fail(fmt::format("column {}: '{}' is not a number", column, s));
    return v;
  };
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    if (!header) {
      if (line != sweep_csv_header) fail(fmt::format("expected the header '{}'", sweep_csv_header));
      header = true;
      continue;
    }
    const std::vector<std::string> f = split_record(line);
    if (f.size() != 11) fail(fmt::format("expected 11 fields, found {}", f.size()));
    SweepPoint p;
    p.case_name = f[0];
    p.model = f[1];
    p.viscosity = real(f[2], "viscosity");
    p.film_thickness1 = real(f[3], "film_thickness1");
    p.film_thickness2 = real(f[4], "film_thickness2");
    p.speed = real(f[5], "speed");
    p.stokes = real(f[6], "stokes");
    p.restitution = real(f[7], "restitution");
    if (f[8] == "rebound") {
      p.outcome = CollisionOutcome::rebound;
    } else if (f[8] == "agglomerate") {
      p.outcome = CollisionOutcome::agglomerate;
    } else if (f[8] == "undecided") {
      p.outcome = CollisionOutcome::undecided;
    } else {
      fail(fmt::format("unknown outcome '{}'", f[8]));
    }
    p.rebound_time = real(f[9], "rebound_time");
    std::uint64_t steps = 0;
    const auto [ptr, ec] = std::from_chars(f[10].data(), f[10].data() + f[10].size(), steps);
    if (ec != std::errc{} || ptr != f[10].data() + f[10].size())
      fail(fmt::format("column steps: '{}' is not a count", f[10]));
    p.steps = steps;
    points.push_back(std::move(p));
  }
  if (!header) {
    throw InputError(fmt::format("{}: error: no header '{}' found; not a pendular sweep table",
                                 file.string(), sweep_csv_header));
  }
  return points;
}

}  // namespace pendular
