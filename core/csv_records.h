#pragma once
// CSV syntax (RFC 4180): records of cells, separated by commas and ended by CRLF or LF. A cell may be
// quoted: "a, b" holds a comma, "say ""hi""" a doubled quote, and a quoted cell may span lines. For
// the tables people export, blanks around an unquoted cell are trimmed and blanks around a quoted one
// ignored; blank lines are skipped. Where each cell starts is kept, for messages naming line:column.
// Written here rather than taken from a library: Debian's CSV parsers (libcsv, fast-cpp-csv-parser)
// report neither where a cell starts nor where a bad quote is, and every bad-input message needs both.

#include <string>
#include <string_view>
#include <vector>

namespace eyecatch {

struct CsvCell {
  std::string text;  // without the quotes, a doubled quote made one
  int line = 1;      // 1-based file line and character column where the cell starts
  int column = 1;
  bool quoted = false;
};

struct CsvRecord {
  std::vector<CsvCell> cells;
  int end_line = 1;    // where the record ends (its line break, or the end of the text)
  int end_column = 1;
};

// Throws InputError naming "path:line:column" for a quote that is never closed and for a character
// other than a comma or a line break after a closing quote.
std::vector<CsvRecord> ParseCsv(std::string_view text, const std::string& path);

// "path:line:column", as InputError's messages name a cell.
std::string CsvWhere(const std::string& path, int line, int column);

}  // namespace eyecatch
