#include "sim/internal/regression_frames.h"

#include <functional>

#include "core/foveated_camera.h"
#include "core/pinhole_camera.h"
#include "core/rotation.h"
#include "core/units.h"
#include "motor/body_ik.h"

namespace eyecatch::sim::internal {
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
    return PoseLookingAt(eye, eye + DirectionFromAzEl(d.x() - DegToRad(ecc_deg), d.y()));
  };
  std::vector<ReferenceFrame> f;
  f.push_back({"foveated_fovea", "foveated, ball at the fovea, 3 m", foveated(), still(PoseLookingAt(eye, ball), ball, rest)});
  f.push_back({"foveated_ecc10", "foveated, ball 10 degrees out", foveated(), still(off_axis(10), ball, rest)});
  f.push_back({"foveated_ecc30", "foveated, ball 30 degrees out", foveated(), still(off_axis(30), ball, rest)});
  f.push_back({"pinhole_centre", "pinhole, ball near the centre", pinhole(), still(off_axis(3), ball, rest)});
  // Exposures of two keyframes, shutter open (k = 0) and close (k = 1), as the loop builds them.
  auto sampled = [&](const std::function<render::Exposure::Keyframe(int)>& at) { return render::Exposure::Sampled(2, at); };
  // A saccade during a 10 ms exposure: the eye turns 8 degrees while the shutter is open.
  f.push_back({"foveated_saccade_blur", "foveated, 8 degree eye rotation during the exposure", foveated(),
               sampled([&](int k) -> render::Exposure::Keyframe {
                 return {off_axis(k == 0 ? 4 : -4), {ball, true, rest.X_WL}};
               }),
               0.01});
  // A fast ball: 6 m/s across 10 ms.
  f.push_back({"pinhole_ball_blur", "pinhole, ball moving 6 cm during the exposure", pinhole(),
               sampled([&](int k) -> render::Exposure::Keyframe {
                 return {PoseLookingAt(eye, ball), {ball + Eigen::Vector3d(0, k == 0 ? -0.03 : 0.03, 0), true, rest.X_WL}};
               }),
               0.01});
  {
    // The right palm between the eye and the ball, a little to the side: the ball is partly hidden.
    const Eigen::Vector3d near_ball = eye + 1.2 * DirectionFromAzEl(-0.25, -0.35);
    const Eigen::Vector3d palm = eye + 0.5 * DirectionFromAzEl(-0.25 + 0.09, -0.35);
    const motor::IkResult ik =
        motor::SolvePalmIk(body, body.rest(), scenes::Side::kRight, motor::PalmTarget{palm, std::nullopt}, motor::IkOptions{});
    const scenes::HumanoidPose pose = body.ForwardKinematics(ik.q);
    f.push_back({"foveated_hand_occlusion", "foveated, the hand partly in front of the ball", foveated(),
                 still(PoseLookingAt(eye, near_ball), near_ball, pose)});
  }
  return f;
}

perception::FrameInfo Info(const ReferenceFrame& f, std::uint64_t index) {
  if (f.exposure_s > 0) return {f.exposure.X_WC_close, 0.0, index, f.exposure_s, f.exposure.X_WC_open};
  return {f.exposure.X_WC_close, 0.0, index};
}

nlohmann::ordered_json DetectionJson(const perception::Detection& d) {
  nlohmann::ordered_json j;
  j["reason"] = perception::ReasonName(d.reason);
  j["area_px"] = d.area_px;
  j["centre_px"] = {d.centre_px.x(), d.centre_px.y()};
  if (d.measurement) {
    j["z"] = {d.measurement->z[0], d.measurement->z[1], d.measurement->z[2]};
  }
  return j;
}

}  // namespace eyecatch::sim::internal
