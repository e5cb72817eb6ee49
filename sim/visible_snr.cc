#include "sim/visible_snr.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/check.h"
#include "core/rotation.h"

namespace eyecatch::sim {
namespace {

double Decode(double s) { return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4); }

// Each 8-bit code's linear value and its quantisation step's standard deviation in linear terms.
struct Codes {
  std::array<double, 256> linear, q;
  Codes() {
    for (int c = 0; c < 256; ++c) {
      linear[c] = Decode(c / 255.0);
      q[c] = (Decode(std::min(1.0, (c + 0.5) / 255.0)) - Decode(std::max(0.0, (c - 0.5) / 255.0))) / std::sqrt(12.0);
    }
  }
};

// The angle from v to the ball's path (the arc from open to close, sampled finely enough for a
// path of a few degrees; a still ball's is one point).
double AngleToPath(const Eigen::Vector3d& v, const BallPath& path) {
  constexpr int kSteps = 32;
  double best = AngleBetween(v, path.close);
  for (int k = 0; k < kSteps; ++k) {
    const double t = static_cast<double>(k) / kSteps;
    best = std::min(best, AngleBetween(v, ((1.0 - t) * path.open + t * path.close).normalized()));
  }
  return best;
}

}  // namespace

double VisibleSnr(const CameraModel& camera, const ImageRgb8& with_ball, const ImageRgb8& without_ball,
                  const BallPath& path, const perception::SensorModel& sensor) {
  EYECATCH_CHECK(with_ball.width() == without_ball.width() && with_ball.height() == without_ball.height() &&
                     with_ball.channels() == 3 && without_ball.channels() == 3,
                 "the frames with and without the ball differ in size");
  static const Codes codes;
  double snr2 = 0.0;
  for (int y = 0; y < with_ball.height(); ++y) {
    for (int x = 0; x < with_ball.width(); ++x) {
      const std::uint8_t* a = &with_ball.at(x, y);
      const std::uint8_t* b = &without_ball.at(x, y);
      if (a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) continue;
      const Eigen::Vector2d uv(x, y);
      const double margin = 2.0 * camera.PixelAngularSize(uv);
      if (AngleToPath(camera.PixelToRay(uv), path) > path.rho + margin) continue;
      for (int c = 0; c < 3; ++c) {
        const double d = codes.linear[a[c]] - codes.linear[b[c]];
        snr2 += d * d / (sensor.Variance(codes.linear[a[c]]) + codes.q[a[c]] * codes.q[a[c]]);
      }
    }
  }
  return std::sqrt(snr2);
}

}  // namespace eyecatch::sim
