#include "pendular/reports/track_reader.hpp"

#include <fmt/format.h>

#include <cctype>

#include "pendular/core/error.hpp"
#include "pendular/io/csv_table.hpp"

namespace pendular {

namespace {

std::string lower(std::string_view s) {
  std::string out{s};
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

/// The canonical name of a time unit, or "" if unknown.
std::string time_unit_of(std::string_view u) {
  const std::string l = lower(u);
  if (l == "s" || l == "sec" || l == "second" || l == "seconds") return "s";
  if (l == "ms" || l == "msec" || l == "millisecond" || l == "milliseconds") return "ms";
  if (l == "frame" || l == "frames" || l == "#") return "frame";
  return {};
}

std::string length_unit_of(std::string_view u) {
  const std::string l = lower(u);
  if (l == "m" || l == "metre" || l == "meter" || l == "metres" || l == "meters") return "m";
  if (l == "mm" || l == "millimetre" || l == "millimeter") return "mm";
  if (l == "px" || l == "pixel" || l == "pixels" || l == "pix") return "px";
  return {};
}

/// The unit of one column: the given one, checked against the header's, else the header's, else
/// the default.
std::string resolve_unit(const CsvTable& table, std::size_t column, const std::string& given,
                         std::string_view option, std::string (*canonical)(std::string_view),
                         std::string_view valid, std::string_view fallback) {
  const std::string& cell = table.header().cells[column].text;
  const std::string header_unit = split_column_name(cell).unit;
  std::string unit;
  if (!given.empty()) {
    unit = canonical(given);
    if (unit.empty()) {
      throw InputError(
          fmt::format("{} {}: error: unknown unit '{}'; valid: {}", option, given, given, valid));
    }
  }
  if (!header_unit.empty()) {
    const std::string from_header = canonical(header_unit);
    if (from_header.empty() && unit.empty()) {
      table.fail(table.header(), column,
                 fmt::format("column '{}': unknown unit '{}'; valid: {} (or give {})", cell,
                             header_unit, valid, option));
    }
    if (!from_header.empty() && !unit.empty() && from_header != unit) {
      table.fail(
          table.header(), column,
          fmt::format("column '{}' is in {} but {} says {}", cell, from_header, option, unit));
    }
    if (unit.empty()) unit = from_header;
  }
  return unit.empty() ? std::string{fallback} : unit;
}

Tracks tracks_from(const CsvTable& table, const TrackFormat& format) {
  const std::string& name = table.name();
  const std::string hint = "name the columns with --time-column, --x1-column and --x2-column";
  const std::size_t ct = table.column(format.time_column, hint);
  const std::size_t c1 = table.column(format.x1_column, hint);
  const std::size_t c2 = table.column(format.x2_column, hint);
  if (c1 == c2 || c1 == ct || c2 == ct) {
    table.fail(table.header(), c1 == c2 ? c2 : ct,
               fmt::format("the time and the two position columns must be three different "
                           "columns (time '{}', x1 '{}', x2 '{}')",
                           format.time_column, format.x1_column, format.x2_column));
  }
  Tracks tr;
  tr.source = name;
  tr.comments = table.comments();
  tr.time_unit =
      resolve_unit(table, ct, format.time_unit, "--time-unit", &time_unit_of, time_units, "s");
  const std::string u1 = resolve_unit(table, c1, format.length_unit, "--length-unit",
                                      &length_unit_of, length_units, "m");
  const std::string u2 = resolve_unit(table, c2, format.length_unit, "--length-unit",
                                      &length_unit_of, length_units, "m");
  if (u1 != u2) {
    table.fail(table.header(), c2,
               fmt::format("the position columns are in different units ({} and {})", u1, u2));
  }
  tr.length_unit = u1;
  double time_scale = 1.0;
  if (tr.time_unit == "ms") time_scale = 1e-3;
  if (tr.time_unit == "frame") {
    if (!(format.fps > 0.0)) {
      table.fail(table.header(), ct,
                 fmt::format("column '{}' holds frame numbers: give the frame rate with --fps",
                             table.header().cells[ct].text));
    }
    time_scale = 1.0 / format.fps;
  }
  double length_scale = 1.0;
  if (tr.length_unit == "mm") length_scale = 1e-3;
  if (tr.length_unit == "px") {
    if (!(format.px_per_mm > 0.0)) {
      table.fail(table.header(), c1,
                 fmt::format("the positions are in pixels: give the scale with --px-per-mm "
                             "(e.g. 10 for 0.1 mm per pixel)"));
    }
    length_scale = 1e-3 / format.px_per_mm;
  }

  const std::string& time_name = table.header().cells[ct].text;
  for (const CsvRow& row : table.rows()) {
    const double t = table.number(row, ct) * time_scale;
    const double x1 = table.number(row, c1) * length_scale;
    const double x2 = table.number(row, c2) * length_scale;
    if (!tr.t.empty() && !(t > tr.t.back())) {
      table.fail(row, ct,
                 fmt::format("column '{}': time {} does not increase (the previous frame, line "
                             "{}, is at {}); frames must be in time order, each once",
                             time_name, row.cells[ct].text, tr.line.back(),
                             table.rows()[tr.t.size() - 1].cells[ct].text));
    }
    tr.t.push_back(t);
    tr.x1.push_back(x1);
    tr.x2.push_back(x2);
    tr.line.push_back(row.line);
  }
  if (tr.t.empty()) {
    throw InputError(
        fmt::format("{}: error: no frames after the header (line {})", name, table.header().line));
  }
  return tr;
}

}  // namespace

Tracks read_tracks(const std::filesystem::path& file, const TrackFormat& format) {
  return tracks_from(CsvTable::read(file, format.delimiter), format);
}

Tracks parse_tracks(std::string_view text, const std::string& name, const TrackFormat& format) {
  return tracks_from(CsvTable::parse(text, name, format.delimiter), format);
}

}  // namespace pendular
