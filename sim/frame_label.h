#pragma once
// The exact label of one eye frame, from the truth (for datasets only): where the ball's centre
// projects, its apparent radius, its amodal box (the limb circle projected through the camera model),
// its visible box and visible fraction (from the object-id AOV: ball pixels over the pixels whose centre
// ray lies inside the ball's cone), its pixel mask as COCO's run-length encoding, whether its centre is
// seen, its depth and eccentricity, with the eye pose and camera model.

#include <cstdint>
#include <string>
#include <vector>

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
  // COCO keypoint visibility of the centre: 0 outside the image, 1 hidden (the pixel there sees
  // something nearer than the ball, such as the arm), 2 visible.
  int centre_visibility = 0;
  // The ball's pixels in the id AOV as COCO's uncompressed RLE: run lengths over the image in
  // column-major order (pycocotools' order), alternating outside/inside, outside first (maybe 0).
  std::vector<std::uint32_t> mask_rle;
  int mask_height = 0, mask_width = 0;  // of the id AOV
};

// `ids` and `depth` are the frame's AOVs (ball = ball_id; depth along each pixel's centre ray). Without
// depth (empty) the centre counts as hidden when its pixel is not the ball's.
FrameLabel LabelFrame(const CameraModel& camera, const Eigen::Isometry3d& X_WE, const Eigen::Vector3d& p_WBall,
                      double radius_m, const Image<std::uint32_t>& ids, const ImageF& depth, std::uint32_t ball_id);

// The box [x0, y0, x1, y1] (pixel edges) of the pixels whose centre ray lies within rho of axis_E:
// the box of a ball of that cone as rendered unhidden, clipped by the image; zeros when no pixel is.
Eigen::Vector4d ConePixelBox(const CameraModel& camera, const Eigen::Vector3d& axis_E, double rho);

// COCO's uncompressed RLE of the pixels of `ids` equal to `id` (column-major, outside first).
std::vector<std::uint32_t> MaskRle(const Image<std::uint32_t>& ids, std::uint32_t id);

// One line of labels.jsonl: the label, the frame's metadata and its files (`stem` + .png, _depth.exr,
// _ids.exr, relative to the trial); with two eyes also which eye saw it ("right" or "left": both eyes'
// frames of a tick are labelled, the dominant eye's line first).
std::string LabelJsonLine(const FrameLabel& label, const FrameMetadata& frame, const Eigen::Vector3d& p_WBall,
                          const std::string& stem, const std::string& eye = "");

}  // namespace eyecatch::sim
