#include "sim/regression.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "perception/ball_detector.h"
#include "render/eye_camera.h"
#include "render/eye_renderer.h"
#include "render/image_io.h"
#include "scenes/humanoid.h"
#include "sim/atomic_file.h"
#include "sim/internal/regression_frames.h"
#include "sim/internal/timeline_compare.h"
#include "sim/read_file.h"
#include "sim/stage_options.h"
#include "sim/trial_runner.h"
#include "sim/trial_writer.h"

namespace eyecatch::sim {

namespace fs = std::filesystem;
using internal::CompareTimelines;
using internal::DetectionJson;
using internal::ReferenceFrame;
using internal::ReferenceFrames;
using internal::TimelineSubset;
using nlohmann::ordered_json;

namespace {

constexpr const char* kNoReference = "no reference here (run eyecatch regress --update to create it)";

enum class CheckStatus { kOk, kFailed };
const char* StatusText(CheckStatus s) { return s == CheckStatus::kOk ? "ok" : "FAILED"; }
const char* StatusClass(CheckStatus s) { return s == CheckStatus::kOk ? "ok" : "fail"; }

struct FrameReport {
  std::string name, description;
  CheckStatus status = CheckStatus::kOk;
  std::string detail;
};

void WriteHtml(const fs::path& dir, const std::vector<FrameReport>& frames, const std::vector<FrameReport>& trials) {
  std::string h =
      "<!doctype html><meta charset=utf-8><title>eyecatch regress</title><style>body{font-family:sans-serif}"
      "img{width:256px;image-rendering:pixelated;border:1px solid #888}td{padding:4px;vertical-align:top}"
      ".fail{color:#b00}.ok{color:#070}</style><h1>eyecatch regress</h1><h2>Frames</h2><table>"
      "<tr><th>frame</th><th>new</th><th>reference</th><th>difference (amplified)</th></tr>";
  for (const auto& f : frames) {
    h += "<tr><td><b>" + f.name + "</b><br>" + f.description + "<br><span class=" + StatusClass(f.status) + ">" +
         StatusText(f.status) + "</span><br>" + f.detail + "</td>";
    if (f.status != CheckStatus::kOk) {
      h += "<td><img src=\"new/" + f.name + ".png\"></td><td><img src=\"reference/" + f.name +
           ".png\"></td><td><img src=\"diff/" + f.name + ".png\"></td>";
    }
    h += "</tr>";
  }
  h += "</table><h2>Trials</h2><table><tr><th>trial</th><th>result</th></tr>";
  for (const auto& t : trials) {
    h += "<tr><td>" + t.name + "</td><td class=" + StatusClass(t.status) + ">" + StatusText(t.status) + " " + t.detail +
         "</td></tr>";
  }
  h += "</table>\n";
  WriteFileAtomic((dir / "index.html").string(), h);
}

}  // namespace

std::string CompareDetections(const ordered_json& now, const ordered_json& ref, const RegressOptions& o) {
  char buf[200];
  if (now["reason"] != ref["reason"]) return "detector outcome '" + now["reason"].get<std::string>() + "', was '" +
                                            ref["reason"].get<std::string>() + "'";
  const double du = now["centre_px"][0].get<double>() - ref["centre_px"][0].get<double>();
  const double dv = now["centre_px"][1].get<double>() - ref["centre_px"][1].get<double>();
  if (std::hypot(du, dv) > o.detection_px) {
    std::snprintf(buf, sizeof buf, "detected centre moved %.3f px", std::hypot(du, dv));
    return buf;
  }
  const double a = now["area_px"], b = ref["area_px"];
  if (std::abs(a - b) > o.detection_rel * std::max(1.0, b)) {
    std::snprintf(buf, sizeof buf, "blob area %.2f px, was %.2f", a, b);
    return buf;
  }
  if (now.contains("z") != ref.contains("z")) return "measurement appeared or vanished";
  if (now.contains("z")) {
    const double r = now["z"][2], r0 = ref["z"][2];
    if (std::abs(r - r0) > o.detection_rel * r0) {
      std::snprintf(buf, sizeof buf, "measured range %.4f m, was %.4f", r, r0);
      return buf;
    }
  }
  return "";
}

namespace {

// One run's state: where the references and the report are, the references' JSON, what this run
// measured, and what it found.
struct RegressRun {
  explicit RegressRun(const RegressOptions& options)
      : o(options), golden(options.golden_dir), report(options.report_dir) {}
  const RegressOptions& o;
  fs::path golden, report;
  ordered_json ref_json, out_json;
  RegressResult result;
  std::vector<FrameReport> frame_reports, trial_reports;
  bool report_ready = false;

  void EnsureReport() {
    if (report_ready || o.report_dir.empty()) return;
    for (const char* d : {"new", "reference", "diff"}) EnsureDirectory((report / d).string());
    report_ready = true;
  }
};

ordered_json ReadReferences(const RegressOptions& o, const fs::path& golden) {
  if (o.update) {
    EnsureDirectory((golden / "frames").string()), EnsureDirectory((golden / "trials").string());
    return {};
  }
  // No reference directory at all is the wrong place, not a missing reference: --update would only
  // make a new set that passes by construction.
  if (!fs::is_directory(golden)) {
    throw InputError(golden.string(), "",
                     "no reference directory: run in the source checkout, pass --golden DIR, or run the "
                     "installed program (it reads its installed references)");
  }
  return ReadJsonFile(golden / "regress.json", kNoReference);
}

// A frame against its reference image and detection; the report's three images when it fails (or
// always, write_report_always).
void CheckFrame(RegressRun& run, const ReferenceFrame& f, const ImageRgb8& rgb, const ordered_json& detection) {
  const RegressOptions& o = run.o;
  const fs::path ref_png = run.golden / "frames" / (f.name + ".png");
  FrameReport fr{f.name, f.description, CheckStatus::kOk, {}};
  if (o.update) {
    render::WritePng(ref_png.string(), rgb, {{"eyecatch:camera", f.camera->Describe().ToString()}});
    run.frame_reports.push_back(fr);
    return;
  }
  if (!fs::exists(ref_png)) throw InputError(ref_png.string(), "", "no reference image (run with --update)");
  const ImageRgb8 ref = render::ReadRgb8(ref_png.string(), nullptr);
  const render::CompareResult c = render::CompareImages(rgb, ref, o.image);
  char metrics[160];
  std::snprintf(metrics, sizeof metrics, "max %.3f, rms %.4f, %.2f%% pixels over %.3f", c.max_error, c.rms_error,
                c.failing_percent, o.image.fail);
  fr.detail = metrics;
  std::string why = c.ok ? "" : "image: " + c.why;
  if (why.empty() && run.ref_json["frames"].contains(f.name)) {
    const std::string d = CompareDetections(detection, run.ref_json["frames"][f.name]["detection"], o);
    if (!d.empty()) why = "detection: " + d;
  }
  if (!why.empty()) {
    fr.status = CheckStatus::kFailed;
    fr.detail = why + "<br>" + fr.detail;
    run.result.failures.push_back("frame " + f.name + ": " + why);
  }
  if (!why.empty() || o.write_report_always) {
    run.EnsureReport();
    if (run.report_ready && ref.width() == rgb.width() && ref.height() == rgb.height()) {
      render::WritePng((run.report / "new" / (f.name + ".png")).string(), rgb, {});
      render::WritePng((run.report / "reference" / (f.name + ".png")).string(), ref, {});
      render::WritePng((run.report / "diff" / (f.name + ".png")).string(), render::DifferenceImage(rgb, ref, 10.0), {});
    }
  }
  run.frame_reports.push_back(fr);
}

void CheckFrames(RegressRun& run, const scenes::Scene& base) {
  const scenes::Humanoid body(base.character);
  render::Renderer renderer(base, body);
  std::uint64_t index = 0;
  for (const ReferenceFrame& f : ReferenceFrames(base, body)) {
    render::FrameRequest request = render::EyeFrameRequest(base.eye, index++);
    request.samples_per_pixel = 4;
    const render::Frame frame = renderer.Render(*f.camera, f.exposure, request);
    const perception::BallDetector detector(*f.camera, DetectorOptionsFor(base));
    const ordered_json detection = DetectionJson(detector.Detect(frame.rgb.view(), Info(f, request.frame_index), std::nullopt));
    run.out_json["frames"][f.name] = {{"description", f.description}, {"detection", detection}};
    ++run.result.frames;
    CheckFrame(run, f, frame.rgb, detection);
  }
}

// Why a trial's summary differs from its reference's beyond the tolerances ("" when it does not).
std::string CompareSummaries(const ordered_json& summary, const ordered_json& ref, const RegressOptions& o) {
  if (ref["outcome"] != summary["outcome"] || ref["saccades"] != summary["saccades"]) {
    return "outcome " + summary["outcome"].get<std::string>() + " with " + std::to_string(summary["saccades"].get<int>()) +
           " saccades, was " + ref["outcome"].get<std::string>() + " with " + std::to_string(ref["saccades"].get<int>());
  }
  for (const char* k : {"catch_time_s", "decision_time_s"}) {
    if (ref[k].is_null() != summary[k].is_null() ||
        (!ref[k].is_null() && std::abs(ref[k].get<double>() - summary[k].get<double>()) > o.trial_s)) {
      return std::string(k) + " " + summary[k].dump() + ", was " + ref[k].dump();
    }
  }
  return "";
}

void CheckTrial(RegressRun& run, const std::string& name, const scenes::Scene& s) {
  const TrialResult r = RunTrial(s, RunOptions{});
  const std::string subset = TimelineSubset(TimelineCsv(r));
  const ordered_json summary = {{"outcome", ToString(r.outcome)}, {"saccades", r.saccades.size()},
                                {"catch_time_s", std::isfinite(r.catch_time_s) ? ordered_json(r.catch_time_s) : ordered_json()},
                                {"decision_time_s", std::isfinite(r.decision_time_s) ? ordered_json(r.decision_time_s) : ordered_json()}};
  run.out_json["trials"][name] = summary;
  ++run.result.trials;
  FrameReport tr{name, "", CheckStatus::kOk, {}};
  const fs::path ref_csv = run.golden / "trials" / (name + ".csv");
  if (run.o.update) {
    WriteFileAtomic(ref_csv.string(), subset);
  } else {
    std::string why = CompareSummaries(summary, run.ref_json["trials"][name], run.o);
    if (why.empty()) why = CompareTimelines(subset, ReadFileText(ref_csv, kNoReference), run.o.trial_m, run.o.trial_deg);
    if (!why.empty()) {
      tr.status = CheckStatus::kFailed;
      tr.detail = why;
      run.result.failures.push_back("trial " + name + ": " + why);
      run.EnsureReport();
      if (run.report_ready) WriteFileAtomic((run.report / ("trial_" + name + ".csv")).string(), subset);
    }
  }
  run.trial_reports.push_back(tr);
}

}  // namespace

RegressResult RunRegression(const scenes::Scene& base, const RegressOptions& o) {
  RegressRun run(o);
  run.ref_json = ReadReferences(o, run.golden);
  run.out_json["tolerances"] = {{"image_fail", o.image.fail},     {"image_fail_percent", o.image.fail_percent},
                                {"image_hard_fail", o.image.hard_fail}, {"detection_px", o.detection_px},
                                {"detection_rel", o.detection_rel}, {"trial_m", o.trial_m},
                                {"trial_deg", o.trial_deg},         {"trial_s", o.trial_s}};
  CheckFrames(run, base);
  const std::vector<std::pair<std::string, std::function<void(scenes::Scene&)>>> trials = {
      {"default", [](scenes::Scene&) {}},
      {"occluded", [](scenes::Scene& s) { s.perception.occlusions = {{0.3, 0.6}}; }},
      {"binocular", [](scenes::Scene& s) { s.eye.binocular = true; }}};
  for (const auto& [name, variant] : trials) {
    scenes::Scene s = base;
    variant(s);
    CheckTrial(run, name, s);
  }
  if (o.update) WriteFileAtomic((run.golden / "regress.json").string(), run.out_json.dump(2) + "\n");
  if (!o.update && (!run.result.ok() || o.write_report_always)) {
    run.EnsureReport();
    if (run.report_ready) WriteHtml(run.report, run.frame_reports, run.trial_reports);
  }
  return run.result;
}

}  // namespace eyecatch::sim
