// The closed loop's eyes (sim/closed_loop.h, stages 2 and 3): where each eye is and looks at any time
// within a tick, the frames they render over the exposure, and what perception makes of them; with two
// eyes (eye.binocular) the other eye's pose from vergence, its frame around its gate, and the stereo
// range fused into the dominant eye's measurement.

#include "sim/internal/closed_loop_impl.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include "core/ball_estimate.h"
#include "core/rotation.h"
#include "core/units.h"
#include "motor/eye_in_head.h"
#include "motor/vergence.h"
#include "perception/gate.h"
#include "perception/stereo_depth.h"
#include "render/eye_camera.h"

namespace eyecatch::sim {
namespace {

// The other eye's frames key the renderer's per-pixel streams (and perception's) apart from the
// dominant eye's: its samples and sensor noise are its own.
constexpr std::uint64_t kOtherEyeStream = std::uint64_t{1} << 62;

}  // namespace

ClosedLoop::Impl::BodyAt ClosedLoop::Impl::BodyAtTime(double t) const {
  JointVector q = q_;
  if (t < t_ && t_ > t_prev_) {
    const double a = std::clamp((t - t_prev_) / (t_ - t_prev_), 0.0, 1.0);
    q = (1 - a) * q_prev_ + a * q_;
  }
  BodyAt b;
  b.pose = body_.ForwardKinematics(q);
  // The eye: in its socket (head frame), turned so that gaze = head + eye-in-head points along the
  // gaze controller's direction, within the oculomotor range.
  const double range = DegToRad(scene_.motor.oculomotor_range_deg);
  const Eigen::Isometry3d X_WS = SocketOf(b.pose, Eye::kDominant);
  const Eigen::Vector2d gaze = gaze_ctl_.Gaze(gaze_, t);
  const motor::EyeInHead eye = motor::EyeInHeadFor(X_WS.linear(), DirectionFromAzEl(gaze.x(), gaze.y()), range);
  b.X_WE = X_WS;
  b.X_WE.linear() = X_WS.linear() * eye.R_SE;
  if (binocular_) {  // the other eye looks where the dominant one's line of sight is at the vergence depth
    const Eigen::Isometry3d X_WS_other = SocketOf(b.pose, Eye::kOther);
    const Eigen::Vector3d dir = motor::OtherEyeDirection(b.X_WE.translation(), b.X_WE.linear().col(0),
                                                         X_WS_other.translation(), VergenceDepthAt(t));
    b.X_WE_other = X_WS_other;
    b.X_WE_other.linear() = X_WS_other.linear() * motor::EyeInHeadFor(X_WS_other.linear(), dir, range).R_SE;
  }
  return b;
}

Eigen::Isometry3d ClosedLoop::Impl::SocketOf(const scenes::HumanoidPose& pose, Eye eye) const {
  Eigen::Isometry3d X_WS = pose.X_WL[scenes::kHead] * body_.X_HE0();
  if (!binocular_) return X_WS;
  // The socket's y is left: the right eye is half the interocular distance toward -y.
  const bool right = (eye == Eye::kDominant) == (scene_.eye.dominant == scenes::Side::kRight);
  X_WS.translate(Eigen::Vector3d(0.0, (right ? -0.5 : 0.5) * scene_.eye.interocular_m, 0.0));
  return X_WS;
}

double ClosedLoop::Impl::VergenceDepthAt(double t) const {
  const double now = vergence_ ? vergence_->depth_m() : kNaN;
  if (!(t < t_ && t_ > t_prev_)) return now;
  const double a = std::clamp((t - t_prev_) / (t_ - t_prev_), 0.0, 1.0);
  return 1.0 / ((1 - a) / vergence_prev_m_ + a / now);
}

// 1-2. World and render: the eye frame over the exposure, the eye's poses through it; with two eyes
// the other eye's frame too.
render::Exposure ClosedLoop::Impl::EyeExposure(const BodyAt& now, Eye eye) const {
  auto pose = [&](const BodyAt& b) { return eye == Eye::kDominant ? b.X_WE : b.X_WE_other; };
  const double t = t_, exposure_s = scene_.eye.exposure_s;
  const double t_open = t - exposure_s;
  // Poses between open and close: a saccade's speed changes within one exposure.
  const int steps = exposure_s > 0 ? scene_.eye.exposure_steps : 1;
  return render::Exposure::Sampled(steps, [&](int k) -> render::Exposure::Keyframe {
    if (k == steps - 1) return {pose(now), SceneStateAt(t)};
    if (k == 0) return {pose(BodyAtTime(t_open)), SceneStateAt(t_open)};
    const double tk = t_open + exposure_s * k / (steps - 1);
    return {pose(BodyAtTime(tk)), SceneStateAt(tk)};
  });
}

void ClosedLoop::Impl::RenderFrame(const BodyAt& now) {
  render::FrameRequest request = render::EyeFrameRequest(scene_.eye, frame_index_);
  request.aovs = eye_aovs_;
  auto render = [&](Eye eye, render::Frame* frame, Eigen::Isometry3d* X_WE, std::optional<Eigen::Isometry3d>* X_WE_open) {
    const render::Exposure exposure = EyeExposure(now, eye);
    *frame = renderer_.Render(*camera_, exposure, request);
    rays_.primary += frame->primary_rays;
    rays_.shadow += frame->shadow_rays;
    rays_.full_primary += frame->full_primary_rays;
    *X_WE = exposure.X_WC_close;
    X_WE_open->reset();
    if (scene_.eye.exposure_s > 0) *X_WE_open = exposure.X_WC_open;
  };
  render(Eye::kDominant, &frame_, &frame_X_WE_, &frame_X_WE_open_);
  if (!binocular_) return;
  request.frame_index = frame_index_ ^ kOtherEyeStream;
  other_gate_ = GateFor(now.X_WE_other);
  if (other_gate_ && !scene_.eye.other_eye_whole_frame && !eye_aovs_) {  // a dataset labels the whole frame
    // The gate's window and a margin: the binned search's window is wider by up to 6 bins of 4 pixels.
    constexpr int kMargin = 24;
    const perception::BallDetector::PixelWindow w = detector_.GateWindow(*other_gate_);
    request.region = render::PixelRect{w.x - kMargin, w.y - kMargin, w.width + 2 * kMargin, w.height + 2 * kMargin};
  }
  render(Eye::kOther, &other_frame_, &other_X_WE_, &other_X_WE_open_);
}

std::optional<perception::Gate> ClosedLoop::Impl::GateFor(const Eigen::Isometry3d& X_WE) const {
  if (!tracker_.estimate()) return std::nullopt;
  return perception::PredictGate(PredictEstimate(*tracker_.estimate(), t_, model_), X_WE, *camera_,
                                 detector_.options().ball_radius_m);
}

// 3. Detect, gated by the prediction; with an exposure the eye's pose at shutter open goes too (the
// efference copy of a saccade's smear).
perception::Detection ClosedLoop::Impl::DetectBall(const BodyAt& now) const {
  const double t = t_;
  const std::optional<perception::Gate> gate = GateFor(now.X_WE);
  const perception::FrameInfo info = frame_X_WE_open_
      ? perception::FrameInfo(now.X_WE, t, frame_index_, scene_.eye.exposure_s, *frame_X_WE_open_)
      : perception::FrameInfo(now.X_WE, t, frame_index_);
  return detector_.Detect(frame_.rgb.view(), info, gate);
}

// Chained, never overlapping: each rate starts where the last one ended, so a frame's size is in two
// rates at most (perception/looming.h).
void ClosedLoop::Impl::AddLooming(perception::Detection* det) {
  if (!scene_.perception.looming || !det->measurement || !det->image_measurement) return;
  const BallMeasurement& now = *det->image_measurement;
  if (looming_anchor_) {
    const double gap = now.t_s - looming_anchor_->t_s;
    if (gap < looming_.min_baseline_s) return;
    det->measurement->looming = perception::LoomingSince(*looming_anchor_, now, looming_, frame_index_);
    if (const auto& l = det->measurement->looming) {
      const double r0 = (BallAt(l->t0_s) - l->X_WE0.translation()).norm(), r1 = (BallAt(now.t_s) - now.X_WE.translation()).norm();
      const double z = (l->rate - (std::log(r0) - std::log(r1)) / gap) / std::sqrt(l->var);
      looming_z_sq_ += z * z;
      looming_inside_ += std::abs(z) <= 3.0;
      ++looming_n_;
    }
  }
  looming_anchor_ = now;
}

void ClosedLoop::Impl::AddStereo(const BodyAt& now, perception::Detection* det) {
  if (!binocular_ || !det->image_measurement) return;
  const double t = t_;
  const std::uint64_t key = frame_index_ ^ kOtherEyeStream;
  const perception::FrameInfo info = other_X_WE_open_
      ? perception::FrameInfo(now.X_WE_other, t, key, scene_.eye.exposure_s, *other_X_WE_open_)
      : perception::FrameInfo(now.X_WE_other, t, key);
  const perception::Detection other = detector_.Detect(other_frame_.rgb.view(), info, other_gate_);
  if (!other.image_measurement) return;
  const perception::StereoResult stereo =
      perception::TriangulateRange(*det->image_measurement, *other.image_measurement, stereo_, frame_index_);
  if (!stereo.range) return;
  det->measurement = perception::FuseRange(*det->measurement, *stereo.range);
  ++stereo_measurements_;
}

}  // namespace eyecatch::sim
