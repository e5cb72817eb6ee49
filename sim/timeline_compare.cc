#include "sim/internal/timeline_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <vector>

#include "core/csv_records.h"
#include "core/parse_number.h"

namespace eyecatch::sim::internal {
namespace {

// The timeline columns regression compares, with their tolerance kinds.
struct Column {
  const char* name;
  char kind;  // 'x' exact, 'm' metres, 'd' degrees
};
constexpr Column kColumns[] = {{"t_s", 'x'},        {"phase", 'x'},       {"hand_phase", 'x'},  {"meas", 'x'},
                               {"est_x", 'm'},      {"est_y", 'm'},       {"est_z", 'm'},       {"gaze_az_deg", 'd'},
                               {"gaze_el_deg", 'd'}, {"hand_x", 'm'},     {"hand_y", 'm'},      {"hand_z", 'm'}};

// A timeline's cells as text (RFC 4180, core/csv_records.h), row by row.
std::vector<std::vector<std::string>> CsvRows(const std::string& text, const std::string& name) {
  std::vector<std::vector<std::string>> rows;
  for (const CsvRecord& r : ParseCsv(text, name)) {
    std::vector<std::string>& row = rows.emplace_back();
    for (const CsvCell& c : r.cells) row.push_back(c.text);
  }
  return rows;
}

}  // namespace

std::string TimelineSubset(const std::string& full) {
  const auto rows = CsvRows(full, "timeline.csv");
  std::vector<int> index;
  for (const auto& c : kColumns) {
    const auto it = std::find(rows[0].begin(), rows[0].end(), c.name);
    index.push_back(it == rows[0].end() ? -1 : static_cast<int>(it - rows[0].begin()));
  }
  std::string out;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t k = 0; k < index.size(); ++k) {
      if (k) out += ",";
      out += r == 0 ? kColumns[k].name : index[k] >= 0 && index[k] < static_cast<int>(rows[r].size()) ? rows[r][index[k]] : "";
    }
    out += "\n";
  }
  return out;
}

std::string CompareTimelines(const std::string& now, const std::string& ref, double metres_tol,
                             double degrees_tol) {
  const auto a = CsvRows(now, "timeline.csv"), b = CsvRows(ref, "the reference timeline");
  if (a.size() != b.size()) return "ticks: " + std::to_string(a.size() - 1) + ", was " + std::to_string(b.size() - 1);
  char buf[200];
  for (std::size_t r = 1; r < a.size(); ++r) {
    for (std::size_t k = 0; k < std::size(kColumns); ++k) {
      const std::string& x = k < a[r].size() ? a[r][k] : "";
      const std::string& y = k < b[r].size() ? b[r][k] : "";
      if (kColumns[k].kind == 'x' || x.empty() || y.empty()) {
        if (x != y) {
          std::snprintf(buf, sizeof buf, "t = %s s: %s is '%s', was '%s'", a[r][0].c_str(), kColumns[k].name, x.c_str(), y.c_str());
          return buf;
        }
        continue;
      }
      const double tol = kColumns[k].kind == 'm' ? metres_tol : degrees_tol;
      // A cell that is not a number is a difference too (NaN fails the comparison).
      if (!(std::abs(ParseDouble(x).value_or(NAN) - ParseDouble(y).value_or(NAN)) <= tol)) {
        std::snprintf(buf, sizeof buf, "t = %s s: %s is %s, was %s (tolerance %g)", a[r][0].c_str(), kColumns[k].name,
                      x.c_str(), y.c_str(), tol);
        return buf;
      }
    }
  }
  return "";
}

}  // namespace eyecatch::sim::internal
