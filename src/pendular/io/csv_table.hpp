#pragma once
// A delimited text table (CSV, or ';'/tab-separated as spreadsheet and PTV exports write them)
// read as text cells that remember where they stood, so that every error can point into the file:
// "FILE:ROW:COL: error: column 'x1': 'abc' is not a number" (ROW the line number, COL the
// character column of the cell, both from 1). Lines starting with '#' are comments; blank lines
// are skipped; the first other line is the header.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pendular {

/// A CSV field for writing, quoted (RFC 4180) when it holds a comma, quote or line break.
inline std::string csv_field(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string{s};
  std::string out = "\"";
  for (const char ch : s) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + '"';
}

struct CsvCell {
  std::string text;        ///< trimmed of surrounding blanks; quotes removed
  std::size_t column = 1;  ///< character column where the cell starts (1-based)
};

struct CsvRow {
  std::size_t line = 0;  ///< line number in the file (1-based)
  std::vector<CsvCell> cells;
};

/// A header name split into a name and the unit written after it: "t [ms]" -> ("t", "ms"),
/// "x1 (mm)" -> ("x1", "mm"), "x1" -> ("x1", "").
struct ColumnName {
  std::string name;
  std::string unit;
};
ColumnName split_column_name(std::string_view header_cell);

class CsvTable {
 public:
  /// Reads `file`; `delimiter` 0 picks the most frequent of ',', ';' and tab in the header.
  /// Throws InputError naming the file (and line) if it cannot be read, has no header, or a row
  /// has a different number of cells than the header.
  static CsvTable read(const std::filesystem::path& file, char delimiter = 0);
  /// The same from text in memory; `name` is what messages call the file.
  static CsvTable parse(std::string_view text, std::string name, char delimiter = 0);

  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] char delimiter() const noexcept { return delimiter_; }
  [[nodiscard]] const CsvRow& header() const noexcept { return header_; }
  [[nodiscard]] const std::vector<CsvRow>& rows() const noexcept { return rows_; }
  /// The comment lines, without the leading "#" and one blank.
  [[nodiscard]] const std::vector<std::string>& comments() const noexcept { return comments_; }

  /// The index of the column called `name`: an exact header match first, else a
  /// case-insensitive match of the name without its unit ("T [ms]" matches "t"); nullopt if none.
  [[nodiscard]] std::optional<std::size_t> find_column(std::string_view name) const;
  /// As find_column, but throws InputError "FILE:LINE: error: no column 'x2' (the header has:
  /// t, x1); <hint>" when absent.
  [[nodiscard]] std::size_t column(std::string_view name, std::string_view hint = {}) const;
  /// The header's names, comma-separated, for messages.
  [[nodiscard]] std::string header_names() const;

  /// The cell as a finite number; throws "FILE:ROW:COL: error: column 'C': 'abc' is not a
  /// number" (also for empty, nan and inf cells).
  [[nodiscard]] double number(const CsvRow& row, std::size_t column) const;

  /// Throws InputError "FILE:ROW:COL: error: <what>".
  [[noreturn]] void fail(const CsvRow& row, std::size_t column, std::string_view what) const;
  /// Throws InputError "FILE:ROW: error: <what>".
  [[noreturn]] void fail(const CsvRow& row, std::string_view what) const;

 private:
  std::string name_;
  char delimiter_ = ',';
  CsvRow header_;
  std::vector<CsvRow> rows_;
  std::vector<std::string> comments_;
};

}  // namespace pendular
