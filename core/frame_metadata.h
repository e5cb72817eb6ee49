#pragma once
// What every written eye image carries, so that anyone can turn its pixels back into rays: the camera
// model and its parameters, the eye pose X_WE of the frame, its time and exposure (with the eye's pose
// when the shutter opened, so that a stored frame is perceived as it was in the loop), the seed and
// frame index that keyed its random streams, the Embree ISA that traced it and, with sensor noise, the
// retina's own noise (its light level and read noise: what the observer knows of its sensor). Stored as string
// attributes named "eyecatch:<field>" (PNG text chunks, EXR header attributes).

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/camera_model.h"

namespace eyecatch {

using Attributes = std::vector<std::pair<std::string, std::string>>;

struct FrameMetadata {
  CameraDescription camera;
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();  // at the frame's instant (shutter close)
  double t_s = 0.0;
  double exposure_s = 0.0;
  std::optional<Eigen::Isometry3d> X_WE_open;  // at shutter open, with an exposure ("eyecatch:X_WE_open")
  std::uint64_t seed = 0;
  std::uint64_t frame = 0;
  std::string embree_isa;
  // The sensor's noise (eye.light_level, eye.read_noise_e); light_level 0: none, and not written.
  double light_level = 0.0;
  double read_noise_e = 0.0;

  Attributes ToAttributes() const;
  // Throws InputError(where, "eyecatch:camera", ...) when the camera or the pose is missing or bad.
  static FrameMetadata FromAttributes(const Attributes& attributes, const std::string& where);
};

// "r00 r01 r02 t0 r10 ... t2": the top 3x4 of the pose, row-major, 17 significant digits.
std::string PoseToString(const Eigen::Isometry3d& X);
// Throws InputError(where, key, ...) unless the text holds 12 finite numbers forming a rotation.
Eigen::Isometry3d PoseFromString(const std::string& text, const std::string& where, const std::string& key);

}  // namespace eyecatch
