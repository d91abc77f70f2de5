#pragma once
// A delimited text table (CSV, or ';'/tab-separated as spreadsheet and PTV exports write them)
// read as text cells that remember where they stood, so that every error can point into the file:
// "FILE:ROW:COL: error: column 'x1': 'abc' is not a number" (ROW the line number, COL the
// character column of the cell, both from 1). Lines starting with '#' are comments; blank lines
// are skipped; the first other line is the header.
#include <cstddef>
#include <filesystem>
#include <istream>
#include <memory>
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

/// A table's name, header and comments, and the messages that point into its file: shared by
/// the whole-table CsvTable and the row-by-row CsvReader.
class CsvColumns {
 public:
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] char delimiter() const noexcept { return delimiter_; }
  [[nodiscard]] const CsvRow& header() const noexcept { return header_; }
  /// The comment lines, without the leading "#" and one blank (CsvReader: those read so far).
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
  friend class CsvReader;  // which fills them
  friend class CsvTable;   // which copies them from its reader
  std::string name_;
  char delimiter_ = ',';
  CsvRow header_;
  std::vector<std::string> comments_;
};

/// Reads a table row by row, holding one row at a time: for files too large to keep as text
/// cells (a sphere file of a million particles would take ~400 B of cells per row, where its
/// numbers take 72 B).
class CsvReader : public CsvColumns {
 public:
  /// Opens `file` and reads through its header; `delimiter` 0 picks the most frequent of ',',
  /// ';' and tab in the header. Throws InputError naming the file (and line) if it cannot be
  /// read or has no header.
  explicit CsvReader(const std::filesystem::path& file, char delimiter = 0);
  /// The same from text in memory; `name` is what messages call the file.
  CsvReader(std::string_view text, std::string name, char delimiter = 0);

  /// Reads the next data row into `row` (reusing its cells); false after the last. Throws
  /// InputError if the row has a different number of cells than the header.
  bool next(CsvRow& row);

 private:
  void read_header(char delimiter);
  /// The next line that is neither blank nor a comment (comments are kept); false at the end.
  bool next_content_line(std::string_view& line);

  std::unique_ptr<std::istream> in_;
  std::string line_;  ///< the current line's storage
  std::size_t line_number_ = 0;
  std::vector<CsvCell> cells_;
};

class CsvTable : public CsvColumns {
 public:
  /// Reads `file` whole; see CsvReader for the delimiter and the errors (also: a row with a
  /// different number of cells than the header).
  static CsvTable read(const std::filesystem::path& file, char delimiter = 0);
  /// The same from text in memory; `name` is what messages call the file.
  static CsvTable parse(std::string_view text, std::string name, char delimiter = 0);

  [[nodiscard]] const std::vector<CsvRow>& rows() const noexcept { return rows_; }

 private:
  static CsvTable from(CsvReader& reader);

  std::vector<CsvRow> rows_;
};

}  // namespace pendular
