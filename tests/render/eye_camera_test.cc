#include "render/eye_camera.h"

#include <gtest/gtest.h>

#include "core/fisheye_camera.h"
#include "core/foveated_camera.h"
#include "core/units.h"
#include "scenes/scene_loader.h"

namespace eyecatch::render {
namespace {

TEST(EyeCamera, FollowsTheSceneKeys) {
  scenes::Scene scene = scenes::DefaultScene();
  const auto foveated = MakeEyeCamera(scene.eye);
  ASSERT_EQ(foveated->Describe().model, CameraKind::kFoveated);
  EXPECT_NEAR(foveated->Describe().Get("mar0_rad"), scene.eye.mar0_arcmin * kArcminToRad, 1e-15);
  EXPECT_NEAR(2 * foveated->HalfFieldOfView(), DegToRad(scene.eye.fov_deg), 1e-9);  // the loader derived MAR0
  for (const CameraKind model : {CameraKind::kPinhole, CameraKind::kFisheye}) {
    scene.eye.camera = model;
    scene.eye.width = 200, scene.eye.height = 150;
    const auto camera = MakeEyeCamera(scene.eye);
    EXPECT_EQ(camera->Describe().model, model);
    EXPECT_EQ(camera->width(), 200);
    EXPECT_EQ(camera->height(), 150);
    EXPECT_NEAR(2 * camera->HalfFieldOfView(), DegToRad(scene.eye.fov_deg), 1e-12) << ToString(model);
  }
}

TEST(EyeCamera, LookAtIsLevelAndAimed) {
  const Eigen::Vector3d from(2.2, -3.4, 2.0), to(1.6, 0.0, 1.3);
  const Eigen::Isometry3d X = LookAt(from, to);
  EXPECT_TRUE((X.linear().transpose() * X.linear()).isIdentity(1e-12));
  EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-12);
  EXPECT_LT((X.linear().col(0) - (to - from).normalized()).norm(), 1e-12);
  EXPECT_NEAR(X.linear().col(1).z(), 0.0, 1e-12);  // no roll: y stays horizontal
  EXPECT_GT(X.linear().col(2).z(), 0.0);           // z up
  EXPECT_TRUE(X.translation().isApprox(from));
  // Straight down: y falls back to the world's y.
  EXPECT_TRUE(LookAt(from, from - Eigen::Vector3d::UnitZ()).linear().col(1).isApprox(Eigen::Vector3d::UnitY()));
  // The third-person camera and pose come from third_person.*.
  const scenes::Scene scene = scenes::DefaultScene();
  EXPECT_EQ(ThirdPersonCamera(scene.third_person).width(), scene.third_person.width);
  EXPECT_TRUE(ThirdPersonPose(scene.third_person).translation().isApprox(scene.third_person.position));
}

}  // namespace
}  // namespace eyecatch::render
