#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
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

TEST(CameraDescription, RebuildsTheSameModel) {
  const auto camera = FoveatedCamera::FromFieldOfView(200, 180, DegToRad(100), DegToRad(2.0));
  const auto text = camera.Describe().ToString();
  const auto rebuilt = MakeCamera(CameraDescription::Parse(text));
  for (const Eigen::Vector2d& uv : {Eigen::Vector2d(3.25, 7.5), Eigen::Vector2d(150.0, 90.0)}) {
    EXPECT_EQ(rebuilt->PixelToRay(uv), camera.PixelToRay(uv));
  }
  EXPECT_THROW(MakeCamera(CameraDescription::Parse("fisheye width=3")), InputError);
  EXPECT_THROW(CameraDescription::Parse("foveated width=abc"), InputError);
  EXPECT_THROW(MakeCamera(CameraDescription::Parse("foveated width=10 height=10")), InputError);
}

}  // namespace
}  // namespace eyecatch
