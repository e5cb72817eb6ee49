// Detection per 256x256 eye frame, gated and full, beside a bare cv::inRange over the same frame (the
// baseline measured in the same run: report ratios to it). Frames are rendered once by the real
// renderer from the default world: the ball at 4 m near the fovea (pursuit, r ~ 8 px), at 0.8 m
// (r ~ 45 px, just before the catch; gated, it is measured on 4 x 4 bins: beside it the same on every
// pixel, as before binning), 20 degrees out (r ~ 1.5 px, before the first saccade) and at 4 m again
// over a 10 ms exposure, crossing at 8 m/s (the swept-cap streak fit, beside the still one), and over
// 20 ms at 16 m/s (a faint streak, which the colour test does not find). In dim
// light (40 e- at white, 3 e- read noise) on a 128 px fisheye, a ball 1 m away 25 degrees above the
// gaze (r ~ 2.5 px), searched without a gate: the pooled boxes miss it and the matched search at its
// scale measures it (beside it the pooled search alone, which fails: the fallback's cost).
//
//   build/release/bin/perception_bench --benchmark_repetitions=8 --benchmark_enable_random_interleaving=true
// (on a shared machine, compare the least time of each against BM_InRange's).

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include <map>
#include <memory>

#include "core/fisheye_camera.h"
#include "core/foveated_camera.h"
#include "core/rotation.h"
#include "core/units.h"
#include "perception/ball_detector.h"
#include "render/eye_renderer.h"
#include "scenes/humanoid.h"
#include "scenes/scene_loader.h"

namespace eyecatch {
namespace {

struct Setup {
  scenes::Scene scene = scenes::DefaultScene();
  scenes::Humanoid body{scene.character};
  FoveatedCamera camera = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  perception::BallDetector detector{camera, Options()};
  perception::BallDetector unbinned{camera, Unbinned()};  // the previous version: every ball on pixels
  perception::BallDetector swept{camera, SweptFit()};     // the streak from the swept cap
  perception::BallDetector faint{camera, FaintStreaks()};  // perception.faint_streaks on
  struct Case {
    render::Frame frame;
    Eigen::Isometry3d X_WE;
    BallEstimate estimate;  // what the tracker would predict: the truth with a typical covariance
    double exposure_s = 0.0;
  };
  std::map<int, Case> cases;

  perception::DetectorOptions Options() const {
    perception::DetectorOptions o;
    o.ball_color = scene.ball.color;
    o.ball_radius_m = scene.ball.radius_m;
    return o;
  }

  perception::DetectorOptions SweptFit() const {
    perception::DetectorOptions o = Options();
    o.streak_fit = true;
    return o;
  }

  perception::DetectorOptions FaintStreaks() const {
    perception::DetectorOptions o = Options();
    o.faint_streaks = true;
    return o;
  }

  perception::DetectorOptions Unbinned() const {
    perception::DetectorOptions o = Options();
    o.binned_radius_px = 0.0;
    return o;
  }

  Setup() {
    render::Renderer renderer(scene, body);
    const scenes::HumanoidPose pose = body.ForwardKinematics(body.rest());
    const Eigen::Vector3d eye = pose.X_WL[scenes::kHead] * body.X_HE0().translation();
    const struct {
      int id;
      double range, ecc_deg, exposure_s, speed_mps;
    } kinds[] = {{0, 4.0, 0.5, 0.0, 0.0},
                 {1, 0.8, 0.5, 0.0, 0.0},
                 {2, 4.0, 20.0, 0.0, 0.0},
                 {3, 4.0, 0.5, 0.01, 8.0},
                 {4, 4.0, 0.5, 0.02, 16.0}};
    for (const auto& k : kinds) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = eye;
      X.linear() = RotationFromAzEl(DegToRad(5), DegToRad(5));
      const Eigen::Vector3d p_E(std::cos(DegToRad(k.ecc_deg)), std::sin(DegToRad(k.ecc_deg)), 0.0);
      const Eigen::Vector3d p_W = X * (k.range * p_E);
      render::FrameRequest r;
      Case c;
      render::Exposure ex = render::Exposure::Still(X, {p_W, true, pose.X_WL});
      // With an exposure the ball crosses the line of sight: at 8 m/s over 10 ms a streak of about a
      // diameter, at 16 m/s over 20 ms of about four (a faint streak: no pixel keeps the ball's colour).
      ex.open.p_WBall = p_W - k.exposure_s * (X.linear() * Eigen::Vector3d(0.0, k.speed_mps, 0.0));
      c.frame = renderer.Render(camera, ex, r);
      c.X_WE = X;
      c.exposure_s = k.exposure_s;
      c.estimate.x << p_W + Eigen::Vector3d(0.01, -0.01, 0.01), Eigen::Vector3d(-3, 0, 1);
      c.estimate.P = Matrix6d::Identity() * 1e-4;
      cases[k.id] = std::move(c);
    }
  }
};

Setup& Get() {
  static Setup s;
  return s;
}

// The dim small ball (see the top): its own world, camera and detectors.
struct DimSetup {
  scenes::Scene scene = [] {
    scenes::Scene s = scenes::DefaultScene();
    s.eye.light_level = 40.0, s.eye.read_noise_e = 3.0;
    return s;
  }();
  scenes::Humanoid body{scene.character};
  FisheyeCamera camera = FisheyeCamera::FromFieldOfView(128, 128, DegToRad(90));
  perception::BallDetector matched{camera, Options(5.0)}, pooled{camera, Options(0.0)};
  render::Frame frame;
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();

  perception::DetectorOptions Options(double matched_z) const {
    perception::DetectorOptions o;
    o.ball_color = scene.ball.color;
    o.ball_radius_m = scene.ball.radius_m;
    o.sensor = {scene.eye.light_level, scene.eye.read_noise_e};
    o.matched_z = matched_z;
    return o;
  }
  DimSetup() {
    render::Renderer renderer(scene, body);
    const scenes::HumanoidPose pose = body.ForwardKinematics(body.rest());
    X_WE.translation() = pose.X_WL[scenes::kHead] * body.X_HE0().translation();
    X_WE.linear() = RotationFromAzEl(DegToRad(-10), DegToRad(-5));
    const Eigen::Vector3d p_W = X_WE * Eigen::Vector3d(std::cos(DegToRad(25)), 0.0, std::sin(DegToRad(25)));
    frame = renderer.Render(camera, render::Exposure::Still(X_WE, {p_W, true, pose.X_WL}), render::FrameRequest{});
  }
};

void DetectDim(benchmark::State& state, bool matched) {
  static DimSetup s;
  const perception::BallDetector& detector = matched ? s.matched : s.pooled;
  perception::Detection d;
  for (auto _ : state) {
    d = detector.Detect(s.frame.rgb.view(), {s.X_WE, 0.0, 0}, std::nullopt);
    benchmark::DoNotOptimize(d);
  }
  if (matched && !d.measurement) state.SkipWithError(perception::ReasonName(d.reason));
  if (!matched && d.measurement) state.SkipWithError("the pooled search measured it: not the fallback's case");
  state.counters["radius_px"] = d.radius_px;
}
void BM_DetectFull_Dim40_Fisheye128_SmallBall(benchmark::State& s) { DetectDim(s, true); }
void BM_DetectFull_Dim40_Fisheye128_SmallBall_PooledOnly(benchmark::State& s) { DetectDim(s, false); }
BENCHMARK(BM_DetectFull_Dim40_Fisheye128_SmallBall);
BENCHMARK(BM_DetectFull_Dim40_Fisheye128_SmallBall_PooledOnly);

// The baseline: one OpenCV pass over the frame (a box test on its three channels).
void BM_InRange(benchmark::State& state) {
  const auto& f = Get().cases.at(0).frame.rgb;
  const cv::Mat rgb(f.height(), f.width(), CV_8UC3, const_cast<std::uint8_t*>(f.data()));
  cv::Mat mask;
  for (auto _ : state) {
    cv::inRange(rgb, cv::Scalar(150, 60, 0), cv::Scalar(255, 200, 90), mask);
    benchmark::DoNotOptimize(mask.data);
  }
}
BENCHMARK(BM_InRange);

void Detect(benchmark::State& state, int id, bool gated, bool binned = true, bool swept = false, bool faint = false) {
  Setup& s = Get();
  const perception::BallDetector& detector = faint ? s.faint : swept ? s.swept : binned ? s.detector : s.unbinned;
  const auto& c = s.cases.at(id);
  std::optional<perception::Gate> gate;
  if (gated) gate = perception::PredictGate(c.estimate, c.X_WE, s.camera, s.scene.ball.radius_m);
  if (gated && !gate) state.SkipWithError("no gate");
  perception::Detection d;
  for (auto _ : state) {
    d = c.exposure_s > 0 ? detector.Detect(c.frame.rgb.view(), {c.X_WE, 0.0, 0, c.exposure_s, c.X_WE}, gate)
                         : detector.Detect(c.frame.rgb.view(), {c.X_WE, 0.0, 0}, gate);
    benchmark::DoNotOptimize(d);
  }
  if (!d.measurement) state.SkipWithError(perception::ReasonName(d.reason));
  state.counters["area_px"] = d.area_px;
  state.counters["binning"] = d.binning;
  if (d.streak) state.counters["streak_px"] = d.streak->length_rad / d.pixel_rad;
}

void BM_DetectGated_Fovea4m(benchmark::State& s) { Detect(s, 0, true); }
void BM_DetectFull_Fovea4m(benchmark::State& s) { Detect(s, 0, false); }
void BM_DetectGated_Fovea80cm(benchmark::State& s) { Detect(s, 1, true); }
void BM_DetectGated_Fovea80cm_Unbinned(benchmark::State& s) { Detect(s, 1, true, false); }
void BM_DetectFull_Fovea80cm(benchmark::State& s) { Detect(s, 1, false); }
void BM_DetectGated_Periphery20deg(benchmark::State& s) { Detect(s, 2, true); }
void BM_DetectFull_Periphery20deg(benchmark::State& s) { Detect(s, 2, false); }
// The ball at 4 m streaking over a 10 ms exposure: the streak from the moments, and from the swept
// cap's fit on top (beside the still Fovea4m).
void BM_DetectGated_Fovea4m_Streak10ms(benchmark::State& s) { Detect(s, 3, true); }
void BM_DetectGated_Fovea4m_Streak10ms_SweptFit(benchmark::State& s) { Detect(s, 3, true, true, true); }
BENCHMARK(BM_DetectGated_Fovea4m);
BENCHMARK(BM_DetectFull_Fovea4m);
BENCHMARK(BM_DetectGated_Fovea80cm);
BENCHMARK(BM_DetectGated_Fovea80cm_Unbinned);
BENCHMARK(BM_DetectFull_Fovea80cm);
BENCHMARK(BM_DetectGated_Periphery20deg);
BENCHMARK(BM_DetectFull_Periphery20deg);
// The ball at 4 m streaking four diameters over 20 ms: found and measured by the faint-streak search
// (perception/faint_streak.cc, perception.faint_streaks), after the colour test found nothing.
void BM_DetectGated_Fovea4m_FaintStreak20ms(benchmark::State& s) { Detect(s, 4, true, true, false, true); }
void BM_DetectFull_Fovea4m_FaintStreak20ms(benchmark::State& s) { Detect(s, 4, false, true, false, true); }
BENCHMARK(BM_DetectGated_Fovea4m_Streak10ms);
BENCHMARK(BM_DetectGated_Fovea4m_FaintStreak20ms);
BENCHMARK(BM_DetectFull_Fovea4m_FaintStreak20ms);
BENCHMARK(BM_DetectGated_Fovea4m_Streak10ms_SweptFit);

}  // namespace
}  // namespace eyecatch
