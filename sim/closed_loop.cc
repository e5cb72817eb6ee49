#include "sim/closed_loop.h"
#include "sim/internal/closed_loop_impl.h"
#include "sim/stage_options.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>

#include <Eigen/Cholesky>

#include "core/check.h"
#include "core/error.h"
#include "core/pinhole_camera.h"
#include "core/rotation.h"
#include "core/units.h"
#include "estimator/ball_tracker.h"
#include "estimator/trajectory_fit.h"
#include "motor/body_ik.h"
#include "motor/eye_in_head.h"
#include "motor/gaze_controller.h"
#include "motor/hand_controller.h"
#include "motor/head_controller.h"
#include "motor/vergence.h"
#include "perception/ball_detector.h"
#include "perception/stereo_depth.h"
#include "render/eye_camera.h"
#include "scenes/ball_flight.h"
#include "scenes/humanoid.h"
#include "sim/internal/meas_reason.h"
#include "sim/observer_stats.h"
#include "sim/trial_outcome.h"

namespace eyecatch::sim {

namespace {

HandPhase LoggedPhase(motor::HandPhase phase) {
  switch (phase) {
    case motor::HandPhase::kRest: return HandPhase::kRest;
    case motor::HandPhase::kReactive: return HandPhase::kReactive;
    case motor::HandPhase::kProactive: return HandPhase::kProactive;
  }
  return HandPhase::kRest;
}

// The other eye's frames key the renderer's per-pixel streams (and perception's) apart from the
// dominant eye's: its samples and sensor noise are its own.
constexpr std::uint64_t kOtherEyeStream = std::uint64_t{1} << 62;

}  // namespace

ClosedLoop::Impl::Impl(const scenes::Scene& scene)
    : scene_(scene),
      body_(scene.character),
      flight_(scene.ball, scene.duration_s + 1.0),
      model_(scenes::BallFlight::Model(scene.known_ball())),
      camera_(render::MakeEyeCamera(scene.eye)),
      renderer_(scene_, body_),
      detector_(*camera_, DetectorOptionsFor(scene)),
      tracker_(TrackerOptionsFor(scene)),
      gaze_ctl_(GazeOptionsFor(scene)),
      head_ctl_(HeadOptionsFor(scene)),
      hand_ctl_(HandOptionsFor(scene)),
      side_(scene.character.hand),
      judge_(ContactOptionsFor(scene, hand_ctl_.options().reach_m)),
      binocular_(scene.eye.binocular),
      stereo_(StereoOptionsFor(scene)) {
  ik_.damping = scene.motor.ik_damping;
  ik_.blend = scene.motor.ik_blend;
  q_ = body_.rest();
  // Before the throw the character looks at the fixation point, head turned toward it.
  const Eigen::Vector3d fixation = scene.character.initial_fixation.value_or(scene.ball.launch.position);
  {
    const scenes::HumanoidPose pose = body_.ForwardKinematics(q_);
    const Eigen::Vector3d p_WE = SocketOf(pose, Eye::kDominant).translation();
    const Eigen::Vector3d dir_T = pose.X_WL[scenes::kTorso].linear().transpose() * (fixation - p_WE);
    const Eigen::Vector2d q_head = motor::HeadController::AnglesOf(dir_T);
    q_[scenes::kNeckYaw] = q_head.x();
    q_[scenes::kNeckPitch] = q_head.y();
    head_ = head_ctl_.Initial(q_head);
  }
  const scenes::HumanoidPose pose = body_.ForwardKinematics(q_);
  const Eigen::Vector3d p_WE = SocketOf(pose, Eye::kDominant).translation();
  gaze_ = gaze_ctl_.Initial(AzElFromDirection(fixation - p_WE));
  if (binocular_) {  // converged on the fixation point
    vergence_.emplace(VergenceOptionsFor(scene), (fixation - p_WE).norm());
    vergence_prev_m_ = vergence_target_m_ = vergence_->depth_m();
  }
  hand_ = hand_ctl_.Initial(body_.PalmPosition_W(pose, side_), pose.X_WL[scenes::Humanoid::HandLink(side_)].linear());
  q_prev_ = q_;
}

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

Eigen::Vector3d ClosedLoop::Impl::BallAt(double t) const {
  if (caught_ && t >= catch_t_) {
    return body_.PalmPosition_W(BodyAtTime(t).pose, side_) + held_offset_;
  }
  return flight_.PositionAt(t);
}

bool ClosedLoop::Impl::BallVisible(double t) const {
  for (const auto& iv : scene_.perception.occlusions) {
    if (iv.Contains(t)) return false;
  }
  return true;
}

render::SceneState ClosedLoop::Impl::SceneStateAt(double t) const {
  render::SceneState s;
  s.p_WBall = BallAt(t);
  s.ball_visible = BallVisible(t);
  s.X_WL = BodyAtTime(t).pose.X_WL;
  return s;
}

bool ClosedLoop::Impl::Step() {
  if (done_) return false;
  TickRecord rec;
  rec.t_s = t_;
  const BodyAt now = BodyAtTime(t_);
  auto t0 = Clock::now();
  RenderFrame(now);
  auto t1 = Clock::now();
  perception::Detection det = DetectBall(now);
  size_range_m_ = det.measurement ? det.measurement->z[2] : kNaN;
  AddStereo(now, &det);
  auto t2 = Clock::now();
  Estimate(det, &rec);
  auto t3 = Clock::now();
  Plan(now);
  const Next next = Move();
  auto t4 = Clock::now();
  timing_.render_s += Seconds(t0, t1);
  timing_.perception_s += Seconds(t1, t2);
  timing_.estimator_s += Seconds(t2, t3);
  timing_.motor_s += Seconds(t3, t4);
  Contact(now, next);
  Log(now, det, &rec);
  Advance(next);
  return !done_;
}

// 1-2. World and render: the eye frame over the exposure, the eye's poses through it; with two eyes
// the other eye's frame too.
render::Exposure ClosedLoop::Impl::EyeExposure(const BodyAt& now, Eye eye) const {
  auto pose = [&](const BodyAt& b) { return eye == Eye::kDominant ? b.X_WE : b.X_WE_other; };
  const double t = t_;
  const double t_open = t - scene_.eye.exposure_s;
  render::Exposure exposure;
  exposure.X_WC_close = pose(now);
  exposure.close = SceneStateAt(t);
  if (scene_.eye.exposure_s > 0) {
    exposure.X_WC_open = pose(BodyAtTime(t_open));
    exposure.open = SceneStateAt(t_open);
    // Poses between open and close: a saccade's speed changes within one exposure.
    const int steps = scene_.eye.exposure_steps;
    for (int k = 1; k + 1 < steps; ++k) {
      const double tk = t_open + scene_.eye.exposure_s * k / (steps - 1);
      exposure.X_WC_inner.push_back(pose(BodyAtTime(tk)));
      exposure.inner.push_back(SceneStateAt(tk));
    }
  } else {
    exposure.X_WC_open = exposure.X_WC_close;
    exposure.open = exposure.close;
  }
  return exposure;
}

void ClosedLoop::Impl::RenderFrame(const BodyAt& now) {
  render::FrameRequest request;
  request.view = render::View::kEye;
  request.samples_per_pixel = scene_.eye.samples_per_pixel;
  request.adaptive_sampling = scene_.eye.adaptive_sampling;
  request.adaptive_threshold = static_cast<float>(scene_.eye.adaptive_threshold);
  request.frame_index = frame_index_;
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

// 4. Estimate: predict to t; the frame's measurement joins the visual delay line (perception.latency_s)
// and those due by t reach the tracker stamped with their own time, unless saccadic suppression took
// them; the tracker applies each there (or gates it out) and predicts to t again.
void ClosedLoop::Impl::Estimate(const perception::Detection& det, TickRecord* rec) {
  const double t = t_;
  tracker_.PredictTo(t);
  if (det.measurement) {
    in_flight_.push_back({*det.measurement, det.reason});
    measured_.push_back(*det.measurement);
    rec->meas_reason = MeasReason::kLatency;  // until it arrives
  } else {
    rec->meas_reason = internal::FromPerception(det.reason);
  }
  while (!in_flight_.empty() && in_flight_.front().m.t_s + scene_.perception.latency_s <= t + 1e-9) {
    const BallMeasurement m = in_flight_.front().m;
    const perception::Reason degraded = in_flight_.front().reason;
    in_flight_.pop_front();
    if (Suppressed(m.t_s)) {
      rec->meas_t_s = m.t_s;
      rec->meas_reason = MeasReason::kSuppressed;
      continue;
    }
    delivered_.push_back(m);
    const estimator::UpdateReport report = tracker_.Update(m);
    rec->meas_t_s = m.t_s;
    rec->nis = report.nis;
    if (report.used()) {
      rec->meas = true;
      ++measurements_;
    }
    // A measurement used but degraded by perception (cut, hidden, smeared: covariance inflated) says why.
    rec->meas_reason = rec->meas ? internal::FromPerception(degraded) : internal::FromOutcome(report.outcome);
    if (!caught_ && report.outcome == estimator::MeasurementOutcome::kRejected) ++flight_rejected_;
    if (!caught_ && report.outcome == estimator::MeasurementOutcome::kApplied) flight_nis_sum_ += report.nis, ++flight_nis_n_;
  }
  if (const auto& e = tracker_.estimate(); e && !(e->x.allFinite() && e->P.allFinite())) {
    Fail(t, "the estimate is not finite");
  }
}

// 5. Plan: gaze every tick, and at a motor program head and hand; the hand's decision every tick. Once
// the ball has met the hand (held or dropped) there is nothing left to plan; the loop only holds.
void ClosedLoop::Impl::Plan(const BodyAt& now) {
  if (judge_.decided() || failed()) return;
  const double t = t_;
  // Vergence aims at the estimated ball's depth along the dominant eye's line of sight.
  if (const auto& e = tracker_.estimate(); vergence_ && e) {
    const double depth = (e->p_W() - now.X_WE.translation()).dot(now.X_WE.linear().col(0));
    if (depth > 0) vergence_target_m_ = depth;
  }
  motor::HandContext ctx;
  ctx.t_s = t;
  ctx.estimate = &tracker_.estimate();
  ctx.X_WE = now.X_WE;
  ctx.shoulder_W = body_.ShoulderPosition_W(now.pose, side_);
  ctx.model = model_;
  if (const auto program = gaze_ctl_.Step(gaze_, t, tracker_.estimate(), now.X_WE.translation(), model_)) {
    const Eigen::Vector3d g_W = DirectionFromAzEl(program->gaze_destination.x(), program->gaze_destination.y());
    head_ctl_.OnProgram(head_, t, now.pose.X_WL[scenes::kTorso].linear().transpose() * g_W);
    ctx.gaze_destination_W = g_W;
    hand_ctl_.OnProgram(hand_, ctx);
  }
  hand_ctl_.Step(hand_, ctx);
}

// 6. Move: the report's steps, 10 ms over the catch-up saccade period (before pursuit, and while a
// saccade runs), 20 ms in pursuit; the palm target at t + dt solved by IK from the current posture,
// the head on its submovements. Nothing non-finite moves the body: the trial ends instead.
ClosedLoop::Impl::Next ClosedLoop::Impl::Move() {
  const double t = t_;
  const bool catching_up = !gaze_ctl_.PursuitBegun(gaze_, t) || gaze_ctl_.InSaccade(gaze_, t);
  Next n;
  n.dt = catching_up ? scene_.sim.dt_before_pursuit_s : scene_.sim.dt_pursuit_s;
  n.t_us = t_us_ + std::llround(n.dt * 1e6);
  n.t = n.t_us * 1e-6;
  n.q = q_;
  const Eigen::Vector2d q_head = head_ctl_.Angles(head_, n.t);
  n.q[scenes::kNeckYaw] = q_head.x();
  n.q[scenes::kNeckPitch] = q_head.y();
  motor::PalmTarget palm_target;
  palm_target.p_W = hand_ctl_.Target(hand_, n.t);
  palm_target.normal_W = hand_ctl_.PalmNormal(hand_, n.t);
  InjectFaults(t, &palm_target);
  if (!palm_target.p_W.allFinite() || (palm_target.normal_W && !palm_target.normal_W->allFinite())) {
    Fail(t, "the hand target is not finite");
  }
  if (!gaze_ctl_.Gaze(gaze_, n.t).allFinite() || !q_head.allFinite()) Fail(t, "the gaze or head is not finite");
  if (!failed()) {
    n.q = motor::SolveBodyIk(body_, n.q, side_, palm_target, ik_).q;
    if (!n.q.allFinite()) Fail(t, "the posture (IK) is not finite");
  }
  if (failed()) n.q = q_;
  return n;
}

// 7. Contact over [t, t + dt]: the palm moves linearly between the two postures; the judge scores it
// against the true ball.
void ClosedLoop::Impl::Contact(const BodyAt& now, const Next& next) {
  if (judge_.decided() || failed()) return;
  const double t = t_, dt = next.dt;
  const scenes::HumanoidPose pose_next = body_.ForwardKinematics(next.q);
  const Eigen::Vector3d palm_now = body_.PalmPosition_W(now.pose, side_);
  const Eigen::Vector3d palm_next = body_.PalmPosition_W(pose_next, side_);
  const Eigen::Vector3d n_now = body_.PalmNormal_W(now.pose, side_), n_next = body_.PalmNormal_W(pose_next, side_);
  const Eigen::Vector3d shoulder_now = body_.ShoulderPosition_W(now.pose, side_);
  const Eigen::Vector3d shoulder_next = body_.ShoulderPosition_W(pose_next, side_);
  constexpr int kSub = 20;
  for (int k = 0; k <= kSub; ++k) {
    const double a = static_cast<double>(k) / kSub, tk = t + a * dt;
    ContactSample c;
    c.t_s = tk;
    c.palm_W = (1 - a) * palm_now + a * palm_next;
    c.palm_normal_W = ((1 - a) * n_now + a * n_next).normalized();
    c.palm_v_W = (palm_next - palm_now) / dt;
    c.ball_W = flight_.PositionAt(tk);
    c.ball_v_W = flight_.VelocityAt(tk);
    c.shoulder_W = (1 - a) * shoulder_now + a * shoulder_next;
    c.grasp_closed_s = hand_.grasp_closed_s;
    if (judge_.Observe(c)) {
      if (judge_.outcome() == Outcome::kCaught) {
        caught_ = true;
        catch_t_ = tk;
        held_offset_ = judge_.held_offset_W();
      }
      return;
    }
  }
}

// 8. Log (truth is read here, for scoring only).
void ClosedLoop::Impl::Log(const BodyAt& now, const perception::Detection& det, TickRecord* r) {
  TickRecord& rec = *r;
  const double t = t_;
  const Eigen::Vector3d p_WEye = now.X_WE.translation();
  const Eigen::Vector3d palm_now = body_.PalmPosition_W(now.pose, side_);
  const auto& est = tracker_.estimate();
  rec.phase = gaze_ctl_.InSaccade(gaze_, t)      ? GazePhase::kSaccade
              : gaze_ctl_.PursuitBegun(gaze_, t) ? GazePhase::kPursuit
                                                 : GazePhase::kFixation;
  rec.hand_phase = caught_ && t >= catch_t_ ? HandPhase::kHolding : LoggedPhase(hand_.phase);
  rec.ball_W = BallAt(t);
  rec.ball_visible = BallVisible(t);
  if (est) {
    rec.has_estimate = true;
    rec.est_W = est->p_W();
    rec.est_sigma_m = est->PositionSigma();
    rec.est_error_m = (est->p_W() - rec.ball_W).norm();
    if (!caught_ || t < catch_t_) {
      Vector6d e;
      e << rec.ball_W - est->p_W(), flight_.VelocityAt(t) - est->v_W();
      const Eigen::LDLT<Matrix6d> ldlt(est->P);
      if (ldlt.info() == Eigen::Success) rec.nees = e.dot(ldlt.solve(e));
    }
  }
  const Eigen::Vector3d to_ball_E = now.X_WE.inverse() * rec.ball_W;
  rec.ball_ecc_deg = RadToDeg(AngleBetween(to_ball_E, Eigen::Vector3d::UnitX()));
  const Eigen::Vector2d ball_dir = AzElFromDirection(rec.ball_W - p_WEye);
  rec.ball_az_deg = RadToDeg(ball_dir.x());
  rec.ball_el_deg = RadToDeg(ball_dir.y());
  if (det.measurement && !caught_) {  // the range perception gave, against the truth at its instant
    const BallMeasurement& m = *det.measurement;
    const double truth = (BallAt(m.t_s) - m.X_WE.translation()).norm();
    range_sq_ += (m.z[2] - truth) * (m.z[2] - truth);
    size_range_sq_ += (size_range_m_ - truth) * (size_range_m_ - truth);
    range_z_sq_ += (m.z[2] - truth) * (m.z[2] - truth) / m.R(2, 2);
    ++range_n_;
  }
  rec.blob_area_px = det.area_px;
  if (det.area_px > 0) rec.blob_px = det.centre_px;
  const Eigen::Vector2d gaze = AzElFromDirection(now.X_WE.linear().col(0));
  rec.gaze_az_deg = RadToDeg(gaze.x());
  rec.gaze_el_deg = RadToDeg(gaze.y());
  rec.head_qz_deg = RadToDeg(q_[scenes::kNeckYaw]);
  rec.head_qy_deg = RadToDeg(q_[scenes::kNeckPitch]);
  rec.hand_W = palm_now;
  rec.hand_target_W = hand_ctl_.Target(hand_, t);
  if (!timeline_.empty() && t > timeline_.back().t_s) {
    rec.hand_speed_mps = (palm_now - timeline_.back().hand_W).norm() / (t - timeline_.back().t_s);
  }
  rec.palm_ball_m = (rec.ball_W - palm_now).norm();
  rec.decision_sigma_m = hand_.decision_variable_m;
  rec.grasp = hand_ctl_.Grasp(hand_, t);
  rec.palm_normal_W = body_.PalmNormal_W(now.pose, side_);
  rec.X_WL = now.pose.X_WL;
  timeline_.push_back(rec);
  ++frame_index_;
}

// Advance, and decide whether the trial is over: after_catch_s after the ball met the hand, when a free
// ball reaches the ground, or at duration_s; an untouched ball is then scored as missed, with its reason.
void ClosedLoop::Impl::Advance(const Next& next) {
  if (vergence_) {
    vergence_prev_m_ = vergence_->depth_m();
    vergence_->Step(vergence_target_m_, next.dt);
  }
  q_prev_ = q_;
  q_ = next.q;
  t_prev_ = t_;
  t_ = next.t;
  t_us_ = next.t_us;
  if (judge_.decided() && t_ > judge_.contact_time_s() + scene_.sim.after_catch_s) done_ = true;
  if (!caught_ && flight_.PositionAt(t_).z() <= scene_.ball.radius_m) done_ = true;
  if (t_ > scene_.duration_s + 1e-9) done_ = true;
  if (failed()) done_ = true;
  if (done_) {
    judge_.Finish();
    FitReference();
  }
}

bool ClosedLoop::Impl::Suppressed(double t) const {
  const auto& p = scene_.perception;
  const double open = t - scene_.eye.exposure_s;
  for (const auto& sac : gaze_.saccade_log) {
    if (open <= sac.end_s + p.suppression_after_s && t >= sac.onset_s - p.suppression_before_s) return true;
  }
  return false;
}

void ClosedLoop::Impl::Fail(double t, const std::string& what) {
  if (!numerical_failure_.empty()) return;
  char when[48];
  std::snprintf(when, sizeof when, " at t = %.3f s", t);
  numerical_failure_ = what + when;
}

void ClosedLoop::Impl::InjectFaults(double t, motor::PalmTarget* target) {
  if (!fault_ || t < fault_->second - 1e-9) return;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  switch (fault_->first) {
    case FaultStage::kHandTarget: target->p_W.x() = nan; break;
    case FaultStage::kGaze: gaze_.pursuit_velocity.x() = nan; break;
  }
  fault_.reset();
}

}  // namespace eyecatch::sim
