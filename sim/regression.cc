#include "sim/regression.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>

#include <nlohmann/json.hpp>

#include "core/csv_records.h"
#include "core/error.h"
#include "core/eye_coordinates.h"
#include "core/foveated_camera.h"
#include "core/parse_number.h"
#include "core/pinhole_camera.h"
#include "core/rotation.h"
#include "core/units.h"
#include "motor/body_ik.h"
#include "perception/ball_detector.h"
#include "render/eye_camera.h"
#include "render/eye_renderer.h"
#include "render/image_io.h"
#include "scenes/humanoid.h"
#include "sim/atomic_file.h"
#include "sim/read_file.h"
#include "sim/stage_options.h"
#include "sim/trial_runner.h"
#include "sim/trial_writer.h"

namespace eyecatch::sim {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

// One reference frame: a camera, an eye pose at shutter open and close, a ball at open and close, and
// the body's posture.
struct ReferenceFrame {
  std::string name;
  std::string description;
  std::unique_ptr<CameraModel> camera;
  render::Exposure exposure;
  double exposure_s = 0.0;  // the shutter time those poses span (0: a still frame)
};

Eigen::Isometry3d EyeLooking(const Eigen::Vector3d& p_WE, const Eigen::Vector3d& target) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p_WE;
  const Eigen::Vector2d d = AzElFromDirection(target - p_WE);
  X.linear() = RotationFromAzEl(d.x(), d.y());
  return X;
}

std::vector<ReferenceFrame> ReferenceFrames(const scenes::Scene& scene, const scenes::Humanoid& body) {
  const scenes::HumanoidPose rest = body.ForwardKinematics(body.rest());
  const Eigen::Vector3d eye = rest.X_WL[scenes::kHead] * body.X_HE0().translation();
  const double e2 = DegToRad(scene.eye.e2_deg);
  auto foveated = [&] { return std::make_unique<FoveatedCamera>(FoveatedCamera::FromFieldOfView(128, 128, DegToRad(90), e2)); };
  auto pinhole = [&] { return std::make_unique<PinholeCamera>(PinholeCamera::FromFieldOfView(160, 120, DegToRad(60))); };
  const Eigen::Vector3d ball = eye + 3.0 * DirectionFromAzEl(0.05, 0.1);
  auto still = [&](const Eigen::Isometry3d& X_WE, const Eigen::Vector3d& p_ball, const scenes::HumanoidPose& pose) {
    return render::Exposure::Still(X_WE, {p_ball, true, pose.X_WL});
  };
  auto off_axis = [&](double ecc_deg) {  // the gaze turned away from the ball by ecc_deg
    const Eigen::Vector2d d = AzElFromDirection(ball - eye);
    return EyeLooking(eye, eye + DirectionFromAzEl(d.x() - DegToRad(ecc_deg), d.y()));
  };
  std::vector<ReferenceFrame> f;
  f.push_back({"foveated_fovea", "foveated, ball at the fovea, 3 m", foveated(), still(EyeLooking(eye, ball), ball, rest)});
  f.push_back({"foveated_ecc10", "foveated, ball 10 degrees out", foveated(), still(off_axis(10), ball, rest)});
  f.push_back({"foveated_ecc30", "foveated, ball 30 degrees out", foveated(), still(off_axis(30), ball, rest)});
  f.push_back({"pinhole_centre", "pinhole, ball near the centre", pinhole(), still(off_axis(3), ball, rest)});
  {
    // A saccade during a 10 ms exposure: the eye turns 8 degrees while the shutter is open.
    render::Exposure e = still(off_axis(4), ball, rest);
    e.X_WC_close = off_axis(-4);
    f.push_back({"foveated_saccade_blur", "foveated, 8 degree eye rotation during the exposure", foveated(), e, 0.01});
  }
  {
    // A fast ball: 6 m/s across 10 ms.
    render::Exposure e = still(EyeLooking(eye, ball), ball - Eigen::Vector3d(0, 0.03, 0), rest);
    e.close.p_WBall = ball + Eigen::Vector3d(0, 0.03, 0);
    f.push_back({"pinhole_ball_blur", "pinhole, ball moving 6 cm during the exposure", pinhole(), e, 0.01});
  }
  {
    // The right palm between the eye and the ball, a little to the side: the ball is partly hidden.
    const Eigen::Vector3d near_ball = eye + 1.2 * DirectionFromAzEl(-0.25, -0.35);
    const Eigen::Vector3d palm = eye + 0.5 * DirectionFromAzEl(-0.25 + 0.09, -0.35);
    const motor::IkResult ik =
        motor::SolvePalmIk(body, body.rest(), scenes::Side::kRight, motor::PalmTarget{palm, std::nullopt}, motor::IkOptions{});
    const scenes::HumanoidPose pose = body.ForwardKinematics(ik.q);
    f.push_back({"foveated_hand_occlusion", "foveated, the hand partly in front of the ball", foveated(),
                 still(EyeLooking(eye, near_ball), near_ball, pose)});
  }
  return f;
}

// What the detector is told about a reference frame (taken at t = 0): the eye's poses over its exposure.
perception::FrameInfo Info(const ReferenceFrame& f, std::uint64_t index) {
  if (f.exposure_s > 0) return {f.exposure.X_WC_close, 0.0, index, f.exposure_s, f.exposure.X_WC_open};
  return {f.exposure.X_WC_close, 0.0, index};
}

ordered_json DetectionJson(const perception::Detection& d) {
  ordered_json j;
  j["reason"] = perception::ReasonName(d.reason);
  j["area_px"] = d.area_px;
  j["centre_px"] = {d.centre_px.x(), d.centre_px.y()};
  if (d.measurement) {
    j["z"] = {d.measurement->z[0], d.measurement->z[1], d.measurement->z[2]};
  }
  return j;
}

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

// The compared subset of a full timeline CSV.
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

std::string CompareTimelines(const std::string& now, const std::string& ref, const RegressOptions& o) {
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
      const double tol = kColumns[k].kind == 'm' ? o.trial_m : o.trial_deg;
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
    if (why.empty()) why = CompareTimelines(subset, ReadFileText(ref_csv, kNoReference), run.o);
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
