#include <gtest/gtest.h>

#include "core/error.h"
#include "core/frame_metadata.h"
#include "core/pinhole_camera.h"

namespace eyecatch {
namespace {

TEST(FrameMetadata, RoundTripsExactly) {
  FrameMetadata m;
  m.camera = PinholeCamera(64, 48, 50.1, 50.2, 31.5, 23.5).Describe();
  m.X_WE = Eigen::Translation3d(1.0 / 3.0, 2, 3) * Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  m.t_s = 0.123456789012345;
  m.seed = 42;
  m.frame = 7;
  m.embree_isa = "avx2";
  const FrameMetadata back = FrameMetadata::FromAttributes(m.ToAttributes(), "x.png");
  EXPECT_EQ(back.camera.ToString(), m.camera.ToString());
  EXPECT_TRUE(back.X_WE.matrix() == m.X_WE.matrix());
  EXPECT_EQ(back.t_s, m.t_s);
  EXPECT_EQ(back.seed, 42u);
  EXPECT_EQ(back.frame, 7u);
}

TEST(FrameMetadata, MissingCameraNamesTheFileAndKey) {
  try {
    FrameMetadata::FromAttributes({}, "shots/a.png");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "shots/a.png");
    EXPECT_EQ(e.key(), "eyecatch:camera");
  }
  EXPECT_THROW(PoseFromString("1 0 0 0 0 1 0 0 0 0 2 0", "f", "k"), InputError);  // not a rotation
  EXPECT_THROW(PoseFromString("1 0 0", "f", "k"), InputError);
}

}  // namespace
}  // namespace eyecatch
