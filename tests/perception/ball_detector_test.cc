// The detector on rendered images: its covariance honest over a seeded set of eccentricities, depths,
// shading, shadow and backgrounds; sub-pixel on the fovea; the gate; and the honest failures (hidden
// by the hand, cut by the border). Motion blur: motion_blur_test.cc.

#include "perception/ball_detector.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/eye_coordinates.h"
#include "core/foveated_camera.h"
#include "core/pinhole_camera.h"
#include "core/rotation.h"
#include "core/units.h"
#include "tests/perception/measurement_score.h"
#include "tests/perception/rendered_set.h"

namespace eyecatch::perception {
namespace {

using testing::OptionsFor;
using testing::Score;
using testing::ScoreOf;
using testing::TestWorld;

TEST(BallDetector, RenderedSetErrorsAreInsideThreeSigma) {
  // 150 frames, seed 4242 (the calibration used other seeds): eccentricities 0-50 degrees, depths
  // 0.5-8 m, the walls' bricks, the ground's checker and grain and the sky behind, the sun's shading,
  // a fifth on a pinhole camera and a sixth in the shadow of a grey sphere. 128x128 images: the
  // covariance is in local pixels, so the claim does not depend on the image size.
  testing::ShadowWorld world;
  const auto fov = FoveatedCamera::FromFieldOfView(128, 128, DegToRad(90), DegToRad(2.5));
  const auto pin = PinholeCamera::FromFieldOfView(128, 128, DegToRad(60));
  const DetectorOptions o = OptionsFor(world.scene);
  const BallDetector on_fov(fov, o), on_pin(pin, o);
  const auto set = testing::MakeRenderedSet(world, fov, pin, 150, 4242, 5, 6);
  ASSERT_EQ(set.size(), 150u);

  // The set is what the claim is about.
  double ecc_max = 0, ecc_min = 1, depth_min = 100, depth_max = 0;
  int pinhole = 0, shadowed = 0, dark = 0;
  for (const auto& s : set) {
    ecc_max = std::max(ecc_max, s.ecc_rad), ecc_min = std::min(ecc_min, s.ecc_rad);
    depth_min = std::min(depth_min, s.depth_m), depth_max = std::max(depth_max, s.depth_m);
    pinhole += s.pinhole;
    shadowed += s.shadowed;
    // In shadow: no ball pixel as bright as the sunlit ball's red (about 250 in sRGB).
    int brightest = 0;
    for (int y = 0; y < s.frame.rgb.height(); ++y) {
      for (int x = 0; x < s.frame.rgb.width(); ++x) {
        if (s.frame.ids.at(x, y) == static_cast<std::uint32_t>(render::ObjectId::kBall)) {
          brightest = std::max<int>(brightest, s.frame.rgb.at(x, y, 0));
        }
      }
    }
    dark += s.shadowed && brightest > 0 && brightest < 200;
  }
  EXPECT_GT(RadToDeg(ecc_max), 45.0);
  EXPECT_LT(RadToDeg(ecc_min), 3.0);
  EXPECT_LT(depth_min, 0.7);
  EXPECT_GT(depth_max, 6.0);
  EXPECT_GE(pinhole, 25);
  EXPECT_GE(shadowed, 20);
  EXPECT_GE(dark, 8);

  int measured = 0, dir_in = 0, depth_in = 0;
  double dir_sq = 0, depth_sq = 0;
  for (const auto& s : set) {
    const CameraModel& camera = s.pinhole ? static_cast<const CameraModel&>(pin) : fov;
    const Detection d = (s.pinhole ? on_pin : on_fov).Detect(s.frame.rgb.view(), {s.X_WE, 0.0, 0}, std::nullopt);
    // The ball's true area in pixels: its solid angle over a pixel's there.
    const Eigen::Vector2d uv = *camera.RayToPixel(s.p_E);
    const Eigen::Vector3d du = camera.PixelToRay(uv + Eigen::Vector2d(0.5, 0)) - camera.PixelToRay(uv - Eigen::Vector2d(0.5, 0));
    const Eigen::Vector3d dv = camera.PixelToRay(uv + Eigen::Vector2d(0, 0.5)) - camera.PixelToRay(uv - Eigen::Vector2d(0, 0.5));
    const double rho = std::asin(o.ball_radius_m / s.depth_m);
    const double true_area_px = 2 * kPi * (1 - std::cos(rho)) / du.cross(dv).norm();
    if (!d.measurement) {
      // Only a ball too small to be seen well is refused, and it says so.
      EXPECT_TRUE(d.reason == Reason::kTooSmall || d.reason == Reason::kNoBlob) << s.index << " " << ReasonName(d.reason);
      EXPECT_LT(true_area_px, 6.0) << s.index;
      continue;
    }
    ++measured;
    const Score sc = ScoreOf(*d.measurement, s.p_E);
    dir_in += sc.direction_md <= 3.0;
    depth_in += sc.depth_nd <= 3.0;
    dir_sq += sc.normalised.squaredNorm() / 2;
    depth_sq += sc.depth_norm * sc.depth_norm;
    if (sc.direction_md > 3.0 || sc.depth_nd > 3.0) {
      std::printf("outside 3 sigma: #%d %s ecc %.1f deg depth %.2f m: direction %.2f, depth %.2f\n", s.index,
                  s.pinhole ? "pinhole" : "foveated", RadToDeg(s.ecc_rad), s.depth_m, sc.direction_md, sc.depth_nd);
    }
  }
  const double dir_frac = static_cast<double>(dir_in) / measured, depth_frac = static_cast<double>(depth_in) / measured;
  const double dir_rms = std::sqrt(dir_sq / measured), depth_rms = std::sqrt(depth_sq / measured);
  std::printf("measured %d of %zu; inside 3 sigma: direction %.3f, depth %.3f; rms normalised error: direction %.2f, "
              "depth %.2f\n", measured, set.size(), dir_frac, depth_frac, dir_rms, depth_rms);
  EXPECT_GT(measured, 90);
  EXPECT_GE(dir_frac, 0.97);
  EXPECT_GE(depth_frac, 0.97);
  // Honest, not merely inflated: the typical normalised error is near one, not far below.
  EXPECT_GT(dir_rms, 0.5);
  EXPECT_GT(depth_rms, 0.5);
  EXPECT_LT(dir_rms, 1.5);
  EXPECT_LT(depth_rms, 1.5);
}

TEST(BallDetector, AFovealBallIsMeasuredToAThirdOfAFovealPixel) {
  // The default eye (256 x 256 over 90 degrees: a 3.45 arcmin centre pixel), the ball within a degree
  // of the visual axis at 0.5 to 8 m, before the walls, the ground and the sky.
  TestWorld world;
  const auto camera = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  const BallDetector detector(camera, OptionsFor(world.scene));
  int n = 0;
  double worst = 0.0;
  for (double depth : {0.5, 1.0, 2.0, 4.0, 8.0}) {
    for (double el_deg : {-10.0, 5.0, 20.0}) {
      // Towards the room's far corner, so that even 8 m away the ball is inside it.
      const Eigen::Isometry3d X_WE = world.Eye(DegToRad(26.0 - 3.0 * el_deg / 10), DegToRad(el_deg));
      const Eigen::Vector3d p_E = depth * DirectionFromAzEl(DegToRad(0.4 + 0.1 * depth), DegToRad(-0.3 * el_deg / 30));
      const Eigen::Vector3d p_W = X_WE * p_E;
      const auto frame = world.Render(camera, X_WE, p_W, n);
      ASSERT_GT(testing::VisibleFraction(camera, frame, p_E, world.scene.ball.radius_m), 0.99) << depth << " " << el_deg;
      const Detection d = detector.Detect(frame.rgb.view(), {X_WE, 0.0, 0}, std::nullopt);
      ASSERT_TRUE(d.measurement) << depth << " " << el_deg << " " << ReasonName(d.reason);
      EXPECT_EQ(d.reason, Reason::kNone);
      const Score sc = ScoreOf(*d.measurement, p_E);
      EXPECT_LT(sc.angle_rad, camera.mar0_rad() / 3) << depth << " " << el_deg;
      EXPECT_LT(sc.sigma_rad, camera.mar0_rad() / 3) << depth << " " << el_deg;  // and it knows it
      worst = std::max(worst, sc.angle_rad / camera.mar0_rad());
      ++n;
    }
  }
  std::printf("largest direction error of %d foveal balls: %.3f foveal pixels\n", n, worst);
  EXPECT_EQ(n, 15);
}

TEST(BallDetector, NoBallNoMeasurementWithAReason) {
  TestWorld world;
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(128, 128, DegToRad(60));
  const BallDetector detector(camera, OptionsFor(world.scene));
  const Eigen::Isometry3d X_WE = world.EyeLookingAt(Eigen::Vector3d(4, 0, 1.5));
  const auto frame = world.Render(camera, X_WE, Eigen::Vector3d(-30, 0, 1));  // behind the eye
  for (const auto& gate : {std::optional<Gate>(), std::optional<Gate>(Gate{{64, 64}, Eigen::Matrix2d::Identity() * 25, 5})}) {
    const Detection d = detector.Detect(frame.rgb.view(), {X_WE, 0.0, 0}, gate);
    EXPECT_FALSE(d.measurement.has_value());
    EXPECT_EQ(d.reason, Reason::kNoBlob);
    EXPECT_STREQ(ReasonName(d.reason), "no_blob");
  }
}

// A ball-coloured distractor 10 degrees from the ball, both at 3 m.
struct TwoBalls {
  static scenes::Scene MakeScene(const Eigen::Vector3d& p) {
    scenes::Scene s = scenes::DefaultScene();
    scenes::Distractor d;
    d.position = p;
    d.radius_m = s.ball.radius_m;
    d.color = s.ball.color;
    s.world.distractors.push_back(d);
    return s;
  }
  static Eigen::Vector3d Eye() { return TestWorld().EyePosition(); }
  Eigen::Vector3d ball = Eye() + 3.0 * DirectionFromAzEl(0.05, 0.05);
  Eigen::Vector3d distractor = Eye() + 3.0 * DirectionFromAzEl(0.05 + DegToRad(10), 0.05);
  TestWorld world{MakeScene(distractor)};
};

BallEstimate EstimateAt(const Eigen::Vector3d& p_W, double sigma_m) {
  BallEstimate e;
  e.x << p_W, Eigen::Vector3d::Zero();
  e.P = Matrix6d::Identity() * sigma_m * sigma_m;
  return e;
}

TEST(BallDetector, TheGateKeepsTheBallAndRefusesADistractor) {
  TwoBalls two;
  const auto camera = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  const BallDetector detector(camera, OptionsFor(two.world.scene));
  const double R = two.world.scene.ball.radius_m;
  for (const bool look_at_ball : {true, false}) {
    // The eye between the two, nearer one; the gate from an estimate 2 cm off with 5 cm sigma.
    const Eigen::Vector3d target = look_at_ball ? two.ball : two.distractor;
    const Eigen::Isometry3d X_WE = two.world.EyeLookingAt(0.7 * target + 0.3 * (two.ball + two.distractor - target));
    const auto frame = two.world.Render(camera, X_WE, two.ball);
    const Eigen::Vector3d offset(0.01, -0.015, 0.01);
    const auto gate_ball = PredictGate(EstimateAt(two.ball + offset, 0.05), X_WE, camera, R);
    const auto gate_other = PredictGate(EstimateAt(two.distractor + offset, 0.05), X_WE, camera, R);
    ASSERT_TRUE(gate_ball && gate_other);
    const Detection on_ball = detector.Detect(frame.rgb.view(), {X_WE, 0.0, 0}, gate_ball);
    const Detection on_other = detector.Detect(frame.rgb.view(), {X_WE, 0.0, 0}, gate_other);
    ASSERT_TRUE(on_ball.measurement && on_other.measurement);
    EXPECT_EQ(on_ball.blobs, 1);  // the window holds only the ball
    EXPECT_TRUE(on_ball.gated);
    EXPECT_LT(ScoreOf(*on_ball.measurement, X_WE.inverse() * two.ball).direction_md, 3.0);
    EXPECT_LT(ScoreOf(*on_other.measurement, X_WE.inverse() * two.distractor).direction_md, 3.0);
    // An estimate far from both: the gate is empty, the whole image has two blobs, neither is taken.
    const auto gate_none = PredictGate(EstimateAt(0.5 * (two.ball + two.distractor) + Eigen::Vector3d(0, 0, 0.3), 0.02),
                                       X_WE, camera, R);
    ASSERT_TRUE(gate_none);
    const Detection none = detector.Detect(frame.rgb.view(), {X_WE, 0.0, 0}, gate_none);
    EXPECT_FALSE(none.measurement);
    EXPECT_EQ(none.reason, Reason::kOutsideGate);
    EXPECT_EQ(none.blobs, 2);
    // No gate: the larger blob, which on the foveated retina is the one nearer the fovea.
    const Detection free = detector.Detect(frame.rgb.view(), {X_WE, 0.0, 0}, std::nullopt);
    ASSERT_TRUE(free.measurement);
    EXPECT_LT(ScoreOf(*free.measurement, X_WE.inverse() * target).direction_md, 3.0) << look_at_ball;
  }
}

TEST(BallDetector, GatedAndWholeImageSearchMeasureAlike) {
  TestWorld world;
  const auto camera = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  const BallDetector detector(camera, OptionsFor(world.scene));
  const Eigen::Vector3d ball = world.EyePosition() + 2.5 * DirectionFromAzEl(0.2, 0.0);
  const Eigen::Isometry3d X_WE = world.EyeLookingAt(ball + Eigen::Vector3d(0, 0.1, 0.05));
  const auto frame = world.Render(camera, X_WE, ball);
  const auto gate = PredictGate(EstimateAt(ball + Eigen::Vector3d(0.02, 0, 0), 0.03), X_WE, camera, 0.035);
  ASSERT_TRUE(gate);
  const Detection a = detector.Detect(frame.rgb.view(), {X_WE, 0.0, 0}, gate);
  const Detection b = detector.Detect(frame.rgb.view(), {X_WE, 0.0, 0}, std::nullopt);
  ASSERT_TRUE(a.measurement && b.measurement);
  EXPECT_EQ(a.measurement->z, b.measurement->z);  // the same pixels give the same numbers
  EXPECT_EQ(a.measurement->R, b.measurement->R);
}

TEST(BallDetector, ABallPartlyHiddenByTheHandIsToldFromPixels) {
  // The ball behind the right hand as the eye sees it, shifted sideways so that from none to all of
  // it shows (the truth's id image says how much), foveal and 10 degrees out. The detector knows
  // nothing of the hand: from the pixels alone it must say occluded and inflate, or give nothing.
  TestWorld world;
  const auto camera = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  const BallDetector detector(camera, OptionsFor(world.scene));
  const Eigen::Vector3d eye = world.EyePosition();
  const Eigen::Vector3d palm = world.body.PalmPosition_W(world.pose, scenes::Side::kRight);
  const Eigen::Vector3d ray = (palm - eye).normalized();
  const Eigen::Vector3d side = ray.cross(Eigen::Vector3d::UnitZ()).normalized();
  int hidden_frames = 0, told = 0, measured = 0;
  for (double behind : {0.3, 1.5}) {
    for (double off : {0.035, 0.045, 0.05, 0.055, 0.06, 0.065, 0.08}) {
      for (double gaze_deg : {0.0, 10.0}) {
        const Eigen::Vector3d ball = palm + behind * ray + off * (1 + behind / (palm - eye).norm()) * side;
        Eigen::Isometry3d X_WE = world.EyeLookingAt(ball);
        X_WE.linear() = Eigen::AngleAxisd(DegToRad(gaze_deg), Eigen::Vector3d::UnitZ()) * X_WE.linear();
        const auto frame = world.Render(camera, X_WE, ball);
        const Eigen::Vector3d p_E = X_WE.inverse() * ball;
        int cap_px = 0;
        const double seen = testing::VisibleFraction(camera, frame, p_E, world.scene.ball.radius_m, &cap_px);
        // The claim is about a resolved ball: a whole image radius of 8 local pixels or more. Below,
        // a missing arc is a handful of edge pixels (known limit: a half-hidden 5 px ball, 10 degrees
        // out, is taken as whole and its direction is off by up to 3.6 sigma).
        if (cap_px < kPi * 8 * 8) continue;
        // Ungated (detect) and gated as in the loop, where a ball predicted large is measured on bins
        // first (a ball half a metre away near the hand is the catch's last frames).
        for (const bool gated : {false, true}) {
          SCOPED_TRACE(gated ? "gated" : "ungated");
          const std::optional<Gate> gate =
              gated ? PredictGate(EstimateAt(ball, 0.01), X_WE, camera, world.scene.ball.radius_m) : std::nullopt;
          const Detection d = detector.Detect(frame.rgb.view(), {X_WE, 0.0, 0}, gate);
          if (seen > 0.97) {  // in the clear: a clean measurement
            ASSERT_TRUE(d.measurement);
            EXPECT_EQ(d.reason, Reason::kNone) << behind << " " << off << " " << gaze_deg;
            continue;
          }
          if (seen < 0.3) continue;  // a sliver: below what the claim is about
          // Mostly in the clear: either answer, but an honest one. Hidden by a tenth or more: told.
          const bool hidden = seen <= 0.9;
          hidden_frames += hidden;
          if (hidden) {
            EXPECT_EQ(d.reason, Reason::kOccluded) << behind << " " << off << " " << gaze_deg << " seen " << seen;
          }
          told += hidden && d.reason == Reason::kOccluded;
          if (!d.measurement) {
            EXPECT_LT(seen, 0.6) << behind << " " << off << " " << gaze_deg;  // refused only when half hidden
            continue;
          }
          measured += hidden;
          const Score sc = ScoreOf(*d.measurement, p_E);
          EXPECT_LT(sc.direction_md, 3.0) << behind << " " << off << " " << gaze_deg << " seen " << seen;
          EXPECT_LT(sc.depth_nd, 3.0) << behind << " " << off << " " << gaze_deg << " seen " << seen;
          if (hidden) {
            EXPECT_NEAR(d.visible_fraction, seen, 0.2) << behind << " " << off << " " << gaze_deg;
          }
        }
      }
    }
  }
  EXPECT_GE(hidden_frames, 12);
  EXPECT_EQ(told, hidden_frames);
  EXPECT_GE(measured, hidden_frames / 2);  // from half seen on, a measurement (inflated)
}

TEST(BallDetector, ABallCutByTheBorderIsMeasuredHonestlyOrNotAtAll) {
  TestWorld world;
  const auto camera = PinholeCamera::FromFieldOfView(128, 128, DegToRad(60));
  const BallDetector detector(camera, OptionsFor(world.scene));
  const Eigen::Isometry3d X_WE = world.Eye(0.1, 0.05);
  int cut = 0, none = 0;
  for (double frac : {0.96, 0.98, 1.0, 1.02, 1.04}) {
    // The ball's centre at this fraction of the way to the image's right edge, 1 m away.
    const Eigen::Vector3d p_E = DirectionFromAzEl(-std::atan(std::tan(camera.HalfFieldOfView()) * frac), 0.0);
    const auto frame = world.Render(camera, X_WE, X_WE * p_E);
    const Detection d = detector.Detect(frame.rgb.view(), {X_WE, 0.0, 0}, std::nullopt);
    EXPECT_EQ(d.reason, Reason::kAtBorder) << frac;
    ++cut;
    if (!d.measurement) {
      ++none;
      EXPECT_LT(d.inside_fraction, DetectorOptions{}.min_inside_fraction) << frac;
      continue;
    }
    const Score sc = ScoreOf(*d.measurement, p_E);
    EXPECT_LT(sc.direction_md, 3.0) << frac;
    EXPECT_LT(sc.depth_nd, 3.0) << frac;
  }
  EXPECT_GE(none, 2);
  EXPECT_LT(none, cut);
}

TEST(BallDetector, TheNeuralModelAddsTheReportsNoiseSeededByFrame) {
  TestWorld world;
  const auto camera = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  DetectorOptions image = OptionsFor(world.scene), neural = image;
  neural.noise_model = NoiseModel::kNeural;
  neural.neural.seed = 11;
  const BallDetector a(camera, image), b(camera, neural);
  const Eigen::Vector3d ball = world.EyePosition() + 3.0 * DirectionFromAzEl(0.1, 0.05);
  const Eigen::Isometry3d X_WE = world.EyeLookingAt(ball);
  const auto frame = world.Render(camera, X_WE, ball);
  const BallMeasurement m0 = *a.Detect(frame.rgb.view(), {X_WE, 0.0, 7}, std::nullopt).measurement;
  const BallMeasurement m1 = *b.Detect(frame.rgb.view(), {X_WE, 0.0, 7}, std::nullopt).measurement;
  const BallMeasurement m1_again = *b.Detect(frame.rgb.view(), {X_WE, 0.0, 7}, std::nullopt).measurement;
  const BallMeasurement m2 = *b.Detect(frame.rgb.view(), {X_WE, 0.0, 8}, std::nullopt).measurement;
  const Eigen::Matrix3d R_neural = NeuralNoise(neural.neural).Covariance(m0.z);
  EXPECT_EQ(m1.z, m1_again.z);  // the frame's noise, whoever asks
  EXPECT_NE(m1.z, m2.z);        // another frame, other noise
  EXPECT_TRUE(m1.R.isApprox(m0.R + R_neural, 1e-12));
  // Depth noise (5% of 3 m) far larger than spatial (1 arcmin): the drawn noise shows it.
  const Eigen::Vector3d n = m1.z - m0.z;
  EXPECT_LT(std::abs(n[1]), 5 * std::sqrt(R_neural(1, 1)));
  EXPECT_LT(std::abs(n[2]), 5 * std::sqrt(R_neural(2, 2)));
  EXPECT_GT(std::sqrt(R_neural(2, 2)) / 3.0, 100 * std::sqrt(R_neural(1, 1)));
}

}  // namespace
}  // namespace eyecatch::perception
