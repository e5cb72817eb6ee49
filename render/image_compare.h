#pragma once
// Image comparison as OpenImageIO's idiff does it: a pixel channel fails when it differs by more than
// `fail` (on 0..1 values); the comparison fails when more than `fail_percent` of the pixels fail, or when
// any channel differs by more than `hard_fail`. Plus an amplified difference image for humans.

#include <string>

#include "core/image.h"

namespace eyecatch::render {

struct CompareOptions {
  double fail = 0.02;
  double fail_percent = 0.5;
  double hard_fail = 0.25;
};

struct CompareResult {
  bool ok = true;
  double mean_error = 0.0, rms_error = 0.0, max_error = 0.0, psnr = 0.0;
  long failing_pixels = 0;
  double failing_percent = 0.0;
  std::string why;  // empty when ok; otherwise what failed, in words
};

CompareResult CompareImages(const ImageRgb8& a, const ImageRgb8& b, const CompareOptions& options);
// |a - b| times `scale`, clamped, as an RGB image (sizes must match).
ImageRgb8 DifferenceImage(const ImageRgb8& a, const ImageRgb8& b, double scale);

}  // namespace eyecatch::render
