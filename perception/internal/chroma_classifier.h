#pragma once
// Which pixels are ball-coloured: the linear chromaticity rgb / (r + g + b) within `tolerance` of the
// ball's (shading and shadow scale a Lambertian ball's radiance, not its chromaticity). Pixels darker
// than `min_brightness` (sum of linear RGB) are never ball-coloured.
//
// Speed: a table over the sRGB cube quantised to 32^3 cells (a bit per cell: 32 bits of blue per
// red-green cell, 4 KB, so it stays in L1) rules most pixels out with one load. A
// cell is ruled out only when no colour in it can pass: the chromaticity of any colour in the cell's
// linear box [lo, hi] lies in the box  r / sum in [r_lo / (r_lo + g_hi + b_hi), r_hi / (r_hi + g_lo +
// b_lo)] (and so on for g and b), whose distance from the ball's chromaticity bounds the pixel's from
// below. The other pixels get the exact test.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/image.h"

namespace eyecatch::perception::internal {

struct Window {
  int x = 0, y = 0, width = 0, height = 0;
  int area() const { return width * height; }
};

class ChromaClassifier {
 public:
  ChromaClassifier(const Eigen::Vector3d& ball_color, double tolerance, double min_brightness);

  // mask (window-sized, row-major, 0 or 255) of the ball-coloured pixels of the window; returns their
  // bounding box in the window's coordinates (empty when there are none).
  Window Classify(const ImageView<const std::uint8_t>& rgb, const Window& window, std::uint8_t* mask) const;
  bool IsBallColoured(const std::uint8_t* srgb) const;

  // Linear value of an sRGB byte.
  float Linear(std::uint8_t v) const { return linear_[v]; }
  const std::array<float, 256>& linear_table() const { return linear_; }
  // The ball's colour as a unit direction in linear RGB.
  const Eigen::Vector3f& ball_direction() const { return direction_; }

 private:
  bool Exact(float r, float g, float b) const;

  std::array<float, 256> linear_;
  Eigen::Vector3f chroma_, direction_;
  float tol2_, min_sum_;
  std::array<std::uint32_t, 32 * 32> maybe_{};  // bit b of [r * 32 + g]: some colour in the cell may pass
};

}  // namespace eyecatch::perception::internal
