#include "pendular/io/csv_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "pendular/core/error.hpp"
#include "pendular/core/real_from_chars.hpp"

namespace pendular {

namespace {

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

std::string lower(std::string_view s) {
  std::string out{s};
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

/// Counts `c` in `line` outside double quotes.
std::size_t count_unquoted(std::string_view line, char c) {
  std::size_t n = 0;
  bool quoted = false;
  for (const char ch : line) {
    if (ch == '"') quoted = !quoted;
    if (!quoted && ch == c) ++n;
  }
  return n;
}

char pick_delimiter(std::string_view header) {
  char best = ',';
  std::size_t best_count = 0;
  for (const char c : {',', ';', '\t'}) {
    const std::size_t n = count_unquoted(header, c);
    if (n > best_count) {
      best = c;
      best_count = n;
    }
  }
  return best;
}

/// Splits one record into cells with their starting columns; quoted cells may hold the delimiter
/// and doubled quotes. Returns false if a quote is left open.
bool split(std::string_view line, char delimiter, std::vector<CsvCell>& cells) {
  cells.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (true) {
    // Leading blanks (but not a tab that is the delimiter).
    while (i < n && is_blank(line[i]) && line[i] != delimiter) ++i;
    CsvCell cell;
    cell.column = i + 1;
    if (i < n && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < n) {
        if (line[i] == '"') {
          if (i + 1 < n && line[i + 1] == '"') {
            cell.text += '"';
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        cell.text += line[i++];
      }
      if (!closed) return false;
      while (i < n && line[i] != delimiter) ++i;  // anything after the closing quote is dropped
    } else {
      const std::size_t start = i;
      while (i < n && line[i] != delimiter) ++i;
      std::size_t end = i;
      while (end > start && is_blank(line[end - 1])) --end;
      cell.text = std::string{line.substr(start, end - start)};
    }
    cells.push_back(std::move(cell));
    if (i >= n) break;
    ++i;  // the delimiter
  }
  return true;
}

std::string delimiter_name(char d) {
  return d == '\t' ? std::string{"tab"} : fmt::format("'{}'", d);
}

}  // namespace

ColumnName split_column_name(std::string_view cell) {
  std::string_view s = cell;
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  for (const auto& [open, close] : {std::pair{'[', ']'}, std::pair{'(', ')'}}) {
    if (s.empty() || s.back() != close) continue;
    const auto at = s.rfind(open);
    if (at == std::string_view::npos) continue;
    std::string_view name = s.substr(0, at);
    while (!name.empty() && is_blank(name.back())) name.remove_suffix(1);
    std::string_view unit = s.substr(at + 1, s.size() - at - 2);
    while (!unit.empty() && is_blank(unit.front())) unit.remove_prefix(1);
    while (!unit.empty() && is_blank(unit.back())) unit.remove_suffix(1);
    if (name.empty()) break;
    return {std::string{name}, std::string{unit}};
  }
  return {std::string{s}, {}};
}

CsvReader::CsvReader(const std::filesystem::path& file, char delimiter) {
  name_ = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(
        fmt::format("{}: error: cannot read the file: {}", name_,
                    std::filesystem::exists(file, ec) ? "not a regular file" : "no such file"));
  }
  auto in = std::make_unique<std::ifstream>(file, std::ios::binary);
  if (!*in) throw InputError(fmt::format("{}: error: cannot open the file", name_));
  in_ = std::move(in);
  read_header(delimiter);
}

CsvReader::CsvReader(std::string_view text, std::string name, char delimiter) {
  name_ = std::move(name);
  in_ = std::make_unique<std::istringstream>(std::string{text});
  read_header(delimiter);
}

bool CsvReader::next_content_line(std::string_view& line) {
  while (std::getline(*in_, line_)) {
    ++line_number_;
    line = line_;
    // A UTF-8 byte-order mark, as spreadsheet exports write it, is not part of the header.
    if (line_number_ == 1 && line.starts_with("\xEF\xBB\xBF")) line.remove_prefix(3);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::string_view trimmed = line;
    while (!trimmed.empty() && is_blank(trimmed.front())) trimmed.remove_prefix(1);
    if (trimmed.empty()) continue;
    if (trimmed.front() == '#') {
      std::string_view body = trimmed.substr(1);
      if (body.starts_with(' ')) body.remove_prefix(1);
      comments_.emplace_back(body);
      continue;
    }
    return true;
  }
  return false;
}

void CsvReader::read_header(char delimiter) {
  std::string_view line;
  if (!next_content_line(line)) {
    throw InputError(
        fmt::format("{}: error: the file is empty (expected a header line and data rows)", name_));
  }
  delimiter_ = delimiter != 0 ? delimiter : pick_delimiter(line);
  if (!split(line, delimiter_, cells_)) {
    throw InputError(
        fmt::format("{}:{}: error: the header has an unclosed quote", name_, line_number_));
  }
  header_ = {line_number_, cells_};
  std::unordered_map<std::string_view, std::size_t> first_at;  // linear in the columns
  first_at.reserve(cells_.size());
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    if (cells_[c].text.empty()) {
      throw InputError(fmt::format("{}:{}:{}: error: header cell {} is empty", name_, line_number_,
                                   cells_[c].column, c + 1));
    }
    if (const auto [at, fresh] = first_at.emplace(header_.cells[c].text, c); !fresh) {
      throw InputError(fmt::format("{}:{}:{}: error: column '{}' appears twice (also at column {})",
                                   name_, line_number_, cells_[c].column,
                                   printable(cells_[c].text, 40), cells_[at->second].column));
    }
  }
}

bool CsvReader::next(CsvRow& row) {
  std::string_view line;
  if (!next_content_line(line)) return false;
  if (!split(line, delimiter_, row.cells))
    throw InputError(fmt::format("{}:{}: error: unclosed quote", name_, line_number_));
  row.line = line_number_;
  if (row.cells.size() != header_.cells.size()) {
    throw InputError(fmt::format(
        "{}:{}: error: {} cells, but the header (line {}) has {} columns ({} separated)", name_,
        line_number_, row.cells.size(), header_.line, header_.cells.size(),
        delimiter_name(delimiter_)));
  }
  return true;
}

CsvTable CsvTable::from(CsvReader& reader) {
  CsvTable t;
  CsvRow row;
  while (reader.next(row)) t.rows_.push_back(row);
  static_cast<CsvColumns&>(t) = reader;
  return t;
}

CsvTable CsvTable::read(const std::filesystem::path& file, char delimiter) {
  CsvReader reader(file, delimiter);
  return from(reader);
}

CsvTable CsvTable::parse(std::string_view text, std::string name, char delimiter) {
  CsvReader reader(text, std::move(name), delimiter);
  return from(reader);
}

std::optional<std::size_t> CsvColumns::find_column(std::string_view wanted) const {
  const auto& cells = header_.cells;
  for (std::size_t c = 0; c < cells.size(); ++c)
    if (cells[c].text == wanted) return c;
  const std::string key = lower(split_column_name(wanted).name);
  for (std::size_t c = 0; c < cells.size(); ++c)
    if (lower(split_column_name(cells[c].text).name) == key) return c;
  return std::nullopt;
}

std::string CsvColumns::header_names() const {
  // A message echoes at most the first columns, each cut at 40 characters: a header of 10^5 columns
  // or one of a megabyte is not repeated whole.
  constexpr std::size_t shown = 20;
  std::vector<std::string> names;
  for (std::size_t c = 0; c < std::min(shown, header_.cells.size()); ++c)
    names.push_back(printable(header_.cells[c].text, 40));
  std::string out = fmt::format("{}", fmt::join(names, ", "));
  if (header_.cells.size() > shown)
    out += fmt::format(", ... ({} columns in all)", header_.cells.size());
  return out;
}

std::size_t CsvColumns::column(std::string_view wanted, std::string_view hint) const {
  if (const auto c = find_column(wanted)) return *c;
  fail(header_,
       fmt::format("no column '{}' (the header, {} separated, has: {}){}{}", wanted,
                   delimiter_name(delimiter_), header_names(), hint.empty() ? "" : "; ", hint));
}

double CsvColumns::number(const CsvRow& row, std::size_t c) const {
  const CsvCell& cell = row.cells.at(c);
  const std::string& s = cell.text;
  const std::string& col = header_.cells.at(c).text;
  if (s.empty()) fail(row, c, fmt::format("column '{}': the cell is empty", col));
  double v = 0.0;
  const char* begin = s.data();
  if (*begin == '+') ++begin;
  const auto [ptr, ec] = real_from_chars(begin, s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range)
    fail(row, c, fmt::format("column '{}': '{}' is out of the range of numbers", col, s));
  if (ec != std::errc{} || ptr != s.data() + s.size()) {
    std::string hint;
    if (s.find(',') != std::string::npos) hint = " (a decimal comma? write 0.5, not 0,5)";
    fail(row, c, fmt::format("column '{}': '{}' is not a number{}", col, s, hint));
  }
  if (!std::isfinite(v))
    fail(row, c, fmt::format("column '{}': '{}' is not a finite number", col, s));
  return v;
}

void CsvColumns::fail(const CsvRow& row, std::size_t c, std::string_view what) const {
  throw InputError(
      fmt::format("{}:{}:{}: error: {}", name_, row.line, row.cells.at(c).column, what));
}

void CsvColumns::fail(const CsvRow& row, std::string_view what) const {
  throw InputError(fmt::format("{}:{}: error: {}", name_, row.line, what));
}

}  // namespace pendular
