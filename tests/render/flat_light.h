#pragma once
// Render tests' helpers for flat light: every surface its albedo (no sun), so a pixel's linear colour
// is a mix of the shapes it sees, and the ball's coverage of each pixel follows from the image.

#include <algorithm>

#include <Eigen/Dense>

#include "core/image.h"
#include "render/internal/srgb.h"
#include "scenes/scene_loader.h"

namespace eyecatch::testing {

// A pixel's linear RGB.
inline Eigen::Vector3d Linear(const ImageRgb8& im, int x, int y) {
  return {render::internal::Srgb8ToLinear(im.at(x, y, 0)), render::internal::Srgb8ToLinear(im.at(x, y, 1)),
          render::internal::Srgb8ToLinear(im.at(x, y, 2))};
}

// The ball's coverage of each pixel, from the colour image: with the sun off and ambient 1 the ball
// is flat (its albedo), so a pixel is alpha ball + (1 - alpha) background, with the background from
// the same frame rendered without the ball.
struct Coverage {
  double mass = 0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
};
inline Coverage BallCoverage(const ImageRgb8& with, const ImageRgb8& without, const Eigen::Vector3d& ball_colour) {
  Coverage c;
  Eigen::Vector2d s1 = Eigen::Vector2d::Zero();
  Eigen::Matrix2d s2 = Eigen::Matrix2d::Zero();
  for (int y = 0; y < with.height(); ++y) {
    for (int x = 0; x < with.width(); ++x) {
      const Eigen::Vector3d b = Linear(without, x, y), d = ball_colour - b;
      const double alpha = std::clamp((Linear(with, x, y) - b).dot(d) / d.squaredNorm(), 0.0, 1.0);
      if (alpha < 0.01) continue;
      const Eigen::Vector2d p(x, y);
      c.mass += alpha;
      s1 += alpha * p;
      s2 += alpha * p * p.transpose();
    }
  }
  c.mean = s1 / c.mass;
  c.cov = s2 / c.mass - c.mean * c.mean.transpose();
  return c;
}

// A scene whose light makes every surface its flat albedo.
inline scenes::Scene FlatLight() {
  scenes::Scene s = scenes::DefaultScene();
  s.light.sun_intensity = 0.0;
  s.light.ambient = 1.0;
  return s;
}

}  // namespace eyecatch::testing
