#include "sim/report_page.h"

#include <cstdio>
#include <filesystem>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "sim/atomic_file.h"
#include "sim/internal/batch_layout.h"
#include "sim/internal/batch_report.h"
#include "sim/internal/report_html.h"
#include "sim/read_file.h"

namespace eyecatch::sim {

namespace fs = std::filesystem;

namespace internal {

std::string HtmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Href(const fs::path& relative) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (const unsigned char c : relative.lexically_normal().generic_string()) {
    const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
                       c == '.' || c == '_' || c == '~' || c == '/';
    if (plain) {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

fs::path RelativeTo(const fs::path& target, const fs::path& from) {
  const fs::path rel = fs::weakly_canonical(fs::absolute(target)).lexically_relative(fs::weakly_canonical(fs::absolute(from)));
  return rel.empty() ? fs::path(".") : rel;
}

std::string PageStart(const std::string& title) {
  return "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + HtmlEscape(title) +
         "</title>\n<style>\n"
         "body{font-family:sans-serif;margin:1.5em;max-width:1400px}\n"
         "table{border-collapse:collapse}td,th{padding:2px 8px;text-align:left;border-bottom:1px solid #ddd}\n"
         "td.num{text-align:right;font-variant-numeric:tabular-nums}\n"
         ".plots img{max-width:100%;border:1px solid #ccc}\n"
         ".strip{display:flex;flex-wrap:wrap;gap:6px}\n"
         ".eye{margin:0;font-size:12px;width:160px}\n"
         ".eye .frame{position:relative;width:160px}\n"
         ".eye img{display:block;width:160px;height:auto;image-rendering:pixelated}\n"
         ".eye svg{position:absolute;left:0;top:0;width:100%;height:100%}\n"
         ".used{stroke:#2d2;fill:none}.unused{stroke:#f90;fill:none}.unknown{stroke:#ccc;fill:none}.why{color:#b00}\n"
         ".caught{background:#efe}.missed{background:#fee}.touched_but_dropped{background:#ffe}\n"
         ".scroll{overflow-x:auto}\n"
         "</style>\n</head>\n<body>\n";
}

// The self-test (sim/report_page.h): only with ?selftest, and it only adds <pre id="selftest">.
std::string PageEnd() {
  return R"(<script>
(function () {
  if (!new URLSearchParams(location.search).has('selftest')) return;
  var result = {images: [], video: null}, reported = false;
  function report() {
    if (reported) return;
    reported = true;
    var pre = document.createElement('pre');
    pre.id = 'selftest';
    pre.textContent = JSON.stringify(result);
    document.body.appendChild(pre);
  }
  window.addEventListener('load', function () {
    for (var i = 0; i < document.images.length; ++i) {
      var img = document.images[i];
      result.images.push({src: img.getAttribute('src'), naturalWidth: img.naturalWidth});
    }
    var v = document.querySelector('video');
    if (!v) { report(); return; }
    result.video = {canPlayType: v.canPlayType('video/mp4; codecs="avc1.640028"')};
    function loaded() { result.video.videoWidth = v.videoWidth; report(); }
    function failed() { result.video.error = v.error ? v.error.code : -1; report(); }
    if (v.error) failed();
    else if (v.readyState >= 2) loaded();
    else { v.addEventListener('loadeddata', loaded); v.addEventListener('error', failed); }
  });
})();
</script>
</body>
</html>
)";
}

std::size_t PlainCsv::Column(const std::string& name) const {
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c] == name) return c;
  }
  throw InputError(path, name, "no column '" + name + "' in the header: not a table eyecatch writes");
}

namespace {

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1) {
    cells.push_back(line.substr(start, comma - start));
  }
  cells.push_back(line.substr(start));
  return cells;
}

}  // namespace

PlainCsv ReadPlainCsv(const fs::path& path) {
  PlainCsv t;
  t.path = path.string();
  const std::string text = ReadFileText(path);
  std::size_t start = 0;
  for (int line = 1; start < text.size(); ++line) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string row = text.substr(start, end - start);
    start = end + 1;
    if (!row.empty() && row.back() == '\r') row.pop_back();
    if (row.empty()) continue;
    std::vector<std::string> cells = SplitCells(row);
    if (t.header.empty()) {
      t.header = std::move(cells);
    } else if (cells.size() != t.header.size()) {
      throw InputError(t.path + ":" + std::to_string(line), "", std::to_string(cells.size()) + " cells where the header has " +
                                                                    std::to_string(t.header.size()));
    } else {
      t.rows.push_back(std::move(cells));
    }
  }
  if (t.header.empty()) throw InputError(t.path, "", "empty: no header row");
  return t;
}

}  // namespace internal

namespace {

using internal::HtmlEscape;
using internal::Href;
using nlohmann::ordered_json;

struct Page {
  fs::path path;
  std::string html;
};

bool IsTrialDir(const fs::path& dir) { return fs::is_regular_file(dir / "trial.json"); }
bool IsBatchDir(const fs::path& dir) { return fs::is_regular_file(dir / "summary.csv"); }

// The catch rate of summary.csv's `caught` column.
std::string CatchRate(const internal::PlainCsv& summary) {
  const std::size_t caught = summary.Column("caught");
  int k = 0;
  for (const auto& row : summary.rows) k += row[caught] == "1";
  const Proportion p = WilsonInterval(k, static_cast<int>(summary.rows.size()));
  char buf[160];
  std::snprintf(buf, sizeof buf, "<p><b>Catch rate: %d of %d trials (%.1f%%, 95%% Wilson interval %.1f%% to %.1f%%)</b></p>\n",
                p.k, p.n, 100 * p.p, 100 * p.lo, 100 * p.hi);
  return buf;
}

// summary.csv as a table; a trial's number links to its page when it has one.
std::string SummaryTable(const internal::PlainCsv& summary, const std::vector<std::string>& trial_hrefs) {
  const std::size_t outcome = summary.Column("outcome");
  std::string h = "<div class=\"scroll\"><table>\n<tr>";
  for (const auto& name : summary.header) h += "<th>" + HtmlEscape(name) + "</th>";
  h += "</tr>\n";
  for (std::size_t r = 0; r < summary.rows.size(); ++r) {
    const auto& row = summary.rows[r];
    h += "<tr class=\"" + HtmlEscape(row[outcome]) + "\">";
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string cell = HtmlEscape(row[c]);
      const bool link = c == 0 && !trial_hrefs[r].empty();
      h += "<td class=\"num\">" + (link ? "<a href=\"" + trial_hrefs[r] + "\">" + cell + "</a>" : cell) + "</td>";
    }
    h += "</tr>\n";
  }
  return h + "</table></div>\n";
}

// The trial directory of a summary row ("trial" holds its index).
fs::path TrialDirOf(const fs::path& dir, const internal::PlainCsv& summary, const std::vector<std::string>& row) {
  const std::string& index = row[summary.Column("trial")];
  try {
    return dir / "trials" / internal::TrialName(std::stoi(index));
  } catch (const std::exception&) {
    throw InputError(summary.path, "trial", "not a trial number: '" + index + "'");
  }
}

std::vector<Page> BatchPages(const fs::path& dir, const fs::path& page_path, const ReportOptions& o) {
  const internal::PlainCsv summary = internal::ReadPlainCsv(dir / "summary.csv");
  const fs::path page_dir = page_path.parent_path();
  std::vector<Page> pages;
  std::vector<std::string> hrefs;
  for (const auto& row : summary.rows) {
    const fs::path trial_dir = TrialDirOf(dir, summary, row);
    if (!IsTrialDir(trial_dir)) {
      hrefs.emplace_back();
      continue;
    }
    internal::TrialPageArgs args{trial_dir, trial_dir, Href(internal::RelativeTo(page_path, trial_dir)), o.max_eye_frames};
    pages.push_back({trial_dir / "report.html", internal::TrialPageHtml(args)});
    hrefs.push_back(Href(internal::RelativeTo(pages.back().path, page_dir)));
  }
  const ordered_json identity = fs::exists(dir / "batch.json") ? ReadJsonFile(dir / "batch.json") : ordered_json::object();
  const std::string name = identity.is_object() ? identity.value("scene", "") : "";
  std::string h = internal::PageStart("eyecatch batch: " + name) + "<h1>Batch: " + HtmlEscape(name) + "</h1>\n";
  h += CatchRate(summary) + "<h2>Trials</h2>\n" + SummaryTable(summary, hrefs);
  if (fs::exists(dir / "report.png")) {
    h += "<h2>Distributions</h2>\n<div class=\"plots\"><img src=\"" + Href(internal::RelativeTo(dir / "report.png", page_dir)) +
         "\" alt=\"report.png\"></div>\n";
  }
  if (fs::exists(dir / "report.md")) h += "<h2>report.md</h2>\n<pre>" + HtmlEscape(ReadFileText(dir / "report.md")) + "</pre>\n";
  pages.push_back({page_path, h + internal::PageEnd()});  // last: the batch page links the others
  return pages;
}

}  // namespace

ReportResult WriteReport(const std::string& dir_text, const ReportOptions& o) {
  const fs::path dir(dir_text);
  if (!fs::is_directory(dir)) throw InputError(dir_text, "", "no such directory");
  const bool trial = IsTrialDir(dir), batch = !trial && IsBatchDir(dir);
  if (!trial && !batch) {
    throw InputError(dir_text, "", "neither a trial directory (no trial.json) nor a batch directory (no summary.csv); "
                                   "for a sweep, give one of its settings/NNN");
  }
  const fs::path shown = o.out_file.empty() ? dir / "report.html" : fs::path(o.out_file);
  if (fs::is_directory(shown)) {
    throw InputError(o.out_file.empty() ? shown.string() : "argument --out", "", "'" + shown.string() + "' is a directory, not a file");
  }
  const fs::path page_path = fs::absolute(shown), page_dir = page_path.parent_path();
  std::vector<Page> pages;
  if (trial) {
    pages.push_back({page_path, internal::TrialPageHtml({dir, page_dir, "", o.max_eye_frames})});
  } else {
    pages = BatchPages(dir, page_path, o);
  }
  EnsureDirectory(page_dir.string());
  for (const Page& p : pages) WriteFileAtomic(p.path.string(), p.html);
  ReportResult r;
  r.page = shown.string();
  r.batch = batch;
  r.trial_pages = trial ? 1 : static_cast<int>(pages.size()) - 1;
  return r;
}

}  // namespace eyecatch::sim
