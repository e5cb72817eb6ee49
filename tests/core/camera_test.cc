#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "core/error.h"
#include "core/fisheye_camera.h"
#include "core/float_math.h"
#include "core/foveated_camera.h"
#include "core/pinhole_camera.h"
#include "core/rotation.h"
#include "core/units.h"

namespace eyecatch {
namespace {

// Pixel -> ray -> pixel over the whole image, on a sub-pixel grid.
void ExpectRoundTrip(const CameraModel& camera, double step) {
  double worst = 0.0;
  for (double v = -0.49; v < camera.height() - 0.5; v += step) {
    for (double u = -0.49; u < camera.width() - 0.5; u += step) {
      const Eigen::Vector2d uv(u, v);
      if (!camera.IsValidPixel(uv)) continue;
      const Eigen::Vector3d d = camera.PixelToRay(uv);
      ASSERT_NEAR(d.norm(), 1.0, 1e-12);
      const auto back = camera.RayToPixel(d);
      ASSERT_TRUE(back.has_value()) << u << " " << v;
      worst = std::max(worst, (*back - uv).norm());
    }
  }
  EXPECT_LT(worst, 1e-6);
}

// Ray -> pixel -> ray: the angle between the two rays.
void ExpectRayRoundTrip(const CameraModel& camera) {
  double worst = 0.0;
  const double half = camera.HalfFieldOfView();
  for (double az = -half; az <= half; az += half / 37) {
    for (double el = -half; el <= half; el += half / 41) {
      const Eigen::Vector3d d = DirectionFromAzEl(az, el);
      const auto uv = camera.RayToPixel(d);
      if (!uv) continue;
      worst = std::max(worst, AngleBetween(camera.PixelToRay(*uv), d));
    }
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(FoveatedCamera, RoundTripsOverTheWholeImage) {
  const auto camera = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  ExpectRoundTrip(camera, 0.37);
  ExpectRayRoundTrip(camera);
}

TEST(FoveatedCamera, FieldOfViewFixesMar0) {
  const auto camera = FoveatedCamera::FromFieldOfView(256, 200, DegToRad(90), DegToRad(2.5));
  EXPECT_NEAR(camera.HalfFieldOfView(), DegToRad(45), 1e-12);
  // MAR0 and fov fix the size, which reproduces MAR0 (to the rounding of the size).
  const int n = FoveatedCamera::SizeForFieldOfView(DegToRad(90), camera.mar0_rad(), DegToRad(2.5));
  EXPECT_EQ(n, 256);
}

TEST(FoveatedCamera, PixelSizeFollowsAcuity) {
  // MAR(e) = MAR0 (1 + e / E2): the radial derivative of eccentricity.
  const auto camera = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  const Eigen::Vector2d c = camera.centre();
  for (double r : {0.0, 10.0, 40.0, 100.0}) {
    const double e = camera.EccentricityAtRadius(r);
    const double mar = camera.mar0_rad() * (1.0 + e / camera.e2_rad());
    EXPECT_NEAR(camera.PixelAngularSize(c + Eigen::Vector2d(r, 0)), mar, 1e-12 * mar);
    const double h = 1e-4;
    const double numeric = (camera.EccentricityAtRadius(r + h) - camera.EccentricityAtRadius(std::max(0.0, r - h))) /
                           (r + h - std::max(0.0, r - h));
    EXPECT_NEAR(numeric, mar, 1e-5 * mar);
  }
  // The visual axis goes through the image centre; left in the eye is left in the image.
  EXPECT_NEAR((camera.PixelToRay(c) - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-15);
  EXPECT_GT(camera.PixelToRay(c + Eigen::Vector2d(-10, 0)).y(), 0.0);  // u smaller: left (+y)
  EXPECT_GT(camera.PixelToRay(c + Eigen::Vector2d(0, -10)).z(), 0.0);  // v smaller: up (+z)
}

TEST(PinholeCamera, RoundTripsOverTheWholeImage) {
  const auto camera = PinholeCamera::FromFieldOfView(320, 240, DegToRad(70));
  ExpectRoundTrip(camera, 0.53);
  ExpectRayRoundTrip(camera);
}

TEST(PinholeCamera, ProjectsLikeOpenCv) {
  // OpenCV: u = fx X/Z + cx in its camera frame (x right, y down, z forward).
  const PinholeCamera camera(640, 480, 500.0, 510.0, 320.5, 239.5);
  const Eigen::Vector3d p_C(0.3, -0.2, 2.0);
  const Eigen::Vector3d p_E(p_C.z(), -p_C.x(), -p_C.y());
  const auto uv = camera.RayToPixel(p_E);
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->x(), 500.0 * 0.3 / 2.0 + 320.5, 1e-9);
  EXPECT_NEAR(uv->y(), 510.0 * -0.2 / 2.0 + 239.5, 1e-9);
  EXPECT_FALSE(camera.RayToPixel(-p_E).has_value());  // behind the camera
}

// The single-precision batch (what the renderer traces) against the double model: the angle between
// the rays in units of the local pixel size, over the whole image on a sub-pixel grid.
void ExpectBatchMatches(const CameraModel& camera, double max_px) {
  std::vector<float> u, v;
  for (double y = -0.49; y < camera.height() - 0.5; y += 0.37) {
    for (double x = -0.49; x < camera.width() - 0.5; x += 0.41) {
      if (camera.IsValidPixel({x, y})) u.push_back(static_cast<float>(x)), v.push_back(static_cast<float>(y));
    }
  }
  std::vector<float> dx(u.size()), dy(u.size()), dz(u.size());
  camera.PixelsToRaysSoA(u, v, dx, dy, dz);
  double worst = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const Eigen::Vector2d uv(u[i], v[i]);  // the float coordinates exactly
    const Eigen::Vector3d d(dx[i], dy[i], dz[i]);
    ASSERT_NEAR(d.norm(), 1.0, 1e-6);
    worst = std::max(worst, AngleBetween(camera.PixelToRay(uv), d) / camera.PixelAngularSize(uv));
  }
  EXPECT_LT(worst, max_px);
  // The renderer's form: jittered samples around pixel centres, several per pixel.
  std::vector<float> cu, cv;
  for (int y = 0; y < camera.height(); y += 3) {
    for (int x = 0; x < camera.width(); x += 2) {
      if (camera.IsValidPixel({x - 0.5, y - 0.5}) && camera.IsValidPixel({x + 0.5, y + 0.5})) {
        cu.push_back(static_cast<float>(x)), cv.push_back(static_cast<float>(y));
      }
    }
  }
  const int n = static_cast<int>(cu.size()), samples = 3;
  std::vector<float> ju(n * samples), jv(n * samples);
  for (int k = 0; k < n * samples; ++k) {
    ju[k] = static_cast<float>(0.5 + 0.4999 * std::sin(1.7 * k));
    jv[k] = static_cast<float>(0.5 + 0.4999 * std::cos(2.3 * k));
  }
  std::vector<float> sx(n * samples), sy(n * samples), sz(n * samples);
  camera.PixelSamplesToRaysSoA(n, samples, cu.data(), cv.data(), ju.data(), jv.data(), sx.data(), sy.data(), sz.data());
  worst = 0.0;
  for (int j = 0; j < samples; ++j) {
    for (int i = 0; i < n; ++i) {
      const int k = j * n + i;
      const Eigen::Vector2d uv(cu[i] - 0.5f + ju[k], cv[i] - 0.5f + jv[k]);
      worst = std::max(worst, AngleBetween(camera.PixelToRay(uv), Eigen::Vector3d(sx[k], sy[k], sz[k])) /
                                  camera.PixelAngularSize(uv));
    }
  }
  EXPECT_LT(worst, max_px);
}

TEST(FoveatedCamera, FloatBatchMatchesTheModel) {
  ExpectBatchMatches(FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5)), 1e-4);
  ExpectBatchMatches(FoveatedCamera::FromFieldOfView(200, 120, DegToRad(160), DegToRad(1.0)), 1e-4);
}

TEST(PinholeCamera, FloatBatchMatchesTheModel) {
  ExpectBatchMatches(PinholeCamera(320, 240, 300.0, 310.0, 160.3, 118.7), 1e-4);
}

TEST(FisheyeCamera, FloatBatchMatchesTheModel) {
  ExpectBatchMatches(FisheyeCamera::FromFieldOfView(300, 200, DegToRad(300)), 1e-4);
}

TEST(FoveatedCamera, CornersBeyondHalfASphereAreInvalid) {
  // A wide field pushes the corners past 180 degrees of eccentricity.
  const auto wide = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(170), DegToRad(2.5));
  EXPECT_FALSE(wide.AllPixelsValid());
  EXPECT_FALSE(wide.IsValidPixel({0, 0}));
  EXPECT_TRUE(wide.IsValidPixel({0, 127.5}));
  EXPECT_TRUE(FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5)).AllPixelsValid());
}

TEST(FoveatedCamera, TwoOfSizeMar0AndFieldOfViewFixTheThird) {
  const double e2 = DegToRad(2.5), mar0 = 1.0 * kArcminToRad;
  // Size and MAR0 -> field of view; field of view and MAR0 -> size; size and field of view -> MAR0.
  const FoveatedCamera a(512, 512, mar0, e2);
  const double fov = 2 * a.HalfFieldOfView();
  EXPECT_EQ(FoveatedCamera::SizeForFieldOfView(fov, mar0, e2), 512);
  EXPECT_NEAR(FoveatedCamera::FromFieldOfView(512, 512, fov, e2).mar0_rad(), mar0, 1e-15);
  // The closed form: e(W/2) = E2 (exp(W/2 MAR0/E2) - 1).
  EXPECT_NEAR(fov / 2, e2 * std::expm1(256 * mar0 / e2), 1e-12);
}

TEST(FisheyeCamera, RoundTripsOverTheWholeImage) {
  const auto camera = FisheyeCamera::FromFieldOfView(300, 240, DegToRad(250));
  ExpectRoundTrip(camera, 0.43);
  ExpectRayRoundTrip(camera);
  EXPECT_NEAR(camera.HalfFieldOfView(), DegToRad(125), 1e-12);
  // Equidistant: the angle off the axis is proportional to the radius in pixels.
  const Eigen::Vector3d d = camera.PixelToRay({camera.cx() + 60.0, camera.cy()});
  EXPECT_NEAR(AngleBetween(d, Eigen::Vector3d::UnitX()), 60.0 / camera.fx(), 1e-12);
  EXPECT_TRUE(camera.AllPixelsValid());  // the corners are at 160 degrees
  // 300 degrees across a square image: the corners would see past the back.
  const auto wide = FisheyeCamera::FromFieldOfView(300, 300, DegToRad(300));
  EXPECT_FALSE(wide.AllPixelsValid());
  EXPECT_FALSE(wide.IsValidPixel({0, 0}));
  EXPECT_TRUE(wide.IsValidPixel({0, 149.5}));
}

// OpenCV's own projections of the same points: cv::projectPoints for the pinhole, cv::fisheye for
// the fisheye (its model with D = 0 is the equidistant one). OpenCV's camera frame: x right, y down,
// z forward; the eye frame: p_C = (-y_E, -z_E, x_E).
TEST(PinholeCamera, ProjectsLikeCvProjectPoints) {
  const PinholeCamera camera(640, 480, 512.5, 498.25, 321.7, 236.2);
  std::vector<cv::Point3d> p_C;
  for (double x = -1.2; x <= 1.2; x += 0.3) {
    for (double y = -0.9; y <= 0.9; y += 0.3) p_C.emplace_back(x, y, 1.5 + 0.1 * x * y);
  }
  const cv::Matx33d K(camera.fx(), 0, camera.cx(), 0, camera.fy(), camera.cy(), 0, 0, 1);
  std::vector<cv::Point2d> uv_cv;
  cv::projectPoints(p_C, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::noArray(), uv_cv);
  int n = 0;
  for (std::size_t i = 0; i < p_C.size(); ++i) {
    const auto uv = camera.RayToPixel({p_C[i].z, -p_C[i].x, -p_C[i].y});
    if (!uv) continue;
    ++n;
    EXPECT_NEAR(uv->x(), uv_cv[i].x, 0.01);
    EXPECT_NEAR(uv->y(), uv_cv[i].y, 0.01);
  }
  EXPECT_GT(n, 30);
}

TEST(FisheyeCamera, ProjectsLikeCvFisheyeWithoutDistortion) {
  const FisheyeCamera camera(600, 500, 180.0, 175.0, 300.5, 248.5);
  std::vector<cv::Point3d> p_C;
  for (double x = -2.0; x <= 2.0; x += 0.4) {
    for (double y = -2.0; y <= 2.0; y += 0.4) p_C.emplace_back(x, y, 1.0);
  }
  const cv::Matx33d K(camera.fx(), 0, camera.cx(), 0, camera.fy(), camera.cy(), 0, 0, 1);
  std::vector<cv::Point2d> uv_cv;
  cv::fisheye::projectPoints(p_C, uv_cv, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::Vec4d(0, 0, 0, 0));
  int n = 0;
  for (std::size_t i = 0; i < p_C.size(); ++i) {
    const auto uv = camera.RayToPixel({p_C[i].z, -p_C[i].x, -p_C[i].y});
    if (!uv) continue;
    ++n;
    EXPECT_NEAR(uv->x(), uv_cv[i].x, 0.01);
    EXPECT_NEAR(uv->y(), uv_cv[i].y, 0.01);
  }
  EXPECT_GT(n, 60);
}

TEST(FloatMath, ElementaryFunctionsToFloatPrecision) {
  double worst_sin = 0, worst_cos = 0, worst_exp = 0;
  for (double x = -7.0; x <= 7.0; x += 1e-4) {
    float s, c;
    fmath::SinCos(static_cast<float>(x), &s, &c);
    const double xf = static_cast<float>(x);
    worst_sin = std::max(worst_sin, std::abs(s - std::sin(xf)));
    worst_cos = std::max(worst_cos, std::abs(c - std::cos(xf)));
  }
  for (double x = -20.0; x <= 20.0; x += 1e-4) {
    const double xf = static_cast<float>(x);
    worst_exp = std::max(worst_exp, std::abs(fmath::Exp(static_cast<float>(x)) / std::exp(xf) - 1.0));
  }
  EXPECT_LT(worst_sin, 2e-7);
  EXPECT_LT(worst_cos, 2e-7);
  EXPECT_LT(worst_exp, 4e-7);
}

TEST(CameraDescription, RebuildsTheSameModel) {
  const auto camera = FoveatedCamera::FromFieldOfView(200, 180, DegToRad(100), DegToRad(2.0));
  const auto text = camera.Describe().ToString();
  const auto rebuilt = MakeCamera(CameraDescription::Parse(text));
  for (const Eigen::Vector2d& uv : {Eigen::Vector2d(3.25, 7.5), Eigen::Vector2d(150.0, 90.0)}) {
    EXPECT_EQ(rebuilt->PixelToRay(uv), camera.PixelToRay(uv));
  }
  const auto fisheye = FisheyeCamera::FromFieldOfView(120, 100, DegToRad(200));
  const auto rebuilt_fisheye = MakeCamera(CameraDescription::Parse(fisheye.Describe().ToString()));
  EXPECT_EQ(rebuilt_fisheye->PixelToRay({10.5, 20.25}), fisheye.PixelToRay({10.5, 20.25}));
  EXPECT_THROW(MakeCamera(CameraDescription::Parse("fisheye width=3")), InputError);
  EXPECT_THROW(MakeCamera(CameraDescription::Parse("orthographic width=3")), InputError);
  EXPECT_THROW(CameraDescription::Parse("foveated width=abc"), InputError);
  EXPECT_THROW(MakeCamera(CameraDescription::Parse("foveated width=10 height=10")), InputError);
}

}  // namespace
}  // namespace eyecatch
