#include "render/internal/camera_path.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/rotation.h"

namespace eyecatch::render::internal {
namespace {

Eigen::Isometry3d Pose(double az, double el, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = RotationFromAzEl(az, el);
  X.translation() = p;
  return X;
}

TEST(CameraPath, FollowsTheSlerpBetweenKeyframes) {
  // A saccade-like path: uneven steps between three keyframes.
  const std::vector<Eigen::Isometry3d> keys = {Pose(0.0, 0.1, {0, 0, 1.6}), Pose(0.25, 0.12, {0.01, 0, 1.6}),
                                               Pose(0.3, 0.13, {0.02, 0.01, 1.61})};
  const CameraPath path(keys);
  ASSERT_TRUE(path.moving());
  std::vector<float> tau, dx, dy, dz;
  for (int i = 0; i < 200; ++i) {
    tau.push_back(static_cast<float>(i) / 200.0f);
    const Eigen::Vector3d d = DirectionFromAzEl(0.3 * std::sin(i * 0.7), 0.2 * std::cos(i * 1.3));
    dx.push_back(static_cast<float>(d.x())), dy.push_back(static_cast<float>(d.y())), dz.push_back(static_cast<float>(d.z()));
  }
  std::vector<float> ox(200), oy(200), oz(200), wx(200), wy(200), wz(200);
  path.ToWorld(tau, dx.data(), dy.data(), dz.data(), ox.data(), oy.data(), oz.data(), wx.data(), wy.data(), wz.data());
  for (int i = 0; i < 200; ++i) {
    const Eigen::Isometry3d X = path.PoseAt(tau[i]);
    const Eigen::Vector3d expected = X.linear() * Eigen::Vector3d(dx[i], dy[i], dz[i]);
    EXPECT_LT(AngleBetween(Eigen::Vector3d(wx[i], wy[i], wz[i]), expected), 1e-6) << i;
    EXPECT_LT((Eigen::Vector3d(ox[i], oy[i], oz[i]) - X.translation()).norm(), 1e-6);
  }
  // The keyframes themselves are met exactly (within float).
  EXPECT_TRUE(path.PoseAt(0.5).isApprox(keys[1], 1e-12));
  EXPECT_TRUE(path.PoseAt(1.0).isApprox(keys[2], 1e-12));
}

TEST(CameraPath, AStillPathIsOnePose) {
  const Eigen::Isometry3d X = Pose(0.4, -0.2, {1, 2, 3});
  const CameraPath path(std::vector<Eigen::Isometry3d>{X, X});
  EXPECT_FALSE(path.moving());
  const float tau[1] = {0.7f}, d[3] = {1.0f, 0.0f, 0.0f};
  float o[3], w[3];
  path.ToWorld(tau, &d[0], &d[1], &d[2], &o[0], &o[1], &o[2], &w[0], &w[1], &w[2]);
  EXPECT_LT(AngleBetween(Eigen::Vector3d(w[0], w[1], w[2]), X.linear().col(0)), 1e-7);
}

}  // namespace
}  // namespace eyecatch::render::internal
