// The ball-colour test: its table is conservative (checked over every 8-bit colour) and it holds over
// shading, not over the scene's other surfaces.

#include "perception/internal/chroma_classifier.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace eyecatch::perception::internal {
namespace {

double Linear(int v) {
  const double s = v / 255.0;
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}
int Srgb(double linear) {
  const double c = std::clamp(linear, 0.0, 1.0);
  const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
  return static_cast<int>(std::lround(255.0 * s));
}

// The definition, in double: chromaticity within the tolerance, brighter than the minimum.
bool Reference(const Eigen::Vector3d& ball, double tol, double min_sum, int r, int g, int b) {
  const Eigen::Vector3d p(Linear(r), Linear(g), Linear(b));
  if (!(p.sum() > min_sum)) return false;
  return (p / p.sum() - ball / ball.sum()).norm() < tol;
}

TEST(ChromaClassifier, AgreesWithTheDefinitionOnEveryColour) {
  const Eigen::Vector3d ball(1.0, 0.45, 0.05);
  const ChromaClassifier c(ball, 0.07, 0.01);
  long mismatches = 0, ball_coloured = 0;
  for (int r = 0; r < 256; ++r) {
    for (int g = 0; g < 256; ++g) {
      for (int b = 0; b < 256; ++b) {
        const std::uint8_t p[3] = {static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)};
        const bool got = c.IsBallColoured(p);
        ball_coloured += got;
        // The table may only rule out; float rounding may move a colour on the boundary itself.
        if (got != Reference(ball, 0.07, 0.01, r, g, b)) {
          const Eigen::Vector3d q(Linear(r), Linear(g), Linear(b));
          const double d = (q / q.sum() - ball / ball.sum()).norm();
          if (std::abs(d - 0.07) > 1e-5) ++mismatches;
        }
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(ball_coloured, 10000);
}

TEST(ChromaClassifier, HoldsOverShadingAndRefusesTheScenesOtherSurfaces) {
  const Eigen::Vector3d ball(1.0, 0.45, 0.05);
  const ChromaClassifier c(ball, 0.07, 0.01);
  auto is_ball = [&](const Eigen::Vector3d& linear) {
    const std::uint8_t p[3] = {static_cast<std::uint8_t>(Srgb(linear.x())), static_cast<std::uint8_t>(Srgb(linear.y())),
                               static_cast<std::uint8_t>(Srgb(linear.z()))};
    return c.IsBallColoured(p);
  };
  // Lambertian shading from the ambient floor (0.2) to full sun (0.95).
  for (double light = 0.15; light <= 0.96; light += 0.05) EXPECT_TRUE(is_ball(light * ball)) << light;
  // The sky, the walls, the ground, the shirt and the skin, lit or in shadow.
  for (const Eigen::Vector3d& albedo :
       {Eigen::Vector3d(0.70, 0.78, 0.90), Eigen::Vector3d(0.40, 0.30, 0.26), Eigen::Vector3d(0.50, 0.50, 0.48),
        Eigen::Vector3d(0.24, 0.27, 0.19), Eigen::Vector3d(0.18, 0.25, 0.45), Eigen::Vector3d(0.45, 0.38, 0.34)}) {
    for (double light : {0.2, 0.95}) EXPECT_FALSE(is_ball(light * albedo)) << albedo.transpose() << " " << light;
  }
}

TEST(ChromaClassifier, ClassifiesAWindowAndBoundsWhatItFound) {
  const ChromaClassifier c(Eigen::Vector3d(1.0, 0.45, 0.05), 0.07, 0.01);
  ImageRgb8 img(20, 10, 3, 100);
  img.at(7, 3, 0) = 250, img.at(7, 3, 1) = 175, img.at(7, 3, 2) = 60;
  img.at(12, 6, 0) = 250, img.at(12, 6, 1) = 175, img.at(12, 6, 2) = 60;
  std::vector<std::uint8_t> mask(16 * 8);
  const Window found = c.Classify(img.view(), {2, 1, 16, 8}, mask.data());
  EXPECT_EQ(found.x, 5);
  EXPECT_EQ(found.y, 2);
  EXPECT_EQ(found.width, 6);
  EXPECT_EQ(found.height, 4);
  EXPECT_EQ(mask[2 * 16 + 5], 255);
  EXPECT_EQ(std::count(mask.begin(), mask.end(), 255), 2);
  const Window none = c.Classify(img.view(), {0, 0, 5, 5}, mask.data());
  EXPECT_EQ(none.area(), 0);
}

}  // namespace
}  // namespace eyecatch::perception::internal
