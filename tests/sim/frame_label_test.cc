// The label's mask (COCO RLE) and the centre's visibility, on AOVs drawn here: a ball seen through a
// pinhole, with and without an arm in front of its centre.

#include <cmath>

#include <gtest/gtest.h>

#include "core/camera_model.h"
#include "sim/frame_label.h"

namespace eyecatch::sim {
namespace {

constexpr std::uint32_t kBall = 1, kArm = 2;
constexpr int kW = 64, kH = 48;

// pycocotools' decode of an uncompressed RLE: runs over the column-major image, outside first.
Image<std::uint32_t> DecodeRle(const std::vector<std::uint32_t>& counts, int width, int height) {
  Image<std::uint32_t> mask(width, height, 1);
  std::size_t i = 0;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    for (std::uint32_t n = 0; n < counts[k]; ++n, ++i) {
      if (i < mask.size()) mask.at(static_cast<int>(i / height), static_cast<int>(i % height)) = k % 2;
    }
  }
  EXPECT_EQ(i, mask.size()) << "the runs must cover the image exactly";
  return mask;
}

class FrameLabelTest : public ::testing::Test {
 protected:
  FrameLabelTest()
      : camera_(MakeCamera(CameraDescription::Parse("pinhole width=64 height=48 fx=60 fy=60 cx=31.5 cy=23.5"))),
        ids_(kW, kH, 1),
        depth_(kW, kH, 1) {
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        depth_.at(x, y) = INFINITY;
        // The ball: the pixels whose centre ray enters its cone (off-centre, so the mask is not symmetric).
        const Eigen::Vector3d ray = camera_->PixelToRay({double(x), double(y)});
        if (ray.dot(p_E_.normalized()) >= std::cos(std::asin(kRadius / p_E_.norm()))) {
          ids_.at(x, y) = kBall, depth_.at(x, y) = static_cast<float>(p_E_.norm() - kRadius);
        }
      }
    }
  }
  FrameLabel Label() const { return LabelFrame(*camera_, Eigen::Isometry3d::Identity(), p_E_, kRadius, ids_, depth_, kBall); }
  // An arm at 1 m over the columns [x0, x1].
  void Arm(int x0, int x1) {
    for (int y = 0; y < kH; ++y) {
      for (int x = x0; x <= x1; ++x) ids_.at(x, y) = kArm, depth_.at(x, y) = 1.0f;
    }
  }

  static constexpr double kRadius = 0.1;
  const Eigen::Vector3d p_E_{2.0, -0.3, 0.15};  // right of and above the axis: u ~ 40.5, v ~ 19
  std::unique_ptr<CameraModel> camera_;
  Image<std::uint32_t> ids_;
  ImageF depth_;
};

TEST_F(FrameLabelTest, RleDecodesToExactlyTheBallPixels) {
  Arm(40, 40);  // cuts the ball in two: several runs per side
  const FrameLabel l = Label();
  ASSERT_EQ(l.mask_height, kH);
  ASSERT_EQ(l.mask_width, kW);
  const Image<std::uint32_t> mask = DecodeRle(l.mask_rle, kW, kH);
  int ones = 0, left = 0, right = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      ASSERT_EQ(mask.at(x, y), ids_.at(x, y) == kBall ? 1u : 0u) << x << "," << y;
      ones += mask.at(x, y);
      (x < 40 ? left : right) += x != 40 && mask.at(x, y);
    }
  }
  EXPECT_EQ(ones, l.visible_px);
  EXPECT_GT(left, 5);
  EXPECT_GT(right, 5);
}

TEST_F(FrameLabelTest, RleOfAnImageWithoutTheBallIsOneRun) {
  const std::vector<std::uint32_t> counts = MaskRle(Image<std::uint32_t>(kW, kH, 1), kBall);
  ASSERT_EQ(counts.size(), 1u);
  EXPECT_EQ(counts[0], static_cast<std::uint32_t>(kW * kH));
  Image<std::uint32_t> all(kW, kH, 1);
  for (std::size_t i = 0; i < all.size(); ++i) all.data()[i] = kBall;
  EXPECT_EQ(MaskRle(all, kBall), (std::vector<std::uint32_t>{0, static_cast<std::uint32_t>(kW * kH)}));
}

TEST_F(FrameLabelTest, ConePixelBoxIsTheBoxOfTheUnhiddenBallsPixels) {
  const double rho = std::asin(kRadius / p_E_.norm());
  const FrameLabel l = Label();  // no arm: the visible box is the whole ball's
  ASSERT_GT(l.visible_px, 20);
  const Eigen::Vector4d box = ConePixelBox(*camera_, p_E_, rho);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(box[k], l.visible_box[k]) << k;
  // A ball half off the left border: its box is clipped there, not where its limb would project.
  const Eigen::Vector3d p_left(2.0, 31.5 / 60 * 2.0, 0.0);  // the centre on the first column, u = 0
  const Eigen::Vector4d cut = ConePixelBox(*camera_, p_left, rho);
  EXPECT_EQ(cut[0], -0.5);
  EXPECT_GT(cut[2], 0.5);
  EXPECT_LT(cut[2], 5.0);
  EXPECT_EQ(ConePixelBox(*camera_, Eigen::Vector3d(1, 2, 0), rho), Eigen::Vector4d::Zero());  // off the image
}

TEST_F(FrameLabelTest, CentreIsVisibleUnlessSomethingNearerCoversItsPixel) {
  FrameLabel l = Label();
  ASSERT_TRUE(l.in_image);
  EXPECT_EQ(l.centre_visibility, 2);
  const int cx = static_cast<int>(std::lround(l.centre_px.x()));
  Arm(cx - 1, cx + 1);
  l = Label();
  EXPECT_EQ(l.centre_visibility, 1);
  EXPECT_GT(l.visible_px, 0);  // the rest of the ball is still seen
}

TEST_F(FrameLabelTest, CentreOfABallSmallerThanItsPixelIsVisibleAgainstTheBackground) {
  // No ball pixel at all under the centre, but only sky (at infinity) there: nothing hides it.
  for (std::size_t i = 0; i < ids_.size(); ++i) ids_.data()[i] = 0, depth_.data()[i] = INFINITY;
  EXPECT_EQ(Label().centre_visibility, 2);
}

TEST_F(FrameLabelTest, CentreOutsideTheImageHasVisibilityZero) {
  const FrameLabel l =
      LabelFrame(*camera_, Eigen::Isometry3d::Identity(), Eigen::Vector3d(1.0, 2.0, 0.0), kRadius, ids_, depth_, kBall);
  EXPECT_FALSE(l.in_image);
  EXPECT_EQ(l.centre_visibility, 0);
}

}  // namespace
}  // namespace eyecatch::sim
