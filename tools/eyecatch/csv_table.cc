#include "tools/eyecatch/csv_table.h"

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/parse_number.h"
#include "core/csv_records.h"

namespace eyecatch::tools {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read the file");
  std::stringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "cannot read the file");
  return s.str();
}

// The header cell of each requested name (the last one when a name repeats).
std::vector<std::size_t> FindColumns(const CsvRecord& header, const std::vector<std::string>& names,
                                     const std::string& path) {
  std::vector<std::size_t> index;
  for (const std::string& name : names) {
    std::size_t found = header.cells.size();
    for (std::size_t c = 0; c < header.cells.size(); ++c) {
      if (header.cells[c].text == name) found = c;
    }
    if (found == header.cells.size()) {
      std::string have;
      for (const CsvCell& c : header.cells) have += (have.empty() ? "" : ", ") + c.text;
      throw InputError(CsvWhere(path, header.cells[0].line, 1), name, "no such column (the header has: " + have + ")");
    }
    index.push_back(found);
  }
  return index;
}

}  // namespace

CsvColumns ReadCsvColumns(const std::string& path, const std::vector<std::string>& names) {
  const std::vector<CsvRecord> records = ParseCsv(ReadAll(path), path);
  if (records.empty()) throw InputError(path, "", "no header row: the file is empty");
  const CsvRecord& header = records.front();
  const std::vector<std::size_t> index = FindColumns(header, names, path);

  CsvColumns out;
  out.names = names;
  out.values.resize(names.size());
  out.positions.resize(names.size());
  std::vector<double> row(names.size());
  std::vector<int> position(names.size());
  for (std::size_t r = 1; r < records.size(); ++r) {
    const CsvRecord& record = records[r];
    bool complete = true;
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (index[k] >= record.cells.size()) {
        throw InputError(CsvWhere(path, record.end_line, record.end_column), names[k],
                         "the row has " + std::to_string(record.cells.size()) + " cells, the header " +
                             std::to_string(header.cells.size()));
      }
      const CsvCell& cell = record.cells[index[k]];
      if (cell.text.empty()) {  // a missing value (the simulator writes NaN as an empty cell)
        complete = false;
        continue;
      }
      const std::optional<double> v = ParseDouble(cell.text);
      if (!v || !std::isfinite(*v)) {
        throw InputError(CsvWhere(path, cell.line, cell.column), names[k], "'" + cell.text + "' is not a finite number");
      }
      row[k] = *v;
      position[k] = cell.column;
    }
    if (!complete) continue;
    for (std::size_t k = 0; k < names.size(); ++k) {
      out.values[k].push_back(row[k]);
      out.positions[k].push_back(position[k]);
    }
    out.lines.push_back(record.cells.front().line);
  }
  return out;
}

}  // namespace eyecatch::tools
