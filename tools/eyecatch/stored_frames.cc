#include "tools/eyecatch/stored_frames.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>

#include "core/error.h"
#include "core/eye_coordinates.h"
#include "core/frame_metadata.h"
#include "core/median.h"
#include "core/rotation.h"
#include "core/units.h"
#include "perception/ball_detector.h"
#include "perception/stereo_depth.h"
#include "render/image_io.h"
#include "sim/frame_label.h"
#include "sim/stage_options.h"
#include "tools/eyecatch/csv_table.h"
#include "tools/eyecatch/progress.h"
#include "tools/eyecatch/streak_json.h"

namespace eyecatch::tools {
namespace {

using nlohmann::ordered_json;

ordered_json Vec(const Eigen::VectorXd& v) {
  ordered_json a = ordered_json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// Ground truth for scoring: the ball centre in the world (timeline.csv, labels.jsonl "p_W") or in the
// frame's eye frame (labels.jsonl "p_E").
struct Truth {
  Eigen::Vector3d p;
  bool in_world = true;
  std::optional<double> t_s;  // when the truth holds, if the labels say (a timeline's rows do)
};

class Labels {
 public:
  explicit Labels(const std::string& path) : path_(path), dir_(std::filesystem::path(path).parent_path()) {
    std::ifstream in(path);
    if (!in) throw InputError(path, "", "cannot read the labels file");
    const std::string ext = std::filesystem::path(path).extension().string();
    if (ext == ".csv") {
      ReadCsv();
    } else if (ext == ".jsonl" || ext == ".json") {
      ReadJsonl(in);
    } else {
      throw InputError("argument --labels", "", "expected a .csv (a trial's timeline) or a .jsonl file, got '" + path + "'");
    }
  }

  bool timeline() const { return !by_time_.empty(); }  // the ball at any instant, not per image

  // The truth for an image whose measurement is of the ball at t_s: its own line, else the timeline
  // at t_s (its row there, written with 6 decimals, or between the two rows around it: a measurement
  // made over an exposure is of the ball at mid-exposure, between two ticks).
  std::optional<Truth> Find(const std::string& image, double t_s) const {
    const std::string relative = std::filesystem::path(image).lexically_relative(dir_).generic_string();
    if (auto it = by_path_.find(relative); it != by_path_.end()) return it->second;
    const std::string name = std::filesystem::path(image).filename().string();
    if (auto it = by_name_.find(name); it != by_name_.end()) return it->second;
    const std::pair<double, Eigen::Vector3d> key(t_s - 2e-6, Eigen::Vector3d::Zero());
    const auto it = std::lower_bound(by_time_.begin(), by_time_.end(), key,
                                     [](const auto& a, const auto& b) { return a.first < b.first; });
    if (it == by_time_.end()) return std::nullopt;
    if (std::abs(it->first - t_s) < 2e-6) return Truth{it->second, true, it->first};
    if (it == by_time_.begin()) return std::nullopt;  // before the first row
    const auto& [t0, p0] = *std::prev(it);
    const auto& [t1, p1] = *it;
    const double f = (t_s - t0) / (t1 - t0);
    return Truth{p0 + f * (p1 - p0), true, t_s};
  }

 private:
  void ReadCsv() {
    const CsvColumns c = ReadCsvColumns(path_, {"t_s", "ball_x", "ball_y", "ball_z"});
    for (std::size_t r = 0; r < c.values[0].size(); ++r) {
      by_time_.push_back({c.values[0][r], Eigen::Vector3d(c.values[1][r], c.values[2][r], c.values[3][r])});
    }
    std::sort(by_time_.begin(), by_time_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  }

  void ReadJsonl(std::istream& in) {
    std::string line;
    for (int row = 1; std::getline(in, line); ++row) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const std::string where = path_ + ":" + std::to_string(row);
      ordered_json j;
      try {
        j = ordered_json::parse(line);
      } catch (const std::exception& e) {
        throw InputError(where, "", std::string("not JSON: ") + e.what());
      }
      if (!j.is_object() || !j.contains("image") || !j["image"].is_string()) {
        throw InputError(where, "image", "each line needs \"image\": the frame's file name");
      }
      // The dataset's labels hold the truth under "ball".
      const ordered_json& t = j.contains("ball") && j["ball"].is_object() && j["ball"].contains("p_W") ? j["ball"] : j;
      const bool world = t.contains("p_W");
      const char* key = world ? "p_W" : "p_E";
      if (!t.contains(key) || !t[key].is_array() || t[key].size() != 3 ||
          !std::all_of(t[key].begin(), t[key].end(), [](const auto& v) { return v.is_number(); })) {
        throw InputError(where, key, "expected \"p_W\" or \"p_E\": [x, y, z] in metres");
      }
      Truth truth{Eigen::Vector3d(t[key][0].get<double>(), t[key][1].get<double>(), t[key][2].get<double>()), world, std::nullopt};
      if (j.contains("t_s") && j["t_s"].is_number()) truth.t_s = j["t_s"].get<double>();  // the dataset's
      const std::filesystem::path image(j["image"].get<std::string>());
      by_path_[image.lexically_normal().generic_string()] = truth;
      by_name_[image.filename().string()] = truth;
    }
  }

  std::string path_;
  std::filesystem::path dir_;
  std::map<std::string, Truth> by_path_, by_name_;
  std::vector<std::pair<double, Eigen::Vector3d>> by_time_;
};

// One detector per camera model and sensor (its tables are per camera); each image perceived as in the loop.
class Detectors {
 public:
  Detectors(const scenes::Scene& scene, const StoredFramesOptions& a) : options_(sim::DetectorOptionsFor(scene)), a_(a) {}

  // Whether a streak is the swept cap's fit (calibrated), not the moments' start.
  bool streak_fit() const { return options_.streak_fit; }

  struct Seen {
    FrameMetadata md;
    const CameraModel* camera = nullptr;
    perception::Detection d;
  };

  // `path`'s detection with its metadata, the flags filling (or overriding) the camera and the pose.
  Seen Detect(const std::string& path) {
    Attributes attributes;
    const ImageRgb8 rgb = render::ReadRgb8(path, &attributes);
    if (a_.camera) attributes.push_back({"eyecatch:camera", a_.camera->ToString()});
    if (a_.pose) attributes.push_back({"eyecatch:X_WE", PoseToString(*a_.pose)});
    if (a_.camera || a_.pose) {  // the last value of a key wins
      std::map<std::string, std::string> last;
      for (const auto& [key, value] : attributes) last[key] = value;
      attributes.assign(last.begin(), last.end());
    }
    Seen seen{FrameMetadata::FromAttributes(attributes, path), nullptr, {}};
    const FrameMetadata& md = seen.md;
    // The observer knows its own retina: the frame's sensor noise, unless the scene gives one.
    perception::DetectorOptions eye_options = options_;
    if (!eye_options.sensor.noisy() && md.light_level > 0) eye_options.sensor = {md.light_level, md.read_noise_e};
    Eye& eye = eyes_[md.camera.ToString() + " sensor " + std::to_string(eye_options.sensor.light_level) + " " +
                     std::to_string(eye_options.sensor.read_noise_e)];
    if (!eye.camera) {
      eye.camera = MakeCamera(md.camera);
      eye.detector = std::make_unique<perception::BallDetector>(*eye.camera, eye_options);
    }
    if (rgb.width() != eye.camera->width() || rgb.height() != eye.camera->height()) {
      throw InputError(path, "eyecatch:camera",
                       "the image is " + std::to_string(rgb.width()) + "x" + std::to_string(rgb.height()) +
                           " but its camera model is " + std::to_string(eye.camera->width()) + "x" +
                           std::to_string(eye.camera->height()));
    }
    // As in the loop: with an exposure, the eye's pose at shutter open too (older files lack it; a
    // smear is then judged from the pixels alone).
    perception::FrameInfo info(md.X_WE, md.t_s, md.frame);
    if (md.exposure_s > 0) info.exposure_s = md.exposure_s, info.X_WE_open = md.X_WE_open;
    seen.camera = eye.camera.get();
    seen.d = eye.detector->Detect(rgb.view(), info, std::nullopt);
    return seen;
  }

 private:
  struct Eye {
    std::unique_ptr<CameraModel> camera;
    std::unique_ptr<perception::BallDetector> detector;
  };
  perception::DetectorOptions options_;
  const StoredFramesOptions& a_;
  std::map<std::string, Eye> eyes_;
};

const char* StereoFailureName(perception::StereoFailure f) {
  switch (f) {
    case perception::StereoFailure::kParallel: return "parallel";
    case perception::StereoFailure::kBehind: return "behind";
    case perception::StereoFailure::kMismatch: return "mismatch";
  }
  return "?";
}

// Two eyes: the other eye's frame of the same name, its detection, and the range triangulated from
// both and fused into the dominant eye's measurement, as the loop does (perception/stereo_depth.h).
ordered_json AddStereo(const std::string& path, const Detectors::Seen& seen, const StoredFramesOptions& a,
                       const perception::StereoOptions& stereo, Detectors* detectors, BallMeasurement* m) {
  const std::string other_path = (std::filesystem::path(*a.other_eye_dir) / std::filesystem::path(path).filename()).string();
  if (!std::filesystem::is_regular_file(other_path)) {
    throw InputError("argument --other-eye", "", "no frame '" + other_path + "' for " + path);
  }
  const Detectors::Seen other = detectors->Detect(other_path);
  ordered_json j = {{"image", other_path}, {"measured", other.d.image_measurement.has_value()},
                    {"reason", perception::ReasonName(other.d.reason)}};
  if (!other.d.image_measurement || !seen.d.image_measurement) return j;
  const perception::StereoResult r =
      perception::TriangulateRange(*seen.d.image_measurement, *other.d.image_measurement, stereo, seen.md.frame);
  if (!r.range) {
    j["failure"] = StereoFailureName(r.failure);
    return j;
  }
  j["range_m"] = r.range->range_m;
  j["sigma_m"] = r.range->sigma_m;
  j["disparity_arcmin"] = RadToDeg(r.range->disparity_rad) * 60.0;
  j["vertical_sigmas"] = r.range->vertical_sigmas;
  j["size_range_m"] = m->z[2];
  *m = perception::FuseRange(*m, *r.range);
  return j;
}

// The measurement's fields of a detection's JSON.
void MeasurementJson(const Detectors::Seen& seen, const BallMeasurement& m, ordered_json* f) {
  const perception::Detection& d = seen.d;
  const Eigen::Vector3d p_E = PointFromEyeSpherical<double>(m.z);
  (*f)["t_measured_s"] = m.t_s;  // the ball's instant: mid-exposure with an exposure, else t_s
  (*f)["visible_fraction"] = d.visible_fraction;
  (*f)["inside_fraction"] = d.inside_fraction;
  // The fitted ball's pixel box, and how well the seen coverage matches it (coco_results.h).
  (*f)["bbox"] = Vec(sim::ConePixelBox(*seen.camera, d.axis_E, d.rho_rad));
  const double seen_share = d.visible_fraction > 1 ? 1 / d.visible_fraction : d.visible_fraction;  // > 1: a streak
  (*f)["score"] = std::clamp(d.inside_fraction * seen_share, 0.0, 1.0);
  (*f)["smear"] = d.smear;
  (*f)["z"] = Vec(m.z);  // [azimuth, elevation, range] in E (rad, rad, m)
  (*f)["R"] = {Vec(m.R.row(0).transpose()), Vec(m.R.row(1).transpose()), Vec(m.R.row(2).transpose())};
  (*f)["p_E"] = Vec(p_E);
  (*f)["p_W"] = Vec(m.X_WE * p_E);
  (*f)["sigma_direction_deg"] = RadToDeg(std::sqrt(0.5 * (m.R(0, 0) * std::pow(std::cos(m.z[1]), 2) + m.R(1, 1))));
  (*f)["sigma_range_m"] = std::sqrt(m.R(2, 2));
}

// The ball's true retinal path over the frame's exposure, where a timeline gives the ball at shutter
// open and close and the frame the eye's pose at both.
std::optional<Eigen::Vector2d> TruePath(const std::optional<Labels>& labels, const std::string& path, const FrameMetadata& md) {
  if (!labels || !labels->timeline() || !(md.exposure_s > 0) || !md.X_WE_open) return std::nullopt;
  const auto open = labels->Find(path, md.t_s - md.exposure_s), close = labels->Find(path, md.t_s);
  if (!open || !close) return std::nullopt;
  return TrueRetinalPath(*md.X_WE_open, open->p, md.X_WE, close->p);
}

// The scores over the scored frames.
struct Scores {
  int scored = 0, dir_in = 0, range_in = 0;
  std::vector<double> dir_err_deg, range_err_rel;

  // A measurement against the truth, into the measurement's eye frame (mid-exposure with an exposure;
  // a label's p_E is in the frame's own, at its instant).
  ordered_json Score(const BallMeasurement& m, const FrameMetadata& md, const Truth& truth) {
    Eigen::Vector3d t_E = truth.p;
    if (truth.in_world) {
      t_E = m.X_WE.inverse() * truth.p;
    } else if (m.X_WE.matrix() != md.X_WE.matrix()) {
      t_E = m.X_WE.inverse() * (md.X_WE * truth.p);
    }
    const Eigen::Vector3d zt = EyeSphericalFromPoint<double>(t_E);
    Eigen::Vector3d e = m.z - zt;
    e[0] = WrapAngle(e[0]);
    const double md_dir = std::sqrt(e.head<2>().dot(m.R.topLeftCorner<2, 2>().inverse() * e.head<2>()));
    const double nd_range = std::abs(e[2]) / std::sqrt(m.R(2, 2));
    ++scored;
    dir_in += md_dir <= 3.0;
    range_in += nd_range <= 3.0;
    dir_err_deg.push_back(RadToDeg(AngleBetween(PointFromEyeSpherical<double>(m.z), t_E)));
    range_err_rel.push_back(std::abs(e[2]) / zt[2]);
    return {{"t_s", truth.t_s ? ordered_json(*truth.t_s) : ordered_json(nullptr)},
            {"p_E", Vec(t_E)},
            {"direction_error_deg", dir_err_deg.back()},
            {"range_error_m", e[2]},
            {"direction_mahalanobis", md_dir},
            {"range_sigmas", nd_range},
            {"inside_3sigma", md_dir <= 3.0 && nd_range <= 3.0}};
  }

  ordered_json Summary() const {
    auto median = [](const std::vector<double>& v) { return v.empty() ? ordered_json(nullptr) : ordered_json(Median(v)); };
    auto share = [&](int n) { return scored ? ordered_json(static_cast<double>(n) / scored) : ordered_json(nullptr); };
    return {{"scored", scored},
            {"inside_3sigma_direction", share(dir_in)},
            {"inside_3sigma_range", share(range_in)},
            {"median_direction_error_deg", median(dir_err_deg)},
            {"median_range_error_rel", median(range_err_rel)}};
  }
};

}  // namespace

StoredFramesResult DetectStoredFrames(const scenes::Scene& scene, const StoredFramesOptions& a) {
  const std::optional<Labels> labels = a.labels.empty() ? std::nullopt : std::optional<Labels>(Labels(a.labels));
  if (a.camera) MakeCamera(*a.camera);  // bad parameters are bad input before any work
  if (a.other_eye_dir && !std::filesystem::is_directory(*a.other_eye_dir)) {
    throw InputError("argument --other-eye", "", "'" + *a.other_eye_dir + "' is not a directory");
  }
  Detectors detectors(scene, a);
  const perception::StereoOptions stereo = sim::StereoOptionsFor(scene);
  ordered_json frames = ordered_json::array();
  std::map<std::string, int> reasons;
  int measured = 0;
  Scores scores;
  StreakScores streaks;
  Progress progress("detect");
  for (std::size_t k = 0; k < a.images.size(); ++k) {
    const std::string& path = a.images[k];
    const Detectors::Seen seen = detectors.Detect(path);
    const perception::Detection& d = seen.d;
    ordered_json f = {{"image", path}, {"t_s", seen.md.t_s}, {"frame", seen.md.frame}, {"measured", d.measurement.has_value()},
                      {"reason", perception::ReasonName(d.reason)}, {"blobs", d.blobs}, {"area_px", d.area_px},
                      {"centre_px", Vec(d.centre_px)}};
    ++reasons[d.measurement ? (d.reason == perception::Reason::kNone ? "measured" : std::string("measured, ") +
                                                                                       perception::ReasonName(d.reason))
                            : perception::ReasonName(d.reason)];
    if (d.measurement) {
      BallMeasurement m = *d.measurement;
      ++measured;
      if (a.other_eye_dir) f["stereo"] = AddStereo(path, seen, a, stereo, &detectors, &m);
      MeasurementJson(seen, m, &f);
      if (labels) {
        if (const auto truth = labels->Find(path, m.t_s)) f["truth"] = scores.Score(m, seen.md, *truth);
      }
      if (d.streak && detectors.streak_fit()) f["streak"] = streaks.Json(*d.streak, seen.md.exposure_s, TruePath(labels, path, seen.md));
    }
    frames.push_back(f);
    if (!a.quiet) progress.Update(static_cast<double>(k + 1), static_cast<double>(a.images.size()), "frames");
  }
  if (!a.quiet) progress.Finish();

  ordered_json doc = {{"frames", frames.size()}, {"measured", measured}, {"reasons", reasons}};
  if (labels) doc["score"] = scores.Summary();
  if (streaks.scored) doc["streak_score"] = streaks.Summary();
  doc["detections"] = frames;
  StoredFramesResult result;
  result.doc = std::move(doc);
  result.measured = measured;
  result.scored = scores.scored;
  result.inside_direction = scores.scored ? static_cast<double>(scores.dir_in) / scores.scored : NAN;
  result.inside_range = scores.scored ? static_cast<double>(scores.range_in) / scores.scored : NAN;
  return result;
}

std::vector<std::string> FindImages(const std::string& dir, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw InputError(what, "", "'" + dir + "' is not a directory");
  std::vector<std::string> images;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".png") images.push_back(e.path().string());
  }
  if (ec) throw InputError(what, "", "cannot list '" + dir + "': " + ec.message());
  if (images.empty()) throw InputError(what, "", "no PNG images under '" + dir + "'");
  std::sort(images.begin(), images.end());
  return images;
}

}  // namespace eyecatch::tools
