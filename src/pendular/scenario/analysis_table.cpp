#include "pendular/scenario/analysis_table.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "pendular/core/error.hpp"
#include "pendular/core/input_file.hpp"

namespace pendular {

namespace {

std::string header_of(const std::vector<std::string>& columns) {
  return fmt::format("time,{}", fmt::join(columns, ","));
}

}  // namespace

std::string analysis_csv(const AnalysisTable& table) {
  std::string out = header_of(table.columns) + "\n";
  for (std::size_t k = 0; k < table.time.size(); ++k) {
    out += fmt::format("{:.9g}", table.time[k]);
    for (const double v : table.rows[k]) out += fmt::format(",{:.12g}", v);
    out += '\n';
  }
  return out;
}

void append_sample(AnalysisTable& table, double time, std::vector<double> row) {
  // Stored rounded as written, so that a restart (which reads the file back) continues from
  // exactly the values an uninterrupted run holds.
  time = std::stod(fmt::format("{:.9g}", time));
  for (double& v : row) v = std::stod(fmt::format("{:.12g}", v));
  table.time.push_back(time);
  table.rows.push_back(std::move(row));
}

AnalysisTable read_analysis_rows(const std::filesystem::path& file,
                                 const std::vector<std::string>& columns, double t) {
  AnalysisTable table;
  table.columns = columns;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec) && !ec) return table;
  // Only a regular file is read (a FIFO in its place would block the restart).
  std::istringstream in(read_input_file(file, "the analysis table", half_physical_memory()));
  std::string line;
  std::getline(in, line);
  if (line != header_of(columns)) {
    throw InputError(fmt::format(
        "{}: error: --restart: the analysis table's header '{}' does not match this scenario's "
        "'{}'",
        file.string(), line, header_of(columns)));
  }
  const double limit = std::stod(fmt::format("{:.9g}", t));
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream cells(line);
    std::string cell;
    std::getline(cells, cell, ',');
    const double time = std::stod(cell);
    if (time > limit) break;
    std::vector<double> row;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    if (row.size() != columns.size()) {
      throw InputError(fmt::format("{}: error: --restart: a row has {} values, expected {}",
                                   file.string(), row.size(), columns.size()));
    }
    table.time.push_back(time);
    table.rows.push_back(std::move(row));
  }
  return table;
}

nlohmann::json results_json(const std::vector<AnalysisResult>& results) {
  nlohmann::json j = nlohmann::json::array();
  for (const AnalysisResult& r : results) {
    nlohmann::json e{{"name", r.name}};
    if (r.text.empty()) {
      e["value"] = std::isfinite(r.value) ? nlohmann::json(r.value) : nlohmann::json(nullptr);
      e["unit"] = r.unit;
    } else {
      e["text"] = r.text;
    }
    j.push_back(e);
  }
  return j;
}

std::vector<AnalysisResult> results_from_json(const nlohmann::json& j) {
  std::vector<AnalysisResult> out;
  for (const auto& e : j) {
    AnalysisResult r;
    r.name = e.at("name").get<std::string>();
    if (e.contains("text")) {
      r.text = e["text"].get<std::string>();
    } else {
      if (!e.at("value").is_null()) r.value = e["value"].get<double>();
      r.unit = e.value("unit", "");
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace pendular
