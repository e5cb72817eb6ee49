// The ungated pooled search's last resort (Detect): the ball's evidence at a scale as a matched filter.
// A box that pools the chromaticity (LabelPooled) must be wider than the noise asks and narrower than
// the ball, which a small ball in dim light does not allow: a 9 x 9 box over a ball 5 pixels across
// mixes it into the sky. Here each pixel's linear colour p is unmixed against a local background g
// (the mean over the valid pixels of a (2r + 3)^2 box beside the disc),
//   a = w . p,   w = (c - (c . g^) g^) / (1 - (c . g^)^2)   (p = a c + beta g by least squares),
// the ball's radiance along its colour direction c beyond what the background explains: a background
// pixel gives E[a] = 0 with Var[a] = sum_ch w_ch^2 Var_ch(g) (SensorModel), a ball pixel a > 0. Summed
// over the (2r + 1)^2 box, z = sum a / sqrt(sum Var[a]) is the disc's evidence against that side. A
// ball stands out from all four sides (left, right, above, below: the boxes 2r + 2 away), the top of a
// wall against the sky from one only, so the least of the four decides; the pixels with z
// above DetectorOptions::matched_z (a look-elsewhere margin over the many places a box can sit) are
// labelled and measured as a pooled blob is, so the verdict (SNR, the ball's colour, the covariance) is
// the pooled measurement's own. A texture of one mean (brick, lawn) cancels against its own mean.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "perception/internal/detector_impl.h"

namespace eyecatch::perception {
namespace {

// Each pixel's ball radiance a = w . p against the background beside it (`side`: its offset) and
// Var[a] under the sensor's noise, summed over the (2r + 1)^2 box around every pixel.
void SideEvidence(const cv::Mat& raw, const cv::Mat& background, const std::vector<std::uint8_t>& valid,
                  const Eigen::Vector3f& c, const SensorModel& sensor, const int side[2], int r, cv::Mat* sum_a,
                  cv::Mat* sum_var) {
  thread_local cv::Mat a, var;
  const int width = raw.cols, height = raw.rows;
  // SensorModel::Variance with its constants taken out of the loop.
  const float inv_light = static_cast<float>(1.0 / sensor.light_level);
  const float read_var = static_cast<float>(sensor.Variance(0.0));
  a.create(height, width, CV_32F), var.create(height, width, CV_32F);
  for (int y = 0; y < height; ++y) {
    const float* p = raw.ptr<float>(y);
    const float* g = background.ptr<float>(std::clamp(y + side[1], 0, height - 1));
    float* ay = a.ptr<float>(y);
    float* vy = var.ptr<float>(y);
    for (int x = 0; x < width; ++x) {
      const int gi = std::clamp(x + side[0], 0, width - 1);
      const Eigen::Vector3f gx(g[3 * gi], g[3 * gi + 1], g[3 * gi + 2]);
      const float gn = gx.norm(), cg = gn > 0.0f ? c.dot(gx) / gn : 1.0f, det = 1.0f - cg * cg;
      ay[x] = vy[x] = 0.0f;
      if (!(det > 1e-4f) || !valid[static_cast<std::size_t>(y) * width + x]) continue;
      const Eigen::Vector3f wv = (c - cg * gx / gn) / det;
      ay[x] = wv.dot(Eigen::Vector3f(p[3 * x], p[3 * x + 1], p[3 * x + 2]));
      for (int ch = 0; ch < 3; ++ch) vy[x] += wv[ch] * wv[ch] * (std::max(0.0f, gx[ch]) * inv_light + read_var);
    }
  }
  const cv::Size box(2 * r + 1, 2 * r + 1);
  cv::boxFilter(a, *sum_a, -1, box, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  cv::boxFilter(var, *sum_var, -1, box, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
}

}  // namespace

internal::Components BallDetector::Impl::LabelMatched(const ImageView<const std::uint8_t>& rgb, const Window& w,
                                                      int r) const {
  thread_local cv::Mat raw, background, sum_a, sum_var;
  thread_local std::vector<std::uint8_t> valid, mask;
  thread_local std::vector<float> z2_min;  // the least over the four sides of (sum a)^2 / sum Var[a] (0: sum a not positive)
  PoolWindow(rgb, w, r + 1, &raw, &background);
  valid.resize(static_cast<std::size_t>(w.area()));
  for (int y = 0; y < w.height; ++y) {
    for (int x = 0; x < w.width; ++x) valid[static_cast<std::size_t>(y) * w.width + x] = At(w.x + x, w.y + y).solid_angle > 0.0f;
  }
  z2_min.assign(valid.size(), INFINITY);
  const Eigen::Vector3f c = o_.ball_color.normalized().cast<float>();
  const int d = 2 * r + 2;  // the background boxes' centres: beyond the disc, their near edge r + 1 away
  const int sides[4][2] = {{-d, 0}, {d, 0}, {0, -d}, {0, d}};
  for (const auto& side : sides) {
    SideEvidence(raw, background, valid, c, o_.sensor, side, r, &sum_a, &sum_var);
    for (int y = 0; y < w.height; ++y) {
      const float* s = sum_a.ptr<float>(y);
      const float* v = sum_var.ptr<float>(y);
      float* z2 = z2_min.data() + static_cast<std::size_t>(y) * w.width;
      for (int x = 0; x < w.width; ++x) z2[x] = std::min(z2[x], s[x] > 0.0f && v[x] > 0.0f ? s[x] * s[x] / v[x] : 0.0f);
    }
  }
  mask.assign(valid.size(), 0);
  int x0 = w.width, y0 = w.height, x1 = 0, y1 = 0;
  const float threshold = static_cast<float>(o_.matched_z * o_.matched_z);
  for (int y = 0; y < w.height; ++y) {
    for (int x = 0; x < w.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w.width + x;
      if (!(z2_min[i] > threshold)) continue;
      mask[i] = 255;
      x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1);
    }
  }
  const Window set = x1 > x0 ? Window{x0, y0, x1 - x0, y1 - y0} : Window{0, 0, 0, 0};
  return Label(internal::ClassifiedWindow{w, mask.data(), set});
}

}  // namespace eyecatch::perception
