#include "tools/eyecatch/csv_table.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "core/error.h"

namespace eyecatch::tools {
namespace {

struct Cell {
  std::string text;
  int column = 1;  // 1-based character position in the line
};

std::vector<Cell> Split(const std::string& line) {
  std::vector<Cell> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string::npos ? line.size() : comma;
    std::string text = line.substr(start, end - start);
    // Trim blanks and one pair of double quotes.
    const std::size_t a = text.find_first_not_of(" \t"), b = text.find_last_not_of(" \t");
    text = a == std::string::npos ? std::string() : text.substr(a, b - a + 1);
    if (text.size() >= 2 && text.front() == '"' && text.back() == '"') text = text.substr(1, text.size() - 2);
    cells.push_back({text, static_cast<int>(start) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::string Where(const std::string& path, int line, int column) {
  return path + ":" + std::to_string(line) + ":" + std::to_string(column);
}

}  // namespace

CsvColumns ReadCsvColumns(const std::string& path, const std::vector<std::string>& names) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read the file");
  std::string line;
  int line_no = 0;
  // The header: the first line that is not blank.
  std::vector<Cell> header;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") != std::string::npos) {
      header = Split(line);
      break;
    }
  }
  if (header.empty()) throw InputError(path, "", "no header row: the file is empty");
  const int header_line = line_no;
  std::vector<std::size_t> index;
  for (const std::string& name : names) {
    std::size_t found = header.size();
    for (std::size_t c = 0; c < header.size(); ++c) {
      if (header[c].text == name) found = c;
    }
    if (found == header.size()) {
      std::string have;
      for (const Cell& c : header) have += (have.empty() ? "" : ", ") + c.text;
      throw InputError(Where(path, header_line, 1), name, "no such column (the header has: " + have + ")");
    }
    index.push_back(found);
  }

  CsvColumns out;
  out.names = names;
  out.values.resize(names.size());
  out.positions.resize(names.size());
  std::vector<double> row(names.size());
  std::vector<int> position(names.size());
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::vector<Cell> cells = Split(line);
    bool complete = true;
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (index[k] >= cells.size()) {
        throw InputError(Where(path, line_no, static_cast<int>(line.size()) + 1), names[k],
                         "the row has " + std::to_string(cells.size()) + " cells, the header " +
                             std::to_string(header.size()));
      }
      const Cell& cell = cells[index[k]];
      if (cell.text.empty()) {
        complete = false;
        continue;
      }
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(cell.text.c_str(), &end);
      if (end != cell.text.c_str() + cell.text.size() || errno == ERANGE || !std::isfinite(v)) {
        throw InputError(Where(path, line_no, cell.column), names[k], "'" + cell.text + "' is not a finite number");
      }
      row[k] = v;
      position[k] = cell.column;
    }
    if (!complete) continue;
    for (std::size_t k = 0; k < names.size(); ++k) {
      out.values[k].push_back(row[k]);
      out.positions[k].push_back(position[k]);
    }
    out.lines.push_back(line_no);
  }
  return out;
}

}  // namespace eyecatch::tools
