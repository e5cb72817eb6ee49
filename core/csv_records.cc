#include "core/csv_records.h"

#include "core/error.h"

namespace eyecatch {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

// A cursor over the text that knows the line and column of the next character.
class Cursor {
 public:
  explicit Cursor(std::string_view text) : text_(text) {}
  bool AtEnd() const { return i_ >= text_.size(); }
  char Peek(std::size_t ahead = 0) const { return i_ + ahead < text_.size() ? text_[i_ + ahead] : '\0'; }
  // A record ends at LF or CRLF (a lone CR is an ordinary character).
  bool AtLineBreak() const { return Peek() == '\n' || (Peek() == '\r' && Peek(1) == '\n'); }
  char Take() {
    const char c = text_[i_++];
    if (c == '\n') {
      ++line_;
      column_ = 1;
    } else {
      ++column_;
    }
    return c;
  }
  void SkipBlanks() {
    while (!AtEnd() && IsBlank(Peek())) Take();
  }
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  std::string_view text_;
  std::size_t i_ = 0;
  int line_ = 1, column_ = 1;
};

// A quoted cell from its opening quote to its closing one; a doubled quote inside is one quote.
void ReadQuoted(Cursor& in, CsvCell& cell, const std::string& path) {
  in.Take();  // the opening quote
  while (true) {
    if (in.AtEnd()) {
      throw InputError(CsvWhere(path, cell.line, cell.column), "", "a quoted cell is never closed (no matching '\"')");
    }
    const char c = in.Take();
    if (c != '"') {
      cell.text += c;
    } else if (in.Peek() == '"') {
      cell.text += in.Take();
    } else {
      break;
    }
  }
  in.SkipBlanks();
  if (!in.AtEnd() && in.Peek() != ',' && !in.AtLineBreak()) {
    throw InputError(CsvWhere(path, in.line(), in.column()), "",
                     "expected a comma or the end of the line after the closing quote of the cell at " +
                         std::to_string(cell.line) + ":" + std::to_string(cell.column));
  }
}

void ReadUnquoted(Cursor& in, CsvCell& cell) {
  while (!in.AtEnd() && in.Peek() != ',' && !in.AtLineBreak()) cell.text += in.Take();
  while (!cell.text.empty() && IsBlank(cell.text.back())) cell.text.pop_back();
}

}  // namespace

std::string CsvWhere(const std::string& path, int line, int column) {
  return path + ":" + std::to_string(line) + ":" + std::to_string(column);
}

std::vector<CsvRecord> ParseCsv(std::string_view text, const std::string& path) {
  std::vector<CsvRecord> records;
  Cursor in(text);
  CsvRecord record;
  while (true) {
    CsvCell cell;
    cell.line = in.line();
    cell.column = in.column();
    in.SkipBlanks();
    if (in.Peek() == '"') {
      cell.quoted = true;
      cell.line = in.line();
      cell.column = in.column();
      ReadQuoted(in, cell, path);
    } else {
      ReadUnquoted(in, cell);
    }
    record.cells.push_back(std::move(cell));
    if (!in.AtEnd() && in.Peek() == ',') {
      in.Take();
      continue;
    }
    // The end of a record: keep it unless it is a blank line.
    record.end_line = in.line();
    record.end_column = in.column();
    const bool blank = record.cells.size() == 1 && !record.cells[0].quoted && record.cells[0].text.empty();
    if (!blank) records.push_back(std::move(record));
    record = CsvRecord();
    if (in.AtEnd()) break;
    if (in.Peek() == '\r') in.Take();
    in.Take();  // '\n'
  }
  return records;
}

}  // namespace eyecatch
