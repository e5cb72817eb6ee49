#pragma once
// Numeric columns of a CSV file with a header row, by name: the simulator's timeline.csv or any other
// table with a time column (motion capture exports, say). The syntax is RFC 4180's
// (core/csv_records.h: quoted cells, with commas, doubled quotes and line breaks inside);
// an empty cell is a missing value (the simulator writes one for NaN), and rows missing any requested
// column are skipped. Anything else that is not a number is bad input; numbers are read whatever the
// locale (core/parse_number.h).

#include <string>
#include <vector>

namespace eyecatch::tools {

struct CsvColumns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;  // values[c][row], rows with every requested cell present
  std::vector<int> lines;                   // the file line where each kept row starts (1-based)
  std::vector<std::vector<int>> positions;  // positions[c][row]: the cell's 1-based character column
};

// Throws InputError naming "path:line:column" (column: the 1-based character position of the cell)
// and the column's name: an unreadable file, no header, a requested column missing from the header,
// a cell that is not a number, a row with fewer cells than the header.
CsvColumns ReadCsvColumns(const std::string& path, const std::vector<std::string>& names);

}  // namespace eyecatch::tools
