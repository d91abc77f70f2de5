// CsvReader reads a table row by row (a sphere file of a million particles is not held as text
// cells): the same rows, lines, columns and comments as the whole-table CsvTable, and the same
// messages pointing into the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "pendular/core/error.hpp"
#include "pendular/io/csv_table.hpp"

namespace pendular {
namespace {

constexpr std::string_view text =
    "\xEF\xBB\xBF# a comment before the header\r\n"
    "x;y [m]; \"na;me\"\r\n"
    "\r\n"
    "1;2;\"a\"\"b\"\n"
    "# between rows\n"
    "  3 ; 4.5 ;c\n";

TEST(CsvReader, ReadsTheRowsTheWholeTableReads) {
  const CsvTable table = CsvTable::parse(text, "t.csv");
  CsvReader reader(text, "t.csv");
  EXPECT_EQ(reader.delimiter(), ';');
  ASSERT_EQ(reader.header().cells.size(), 3u);
  EXPECT_EQ(reader.header().cells[2].text, "na;me");
  EXPECT_EQ(reader.column("y"), 1u);
  CsvRow row;
  std::size_t count = 0;
  while (reader.next(row)) {
    ASSERT_LT(count, table.rows().size());
    const CsvRow& expected = table.rows()[count++];
    EXPECT_EQ(row.line, expected.line);
    ASSERT_EQ(row.cells.size(), expected.cells.size());
    for (std::size_t c = 0; c < row.cells.size(); ++c) {
      EXPECT_EQ(row.cells[c].text, expected.cells[c].text);
      EXPECT_EQ(row.cells[c].column, expected.cells[c].column);
    }
  }
  EXPECT_EQ(count, 2u);
  EXPECT_EQ(table.rows()[0].line, 4u);
  EXPECT_EQ(table.rows()[1].cells[0].text, "3");
  EXPECT_EQ(table.rows()[1].cells[0].column, 3u);
  EXPECT_EQ(table.rows()[0].cells[2].text, "a\"b");
  EXPECT_EQ(reader.comments(), table.comments());
  ASSERT_EQ(reader.comments().size(), 2u);
  EXPECT_EQ(reader.comments()[1], "between rows");
}

TEST(CsvReader, ARowWithTooFewCellsNamesItsLine) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "pendular_csv_reader_short_row.csv";
  std::ofstream(file) << "x,y\n1,2\n3\n";
  CsvReader reader(file);
  CsvRow row;
  ASSERT_TRUE(reader.next(row));
  try {
    (void)reader.next(row);
    FAIL() << "a short row must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string{e.what()}.find(file.string() + ":3: error: 1 cells, but the header"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(file);
}

TEST(CsvReader, AFileWithoutHeaderIsRefused) {
  EXPECT_THROW(CsvReader("# only a comment\n\n", "empty.csv"), InputError);
  EXPECT_THROW(CsvReader(std::filesystem::path{"/nonexistent/spheres.csv"}), InputError);
}

}  // namespace
}  // namespace pendular
