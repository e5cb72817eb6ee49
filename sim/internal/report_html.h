#pragma once
// The pieces the report pages (sim/report_page.h) share: HTML escaping, relative links, the page's
// frame with its self-test, and the plain tables eyecatch writes.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace eyecatch::sim::internal {

// & < > " ' as character references: safe in text and in quoted attributes.
std::string HtmlEscape(std::string_view text);

// A relative path as an href: its bytes outside A-Z a-z 0-9 - . _ ~ / percent-encoded (a name with
// spaces, quotes, '#', '?' or '%' still links to itself).
std::string Href(const std::filesystem::path& relative);

// `target` relative to the directory `from` (both existing or not), for links that survive a move of both.
std::filesystem::path RelativeTo(const std::filesystem::path& target, const std::filesystem::path& from);

// <!doctype html> through <body>, with the pages' style; and the self-test script through </html>.
std::string PageStart(const std::string& title);
std::string PageEnd();

// A table as eyecatch writes them (timeline.csv, summary.csv): a header row, then rows of as many
// comma-separated cells; no quoting (the writers put no comma in a cell).
struct PlainCsv {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  // The column's index; throws InputError naming the file and the column when the header lacks it.
  std::size_t Column(const std::string& name) const;
};
// Throws InputError naming path (and path:line for a row with the wrong number of cells).
PlainCsv ReadPlainCsv(const std::filesystem::path& path);

struct TrialPageArgs {
  std::filesystem::path trial_dir;  // holds trial.json, timeline.csv, ...
  std::filesystem::path page_dir;   // where the page goes: links are relative to it
  std::string batch_href;           // the batch page, for a link back; empty: none
  int max_eye_frames = 24;
};
// The trial page; throws InputError for a trial.json or timeline.csv that cannot be read or used.
std::string TrialPageHtml(const TrialPageArgs& args);

}  // namespace eyecatch::sim::internal
