#include <string>
#include <utility>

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
  EXPECT_EQ(back.exposure_s, 0.0);
  EXPECT_FALSE(back.X_WE_open);  // a still frame carries no open pose
  // With an exposure, the eye's pose at shutter open too.
  m.exposure_s = 0.01;
  m.X_WE_open = Eigen::Translation3d(1.0 / 3.0, 2, 3) * Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 2, 3).normalized());
  const FrameMetadata open = FrameMetadata::FromAttributes(m.ToAttributes(), "x.png");
  EXPECT_EQ(open.exposure_s, 0.01);
  ASSERT_TRUE(open.X_WE_open);
  EXPECT_TRUE(open.X_WE_open->matrix() == m.X_WE_open->matrix());
}

TEST(FrameMetadata, BadExposureOrOpenPoseNamesTheKey) {
  FrameMetadata m;
  m.camera = PinholeCamera(8, 8, 8, 8, 3.5, 3.5).Describe();
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"eyecatch:exposure_s", "-0.01"},
                                   {"eyecatch:X_WE_open", "1 0 0 0 0 1 0 0 0 0 2 0"}}) {
    Attributes a = m.ToAttributes();
    a.push_back({key, value});
    for (auto it = a.begin(); it != a.end() - 1; ++it) {  // the bad value replaces the good one
      if (it->first == key) {
        a.erase(it);
        break;
      }
    }
    try {
      FrameMetadata::FromAttributes(a, "shots/b.png");
      ADD_FAILURE() << key;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "shots/b.png");
      EXPECT_EQ(e.key(), key);
    }
  }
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
