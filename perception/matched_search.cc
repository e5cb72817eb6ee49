// The ungated pooled search's last resort (Detect): the ball's evidence at a scale as a matched filter.
// A box that pools the chromaticity (LabelPooled) must be wider than the noise asks and narrower than
// the ball, which a small ball in dim light does not allow: a 9 x 9 box over a ball 5 pixels across
// mixes it into the sky. Here each pixel's linear colour p is unmixed against a local background g
// (the mean over the valid pixels of a (2r + 3)^2 box beside the disc), weighted by the channels'
// noise W = Sigma(g)^-1 (SensorModel),
//   p = a c + beta g,   [a, beta] = (A^T W A)^-1 A^T W p,   A = [c g],   alpha = 1 - beta:
// a, the ball's radiance along its colour direction c beyond what the background explains, and
// alpha, how much of the background it hides; a background pixel gives E[a] = E[alpha] = 0 with
// Cov[a, beta] = (A^T W A)^-1, a ball pixel a > 0 and alpha > 0. Summed over the (2r + 1)^2 box, the
// disc's evidence against that side is the chi-square (2 dof) of [sum a, sum alpha] under their summed
// covariance, where sum a is at least DetectorOptions::matched_colour_z of its sigmas (the ball's
// colour must show: a patch merely darker than its surround hides background too), else 0. Against a
// bright sky most of a small ball's evidence is the light it hides, which a alone leaves out. A ball
// stands out from all four sides (left, right, above, below: the boxes 2r + 2 away), the top of a wall
// against the sky from one only, so the least of the four decides; the pixels whose evidence is above
// DetectorOptions::matched_z squared (a look-elsewhere margin over the many places a box can sit) are
// labelled, and the blob with the strongest disc is measured as a pooled blob is, so the verdict
// (SNR, the ball's colour, the covariance) is the pooled measurement's own. A texture of one mean
// (brick, lawn) cancels against its own mean.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "perception/internal/detector_impl.h"

namespace eyecatch::perception {
namespace {

// The box sums, about every pixel, of each pixel's unmixing against the background beside it
// (`side`: its offset) and of its covariance under the sensor's noise.
struct SideSums {
  cv::Mat a, alpha, var_a, cov_a_alpha, var_alpha;
};

// Each pixel p unmixed into the ball's colour direction c and the background g beside it, weighted by
// the channels' noise W = Sigma(g)^-1: p = a c + beta g, [a, beta] = (A^T W A)^-1 A^T W p, A = [c g],
// alpha = 1 - beta, Cov[a, beta] = (A^T W A)^-1; each summed over the (2r + 1)^2 box around every pixel.
void SideEvidence(const cv::Mat& raw, const cv::Mat& background, const std::vector<std::uint8_t>& valid,
                  const Eigen::Vector3f& c, const SensorModel& sensor, const int side[2], int r, SideSums* sums) {
  thread_local cv::Mat maps[5];
  const int width = raw.cols, height = raw.rows;
  // SensorModel::Variance with its constants taken out of the loop.
  const float inv_light = static_cast<float>(1.0 / sensor.light_level);
  const float read_var = static_cast<float>(sensor.Variance(0.0));
  for (cv::Mat& m : maps) m.create(height, width, CV_32F);
  for (int y = 0; y < height; ++y) {
    const float* p = raw.ptr<float>(y);
    const float* g = background.ptr<float>(std::clamp(y + side[1], 0, height - 1));
    float* out[5];
    for (int i = 0; i < 5; ++i) out[i] = maps[i].ptr<float>(y);
    for (int x = 0; x < width; ++x) {
      for (float* o : out) o[x] = 0.0f;
      const int gi = std::clamp(x + side[0], 0, width - 1);
      const Eigen::Vector3f gx(g[3 * gi], g[3 * gi + 1], g[3 * gi + 2]);
      if (!valid[static_cast<std::size_t>(y) * width + x]) continue;
      Eigen::Vector3f w;
      for (int ch = 0; ch < 3; ++ch) w[ch] = 1.0f / (std::max(0.0f, gx[ch]) * inv_light + read_var);
      const float ncc = (c.cwiseProduct(w)).dot(c), ncg = (c.cwiseProduct(w)).dot(gx), ngg = (gx.cwiseProduct(w)).dot(gx);
      const float det = ncc * ngg - ncg * ncg;
      if (!(det > 1e-4f * (ncc * ngg))) continue;  // a background of the ball's colour
      const Eigen::Vector3f pv(p[3 * x], p[3 * x + 1], p[3 * x + 2]);
      const float bc = (c.cwiseProduct(w)).dot(pv), bg = (gx.cwiseProduct(w)).dot(pv);
      out[0][x] = (ngg * bc - ncg * bg) / det;           // a
      out[1][x] = 1.0f - (ncc * bg - ncg * bc) / det;    // alpha = 1 - beta
      out[2][x] = ngg / det;                             // Var[a]
      out[3][x] = ncg / det;                             // Cov[a, alpha] = -Cov[a, beta]
      out[4][x] = ncc / det;                             // Var[alpha]
    }
  }
  const cv::Size box(2 * r + 1, 2 * r + 1);
  cv::Mat* dst[5] = {&sums->a, &sums->alpha, &sums->var_a, &sums->cov_a_alpha, &sums->var_alpha};
  for (int i = 0; i < 5; ++i) cv::boxFilter(maps[i], *dst[i], -1, box, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
}

// The evidence of a disc against one side: the chi-square (2 dof) of its summed [a, alpha] against
// zero, where the disc shows the ball's colour (sum a above colour_z of its sigmas) and covers
// something (sum alpha > 0); else 0.
float DiscChi2(float a, float alpha, float var_a, float cov, float var_alpha, float colour_z2) {
  if (!(a > 0.0f) || !(alpha > 0.0f) || !(var_a > 0.0f) || a * a < colour_z2 * var_a) return 0.0f;
  const float det = var_a * var_alpha - cov * cov;
  if (!(det > 0.0f)) return 0.0f;
  return (var_alpha * a * a - 2.0f * cov * a * alpha + var_a * alpha * alpha) / det;
}

}  // namespace

internal::Components BallDetector::Impl::LabelMatched(const ImageView<const std::uint8_t>& rgb, const Window& w,
                                                      int r) const {
  thread_local cv::Mat raw, background;
  thread_local SideSums sums;
  thread_local std::vector<std::uint8_t> valid, mask;
  thread_local std::vector<float> z2_min;  // the least over the four sides of DiscChi2
  PoolWindow(rgb, w, r + 1, &raw, &background);
  valid.resize(static_cast<std::size_t>(w.area()));
  for (int y = 0; y < w.height; ++y) {
    for (int x = 0; x < w.width; ++x) valid[static_cast<std::size_t>(y) * w.width + x] = At(w.x + x, w.y + y).solid_angle > 0.0f;
  }
  z2_min.assign(valid.size(), INFINITY);
  const Eigen::Vector3f c = o_.ball_color.normalized().cast<float>();
  const float colour_z2 = static_cast<float>(o_.matched_colour_z * o_.matched_colour_z);
  const int d = 2 * r + 2;  // the background boxes' centres: beyond the disc, their near edge r + 1 away
  const int sides[4][2] = {{-d, 0}, {d, 0}, {0, -d}, {0, d}};
  for (const auto& side : sides) {
    SideEvidence(raw, background, valid, c, o_.sensor, side, r, &sums);
    for (int y = 0; y < w.height; ++y) {
      const float *a = sums.a.ptr<float>(y), *al = sums.alpha.ptr<float>(y), *va = sums.var_a.ptr<float>(y);
      const float *co = sums.cov_a_alpha.ptr<float>(y), *vl = sums.var_alpha.ptr<float>(y);
      float* z2 = z2_min.data() + static_cast<std::size_t>(y) * w.width;
      for (int x = 0; x < w.width; ++x) z2[x] = std::min(z2[x], DiscChi2(a[x], al[x], va[x], co[x], vl[x], colour_z2));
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
  Components comps = Label(internal::ClassifiedWindow{w, mask.data(), set});
  // Each blob's evidence: its strongest disc (DetectAt takes the blob with the most).
  for (Blob& b : comps.blobs) {
    for (int y = b.y0; y < b.y1; ++y) {
      const int* row = comps.labels.ptr<int>(y - comps.labelled.y);
      const float* z2 = z2_min.data() + static_cast<std::size_t>(y - w.y) * w.width;
      for (int x = b.x0; x < b.x1; ++x) {
        if (row[x - comps.labelled.x] == b.label) b.evidence = std::max(b.evidence, static_cast<double>(z2[x - w.x]));
      }
    }
  }
  return comps;
}

}  // namespace eyecatch::perception
