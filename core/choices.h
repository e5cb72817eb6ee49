#pragma once
// The choices a scene makes for its stages (eye.camera, estimator.filter, perception.noise_model),
// shared by the scene (scenes/scene.h) and the stages that take them, which depend on core only.

#include "core/choice.h"

namespace eyecatch {

// The eye's camera model (core/foveated_camera.h, core/pinhole_camera.h, core/fisheye_camera.h).
enum class CameraKind { kFoveated, kPinhole, kFisheye };
// The tracker's filter (estimator/ball_tracker.h): unscented, extended (autodiff Jacobians), or linear
// on measurements converted to Cartesian.
enum class FilterKind { kUkf, kEkf, kKf };
// Perception's noise (perception/ball_detector.h): a person's (the report's Eq. 1 on top of the
// image's), or what the image shows.
enum class NoiseModel { kNeural, kImage };

template <>
struct ChoiceNames<CameraKind> {
  static constexpr std::array<std::string_view, 3> kNames{"foveated", "pinhole", "fisheye"};
};
template <>
struct ChoiceNames<FilterKind> {
  static constexpr std::array<std::string_view, 3> kNames{"ukf", "ekf", "kf"};
};
template <>
struct ChoiceNames<NoiseModel> {
  static constexpr std::array<std::string_view, 2> kNames{"neural", "image"};
};

}  // namespace eyecatch
