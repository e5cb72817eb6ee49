#include "render/eye_camera.h"

#include "core/fisheye_camera.h"
#include "core/foveated_camera.h"
#include "core/units.h"

namespace eyecatch::render {

std::unique_ptr<CameraModel> MakeEyeCamera(const scenes::EyeOptions& eye) {
  switch (eye.camera) {
    case CameraKind::kPinhole:
      return std::make_unique<PinholeCamera>(PinholeCamera::FromFieldOfView(eye.width, eye.height, DegToRad(eye.fov_deg)));
    case CameraKind::kFisheye:
      return std::make_unique<FisheyeCamera>(FisheyeCamera::FromFieldOfView(eye.width, eye.height, DegToRad(eye.fov_deg)));
    case CameraKind::kFoveated:
      break;
  }
  return std::make_unique<FoveatedCamera>(eye.width, eye.height, eye.mar0_arcmin * kArcminToRad, DegToRad(eye.e2_deg));
}

PinholeCamera ThirdPersonCamera(const scenes::ThirdPersonOptions& tp) {
  return PinholeCamera::FromFieldOfView(tp.width, tp.height, DegToRad(tp.fov_deg));
}

Eigen::Isometry3d ThirdPersonPose(const scenes::ThirdPersonOptions& tp) { return LookAt(tp.position, tp.look_at); }

Eigen::Isometry3d LookAt(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d x = (to - from).normalized();
  Eigen::Vector3d y = Eigen::Vector3d::UnitZ().cross(x);
  y = y.norm() < 1e-9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d(y.normalized());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << x, y, x.cross(y);
  X.translation() = from;
  return X;
}

FrameRequest EyeFrameRequest(const scenes::EyeOptions& eye, std::uint64_t frame_index) {
  FrameRequest request;
  request.view = View::kEye;
  request.samples_per_pixel = eye.samples_per_pixel;
  request.adaptive_sampling = eye.adaptive_sampling;
  request.adaptive_threshold = static_cast<float>(eye.adaptive_threshold);
  request.smear_samples_per_pixel = eye.smear_samples_per_pixel;
  request.frame_index = frame_index;
  return request;
}

}  // namespace eyecatch::render
