#pragma once
// Perception on stored eye frames, shared by `eyecatch detect` and `eyecatch regress --images`: each
// image's camera model and eye pose come from its metadata (core/frame_metadata.h) unless given;
// what the observer knows (the ball's colour and size, perception.*) from the scene, and its own sensor's
// noise from the frame's metadata unless the scene gives one (eye.light_level). Offline there is
// no estimate, so no gate: the whole image is searched (the blob nearest the visual axis). A frame
// with an exposure is perceived as in the loop, with the eye's pose at shutter open from the metadata
// (files without it: a smear is judged from the pixels alone, the measurement stamped at the frame).
//
// With labels each measurement is scored against the truth. Labels are a trial's timeline.csv (the
// ball at the measurement's instant: its row there, or between the two around it, as a measurement
// over an exposure is of the ball at mid-exposure) or a labels.jsonl with "image" and "p_W" or "p_E"
// per line, or the dataset's own labels.jsonl (the truth under "ball": "p_W", at the frame's instant
// "t_s"); a line's image is matched by its path relative to the labels file, else by file name.
//
// With the other eye's frames (two eyes), each measured frame's partner is detected too and the range
// triangulated from both (perception/stereo_depth.h: the scene's stereo acuity, the frame index's
// noise) fused with the range from size; the detection's "stereo" says what it gave.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/camera_model.h"
#include "scenes/scene.h"

namespace eyecatch::tools {

struct StoredFramesOptions {
  std::vector<std::string> images;
  std::optional<CameraDescription> camera;  // overrides the metadata's
  std::optional<Eigen::Isometry3d> pose;    // overrides the metadata's
  std::string labels;                       // empty: no scoring
  // Two eyes: the other eye's frames (a binocular trial's eye_left/ or eye_right/), matched by file
  // name; each measurement's range is then fused with the range from disparity, as in the loop.
  std::optional<std::string> other_eye_dir;
  bool quiet = false;                       // no progress
};

struct StoredFramesResult {
  // {"frames", "measured", "reasons", "score" (with labels), "detections": [one object per image,
  //  keys "image", "t_s", "frame", "measured", "reason", "blobs", "area_px", "centre_px", and with a
  //  measurement "t_measured_s", "z", "R", "p_E", "p_W", sigmas, "bbox" (the pixel box [x0, y0, x1, y1]
  //  of the fitted cone, sim::ConePixelBox), "score" (coco_results.h), "truth" (its "t_s" when
  //  known) when scored, and with the other eye's frames "stereo": its "image", "measured", "reason",
  //  and "range_m", "sigma_m", "disparity_arcmin", "vertical_sigmas", "size_range_m" when it gave a
  //  range, else "failure" (parallel, behind, mismatch) when both eyes measured]}
  nlohmann::ordered_json doc;
  int measured = 0, scored = 0;
  double inside_direction = 0, inside_range = 0;  // fractions of the scored frames inside 3 sigma
};

// Throws InputError (file, key) for unreadable images, missing metadata or bad labels.
StoredFramesResult DetectStoredFrames(const scenes::Scene& scene, const StoredFramesOptions& options);

// The PNG files under `dir` (recursively), sorted by path. Throws InputError when there are none.
std::vector<std::string> FindImages(const std::string& dir, const std::string& what);

}  // namespace eyecatch::tools
