#pragma once
// The exact label of one eye frame, from the truth (for datasets only): where the ball's centre
// projects, its apparent radius, its amodal box (the limb circle projected through the camera model),
// its visible box and visible fraction (from the object-id AOV: ball pixels over the pixels whose centre
// ray lies inside the ball's cone), its depth and eccentricity, with the eye pose and camera model.

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/camera_model.h"
#include "core/frame_metadata.h"
#include "core/image.h"

namespace eyecatch::sim {

struct FrameLabel {
  bool in_image = false;          // the centre projects into the image
  Eigen::Vector2d centre_px{0, 0};
  double radius_px = 0.0;         // mean distance from the centre to the projected limb
  Eigen::Vector4d amodal_box{0, 0, 0, 0};   // x0, y0, x1, y1 (pixel edges) of the projected limb
  Eigen::Vector4d visible_box{0, 0, 0, 0};  // of the ball's pixels in the id AOV (zero when none)
  int visible_px = 0;
  double visible_fraction = 0.0;
  double depth_m = 0.0;           // eye to ball centre
  double eccentricity_deg = 0.0;
};

// `ids` is the object-id AOV of the frame (ball = ball_id).
FrameLabel LabelFrame(const CameraModel& camera, const Eigen::Isometry3d& X_WE, const Eigen::Vector3d& p_WBall,
                      double radius_m, const Image<std::uint32_t>& ids, std::uint32_t ball_id);

// One line of labels.jsonl: the label, the frame's metadata and its files (paths relative to `prefix`).
std::string LabelJsonLine(const FrameLabel& label, const FrameMetadata& frame, const Eigen::Vector3d& p_WBall,
                          const std::string& prefix, const std::string& stem);

}  // namespace eyecatch::sim
