#pragma once
// Image-based regression against stored references (tests/golden): a fixed set of eye frames
// (foveated and pinhole, still and motion-blurred, several eccentricities, the ball partly hidden by
// the hand) compared as images (render/image_compare.h, idiff's rules) and through the detector's
// output, and a fixed set of closed-loop trials compared as trajectories, each with numeric tolerances.
// On failure the report directory gets, per failed frame, the new image, the reference and an
// amplified difference, and an index.html showing them side by side. `update` rewrites the references.
//
// Golden layout: frames/<name>.png, trials/<name>.csv (a timeline subset) and regress.json
// (detections, trial outcomes, the tolerances used).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/image_compare.h"
#include "scenes/scene.h"

namespace eyecatch::sim {

struct RegressOptions {
  std::string golden_dir;
  std::string report_dir;      // written when something fails (or always, with write_report_always)
  bool update = false;
  bool write_report_always = false;
  render::CompareOptions image;
  double detection_px = 0.05;  // centre, pixels
  double detection_rel = 0.01; // area and range, relative
  double trial_m = 0.002;      // estimate and hand positions
  double trial_deg = 0.05;     // gaze angles
  double trial_s = 0.011;      // catch and decision times
};

struct RegressResult {
  int frames = 0, trials = 0;
  std::vector<std::string> failures;  // one line each
  bool ok() const { return failures.empty(); }
};

// `base` is the scene everything is rendered in (the default scene, or a perturbed one). Throws
// InputError when the golden directory lacks a reference (run with update).
RegressResult RunRegression(const scenes::Scene& base, const RegressOptions& options);

// The differences between two detections ({"reason", "area_px", "centre_px", optional "z"}, as
// `eyecatch detect` writes them) beyond options.detection_px / detection_rel, in words; "" if none.
std::string CompareDetections(const nlohmann::ordered_json& now, const nlohmann::ordered_json& ref,
                              const RegressOptions& options);

}  // namespace eyecatch::sim
