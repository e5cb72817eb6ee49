// The trial page of `eyecatch report` (sim/report_page.h).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/parse_number.h"
#include "core/units.h"
#include "sim/internal/report_html.h"
#include "sim/read_file.h"

namespace eyecatch::sim::internal {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

std::string Number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

// A trial.json value as text: numbers to 4 digits, null as n/a, arrays in brackets.
std::string ValueText(const ordered_json& v) {
  if (v.is_null()) return "n/a";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number()) return Number(v.get<double>());
  if (v.is_string()) return HtmlEscape(v.get<std::string>());
  if (!v.is_array()) return HtmlEscape(v.dump());
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + ValueText(v[i]);
  return out + "]";
}

std::string Row(const std::string& key, const std::string& value_html) {
  return "<tr><th>" + HtmlEscape(key) + "</th><td>" + value_html + "</td></tr>\n";
}

// The object's members as rows under `title` (nested objects are left out).
std::string ObjectTable(const ordered_json& j, const char* key, const char* title) {
  if (!j.contains(key) || !j[key].is_object()) return "";
  std::string h = std::string("<h2>") + title + "</h2>\n<table>\n";
  for (const auto& [k, v] : j[key].items()) {
    if (!v.is_object()) h += Row(k, ValueText(v));
  }
  return h + "</table>\n";
}

double NumberAt(const ordered_json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

std::string OutcomeTable(const ordered_json& j) {
  std::string h = "<h2>Outcome</h2>\n<table>\n";
  for (const char* key : {"outcome", "outcome_reason", "caught", "catch_time_s", "contact_time_s", "contact_distance_m",
                          "contact_attack_error_deg", "apex_time_s", "decision_time_s"}) {
    if (j.contains(key)) h += Row(key, ValueText(j[key]));
  }
  const double minus = NumberAt(j, "decision_time_s") - NumberAt(j, "apex_time_s");
  h += Row("decision - apex (s)", std::isfinite(minus) ? Number(minus) : "n/a");
  for (const char* key : {"decision_criterion_m", "grasp_closed_s", "closest_palm_ball_m"}) {
    if (j.contains(key)) h += Row(key, ValueText(j[key]));
  }
  for (const char* key : {"saccades", "head_submovements", "hand_submovements"}) {
    if (j.contains(key) && j[key].is_array()) h += Row(key, std::to_string(j[key].size()));
  }
  for (const char* key : {"frames", "sim_time_s", "wall_s", "embree_isa"}) {
    if (j.contains(key)) h += Row(key, ValueText(j[key]));
  }
  return h + "</table>\n";
}

// A tick of timeline.csv: its frame's blob, and the measurement that reached the estimator then.
struct Tick {
  double t_s = NAN, u = NAN, v = NAN, area_px = 0, meas_t_s = NAN;
  bool meas = false;
  std::string reason;
};

// What became of a frame's own measurement.
struct Fate {
  bool known = true;  // false: delivered in one tick with a later frame's, whose record the tick kept
  bool used = false;
  double delivered_s = NAN;  // the tick that delivered it, if one did
  std::string reason;        // why not used, or why perception inflated it
};

double Cell(const PlainCsv& t, std::size_t row, std::size_t col) {
  const std::string& text = t.rows[row][col];
  if (text.empty()) return NAN;
  const std::optional<double> x = ParseDouble(text);
  if (!x) throw InputError(t.path + ":" + std::to_string(row + 2), t.header[col], "not a number: '" + text + "'");
  return *x;
}

std::vector<Tick> ReadTicks(const fs::path& csv_path) {
  const PlainCsv t = ReadPlainCsv(csv_path);
  const std::size_t ct = t.Column("t_s"), cu = t.Column("blob_u"), cv = t.Column("blob_v"), ca = t.Column("blob_area_px"),
                    cmt = t.Column("meas_t_s"), cm = t.Column("meas"), cr = t.Column("meas_reason");
  std::vector<Tick> ticks(t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    ticks[r] = {Cell(t, r, ct), Cell(t, r, cu), Cell(t, r, cv), Cell(t, r, ca), Cell(t, r, cmt), t.rows[r][cm] == "1",
                t.rows[r][cr]};
  }
  return ticks;
}

// Frame i's measurement reached the estimator at the tick whose meas_t_s (mid-exposure) falls after the
// previous frame and by this one. With none, the frame's own row says why (perception's reason), unless
// it says latency: then either a later frame's measurement arrived in the same tick and took the
// record (measurements arrive in order), or the trial ended first.
Fate FateOf(const std::vector<Tick>& ticks, std::size_t i) {
  const double after = i > 0 ? ticks[i - 1].t_s : -INFINITY, by = ticks[i].t_s + 1e-7;
  bool later_arrived = false;
  for (std::size_t j = i; j < ticks.size(); ++j) {
    if (ticks[j].meas_t_s > after + 1e-7 && ticks[j].meas_t_s <= by) return {true, ticks[j].meas, ticks[j].t_s, ticks[j].reason};
    later_arrived = later_arrived || ticks[j].meas_t_s > by;
  }
  if (ticks[i].reason == "latency" && later_arrived) return {false, false, NAN, "arrived with a later frame's measurement: not recorded"};
  if (ticks[i].reason == "latency") return {true, false, NAN, "still on its way at the end"};
  return {true, false, NAN, ticks[i].reason};
}

// A PNG's width and height from its IHDR chunk; nothing for a file that is not a PNG.
std::optional<std::pair<int, int>> PngSize(const fs::path& path) {
  unsigned char b[24] = {};
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(b), sizeof b)) return std::nullopt;
  if (b[1] != 'P' || b[2] != 'N' || b[3] != 'G' || b[12] != 'I' || b[13] != 'H' || b[14] != 'D' || b[15] != 'R') return std::nullopt;
  auto be32 = [&](int i) { return (b[i] << 24) | (b[i + 1] << 16) | (b[i + 2] << 8) | b[i + 3]; };
  return std::make_pair(be32(16), be32(20));
}

std::string EyeFrameName(std::size_t frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "eye/%06zu.png", frame);
  return buf;
}

// The detection over the image: a ring at the blob (pixel centres at integer coordinates), coloured
// by what became of the frame's measurement.
std::string Marker(const Tick& d, const Fate& fate, int width, int height) {
  std::string h = "<svg viewBox=\"0 0 " + std::to_string(width) + " " + std::to_string(height) + "\" aria-hidden=\"true\">";
  if (std::isfinite(d.u) && std::isfinite(d.v)) {
    const double r = std::max(3.0, std::sqrt(std::max(d.area_px, 0.0) / kPi) + 2.0);
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "<circle class=\"%s\" cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" stroke-width=\"2\" vector-effect=\"non-scaling-stroke\"/>",
                  !fate.known ? "unknown" : fate.used ? "used" : "unused", d.u + 0.5, d.v + 0.5, r);
    h += buf;
  }
  return h + "</svg>";
}

std::string EyeFigure(const fs::path& image_href, std::size_t frame, const Tick& d, const Fate& fate,
                      std::pair<int, int> size) {
  std::string caption = "#" + std::to_string(frame) + " t " + Number(d.t_s) + " s<br>";
  const std::string why = fate.reason.empty() ? std::string() : " (" + HtmlEscape(fate.reason) + ")";
  if (fate.used) {
    caption += "used at " + Number(fate.delivered_s) + " s" + why;
  } else {
    caption += "<span class=\"why\">" + (fate.reason.empty() ? std::string("not used") : HtmlEscape(fate.reason)) + "</span>";
  }
  return "<figure class=\"eye\"><div class=\"frame\"><img src=\"" + Href(image_href) + "\" width=\"" +
         std::to_string(size.first) + "\" height=\"" + std::to_string(size.second) + "\" alt=\"eye frame " +
         std::to_string(frame) + "\">" + Marker(d, fate, size.first, size.second) + "</div><figcaption>" + caption +
         "</figcaption></figure>\n";
}

std::string EyeStrip(const TrialPageArgs& a, const fs::path& prefix) {
  const std::vector<Tick> ticks = ReadTicks(a.trial_dir / "timeline.csv");
  std::vector<std::size_t> frames;
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    if (fs::exists(a.trial_dir / EyeFrameName(i))) frames.push_back(i);
  }
  if (frames.empty()) return "<h2>Eye frames</h2>\n<p>No eye frames in this directory.</p>\n";
  const std::size_t n = static_cast<std::size_t>(std::max(1, a.max_eye_frames));
  const std::size_t step = (frames.size() + n - 1) / n;
  const std::string count = std::to_string(frames.size());
  std::string h = "<h2>Eye frames</h2>\n<p>" +
                  (step == 1 ? "All " + count : "One in every " + std::to_string(step) + " of the " + count) +
                  " frames, each with the blob perception found in it: a green ring where the estimator used this "
                  "frame's measurement (when it arrived, after the visual delay), an orange one where not, a grey one "
                  "where the timeline does not say, and why in the caption (timeline.csv's meas_reason).</p>\n"
                  "<div class=\"strip\">\n";
  for (std::size_t k = 0; k < frames.size(); k += step) {
    const std::string name = EyeFrameName(frames[k]);
    const auto size = PngSize(a.trial_dir / name);
    if (!size) throw InputError((a.trial_dir / name).string(), "", "not a PNG file");
    h += EyeFigure(prefix / name, frames[k], ticks[frames[k]], FateOf(ticks, frames[k]), *size);
  }
  return h + "</div>\n";
}

std::string Media(const TrialPageArgs& a, const fs::path& prefix) {
  std::string h = "<h2>Plots</h2>\n<div class=\"plots\">\n";
  bool any = false;
  for (const char* name : {"trial.png", "hand_decomposition.png"}) {
    if (!fs::exists(a.trial_dir / name)) continue;
    h += "<p><img src=\"" + Href(prefix / name) + "\" alt=\"" + name + "\"></p>\n";
    any = true;
  }
  if (!any) h += "<p>No plots in this directory (batch trials have none; a catch with output.plots=false neither).</p>\n";
  h += "</div>\n<h2>Third-person video</h2>\n";
  if (fs::exists(a.trial_dir / "view.mp4")) {
    h += "<video controls preload=\"auto\" src=\"" + Href(prefix / "view.mp4") + "\"></video>\n";
  } else {
    h += "<p>No view.mp4 in this directory (batch trials have none; a catch with output.video=false neither).</p>\n";
  }
  return h;
}

std::string FileLinks(const TrialPageArgs& a, const fs::path& prefix) {
  std::string h = "<h2>Files</h2>\n<ul>\n";
  for (const char* name : {"trial.json", "timeline.csv", "scene.yaml", "motion.bvh", "hand_decomposition.json",
                           "hand_decomposition.csv", "timing.json"}) {
    if (fs::exists(a.trial_dir / name)) h += "<li><a href=\"" + Href(prefix / name) + "\">" + name + "</a></li>\n";
  }
  return h + "</ul>\n";
}

}  // namespace

std::string TrialPageHtml(const TrialPageArgs& a) {
  const fs::path json_path = a.trial_dir / "trial.json";
  const ordered_json j = ReadJsonFile(json_path);
  if (!j.is_object() || !j.contains("outcome")) throw InputError(json_path.string(), "outcome", "missing: not a trial.json eyecatch writes");
  const fs::path prefix = RelativeTo(a.trial_dir, a.page_dir);
  const std::string scene = j.value("scene", "");
  const std::string seed = j.contains("seed") ? ValueText(j["seed"]) : "";
  std::string h = PageStart("eyecatch trial: " + scene + " " + seed);
  h += "<h1>Trial: " + HtmlEscape(scene) + (seed.empty() ? "" : ", seed " + seed) + "</h1>\n";
  if (!a.batch_href.empty()) h += "<p><a href=\"" + a.batch_href + "\">the batch</a></p>\n";
  h += OutcomeTable(j) + ObjectTable(j, "estimator", "Estimator (over the flight)") +
       ObjectTable(j, "observer", "Observer") + ObjectTable(j, "throw", "Throw");
  h += Media(a, prefix) + EyeStrip(a, prefix) + FileLinks(a, prefix);
  return h + PageEnd();
}

}  // namespace eyecatch::sim::internal
