#include "perception/ball_detector.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/eye_coordinates.h"

namespace eyecatch::perception {

bool DetectorOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(ball_radius_m > 0)) return fail("ball_radius_m must be > 0");
  if (min_blob_px < 1) return fail("min_blob_px must be >= 1");
  if (!(angular_noise_px > 0)) return fail("angular_noise_px must be > 0");
  if (!(chroma_tolerance > 0 && chroma_tolerance < 1)) return fail("chroma_tolerance must be in (0, 1)");
  if (!(ball_color.sum() > 0)) return fail("ball_color must not be black");
  return true;
}

const char* ReasonName(NoMeasurement reason) {
  switch (reason) {
    case NoMeasurement::kNone: return "";
    case NoMeasurement::kNoBlob: return "no_blob";
    case NoMeasurement::kTooSmall: return "too_small";
    case NoMeasurement::kAtBorder: return "at_border";
    case NoMeasurement::kOutsideGate: return "outside_gate";
  }
  return "?";
}

BallDetector::BallDetector(const CameraModel& camera, const DetectorOptions& options)
    : camera_(camera), options_(options), ball_chroma_(options.ball_color / options.ball_color.sum()) {
  std::string why;
  EYECATCH_CHECK(options.IsValid(&why), why);
  const int W = camera.width(), H = camera.height();
  rays_.resize(static_cast<std::size_t>(W) * H);
  solid_angle_.resize(rays_.size());
  pixel_size_.resize(rays_.size());
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * W + x;
      const Eigen::Vector2d uv(x, y);
      if (!camera.IsValidPixel(uv)) continue;  // solid angle 0: never counted
      rays_[i] = camera.PixelToRay(uv).cast<float>();
      // Solid angle of the pixel: the parallelogram spanned by the rays through its edge midpoints.
      const Eigen::Vector3d du = camera.PixelToRay(uv + Eigen::Vector2d(0.5, 0)) - camera.PixelToRay(uv - Eigen::Vector2d(0.5, 0));
      const Eigen::Vector3d dv = camera.PixelToRay(uv + Eigen::Vector2d(0, 0.5)) - camera.PixelToRay(uv - Eigen::Vector2d(0, 0.5));
      solid_angle_[i] = static_cast<float>(du.cross(dv).norm());
      pixel_size_[i] = static_cast<float>(camera.PixelAngularSize(uv));
    }
  }
  for (int c = 0; c < 256; ++c) {
    const double s = c / 255.0;
    linear_[c] = static_cast<float>(s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4));
  }
}

Detection BallDetector::Detect(const ImageView<const std::uint8_t>& rgb, const Eigen::Isometry3d& X_WE, double t_s,
                               const std::optional<Gate>& gate) const {
  const int W = camera_.width(), H = camera_.height();
  EYECATCH_CHECK(rgb.width() == W && rgb.height() == H && rgb.channels() == 3, "image does not match the camera");
  Detection det;

  // (1) Soft ball-likeness per pixel from linear chromaticity.
  cv::Mat weight(H, W, CV_32F), mask(H, W, CV_8U);
  const float tol = static_cast<float>(options_.chroma_tolerance);
  const float br = static_cast<float>(ball_chroma_.x()), bg = static_cast<float>(ball_chroma_.y());
  const float min_sum = static_cast<float>(options_.min_brightness);
  for (int y = 0; y < H; ++y) {
    const std::uint8_t* row = rgb.row(y);
    float* w = weight.ptr<float>(y);
    std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < W; ++x) {
      const float r = linear_[row[3 * x]], g = linear_[row[3 * x + 1]], b = linear_[row[3 * x + 2]];
      const float sum = r + g + b;
      float wt = 0.0f;
      if (sum > min_sum) {
        const float cr = r / sum - br, cg = g / sum - bg;
        const float cb = -(cr + cg);  // chromaticities sum to one
        const float d = std::sqrt(cr * cr + cg * cg + cb * cb);
        wt = std::clamp(2.0f * (1.0f - d / tol), 0.0f, 1.0f);  // 1 within tol/2, 0 beyond tol
      }
      w[x] = wt;
      m[x] = wt > 0.0f ? 255 : 0;
    }
  }

  // (2) Components.
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  det.blobs = n - 1;
  if (n <= 1) {
    det.reason = NoMeasurement::kNoBlob;
    return det;
  }

  // (3) The blob that fits the gate best, else the largest.
  int best = -1;
  if (gate) {
    const Eigen::Matrix2d S_inv = gate->cov_px.inverse();
    double best_d2 = options_.gate_sigmas * options_.gate_sigmas;
    for (int i = 1; i < n; ++i) {
      const Eigen::Vector2d c(centroids.at<double>(i, 0), centroids.at<double>(i, 1));
      const Eigen::Vector2d r = c - gate->uv;
      const double d2 = r.dot(S_inv * r);
      if (d2 < best_d2) best_d2 = d2, best = i;
    }
    if (best < 0) {
      det.reason = NoMeasurement::kOutsideGate;
      return det;
    }
  } else {
    for (int i = 1; i < n; ++i) {
      if (best < 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
    }
  }
  const int bx = stats.at<int>(best, cv::CC_STAT_LEFT), by = stats.at<int>(best, cv::CC_STAT_TOP);
  const int bw = stats.at<int>(best, cv::CC_STAT_WIDTH), bh = stats.at<int>(best, cv::CC_STAT_HEIGHT);

  // (4) Coverage of the pixels on and around the blob's edge, by unmixing each one's linear colour into
  // the ball's colour direction (any brightness: shading) and its local background, p = a c_ball + beta
  // G, with coverage alpha = 1 - beta. G is the mean of the non-ball pixels of a ring around the blob
  // within 3 pixels of the pixel. The blob dilated by one pixel catches the edge pixels too faint to
  // pass the chromaticity test; interior pixels are fully covered.
  const int pad = 5;
  const int rx0 = std::max(0, bx - pad), ry0 = std::max(0, by - pad);
  const cv::Rect box(rx0, ry0, std::min(W, bx + bw + pad) - rx0, std::min(H, by + bh + pad) - ry0);
  const cv::Mat blob = (labels(box) == best);
  cv::Mat interior, near, far;
  cv::erode(blob, interior, cv::Mat::ones(3, 3, CV_8U), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);
  cv::dilate(blob, near, cv::Mat::ones(3, 3, CV_8U));
  cv::dilate(blob, far, cv::Mat::ones(7, 7, CV_8U));
  const cv::Mat background = far & ~near & (labels(box) == 0);
  cv::Mat lin(box.height, box.width, CV_32FC3), bg_lin;
  for (int y = 0; y < box.height; ++y) {
    const std::uint8_t* p = rgb.row(box.y + y) + 3 * box.x;
    auto* q = lin.ptr<cv::Vec3f>(y);
    for (int x = 0; x < box.width; ++x) q[x] = {linear_[p[3 * x]], linear_[p[3 * x + 1]], linear_[p[3 * x + 2]]};
  }
  lin.copyTo(bg_lin, background);
  cv::Mat bg_sum, bg_count;
  cv::boxFilter(bg_lin, bg_sum, CV_32F, cv::Size(7, 7), cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  cv::boxFilter(background / 255, bg_count, CV_32F, cv::Size(7, 7), cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  const cv::Scalar bg_mean = cv::mean(lin, background);
  const bool have_background = cv::countNonZero(background) > 0;
  const Eigen::Vector3d c_ball = options_.ball_color.normalized();

  Eigen::Vector3d sum_ray = Eigen::Vector3d::Zero();
  Eigen::Vector2d sum_px = Eigen::Vector2d::Zero();
  double omega = 0.0, area = 0.0;
  for (int y = 0; y < box.height; ++y) {
    for (int x = 0; x < box.width; ++x) {
      const bool in_blob = blob.at<std::uint8_t>(y, x) != 0;
      if (!in_blob && !(near.at<std::uint8_t>(y, x) && labels.at<int>(box.y + y, box.x + x) == 0)) continue;
      const int ix = box.x + x, iy = box.y + y;
      double alpha = 1.0;
      if (!interior.at<std::uint8_t>(y, x)) {
        alpha = weight.at<float>(iy, ix);
        if (have_background) {
          const float count = bg_count.at<float>(y, x);
          const cv::Vec3f g = count > 0 ? cv::Vec3f(bg_sum.at<cv::Vec3f>(y, x) / count)
                                    : cv::Vec3f(float(bg_mean[0]), float(bg_mean[1]), float(bg_mean[2]));
          Eigen::Matrix<double, 3, 2> A;
          A << c_ball, Eigen::Vector3d(g[0], g[1], g[2]);
          const Eigen::Matrix2d AtA = A.transpose() * A;
          if (std::abs(AtA.determinant()) > 1e-9 * (1e-6 + AtA.squaredNorm())) {
            const cv::Vec3f& p = lin.at<cv::Vec3f>(y, x);
            const Eigen::Vector2d coef = AtA.ldlt().solve(A.transpose() * Eigen::Vector3d(p[0], p[1], p[2]));
            alpha = std::clamp(1.0 - coef[1], 0.0, 1.0);
          }
        }
      }
      const std::size_t i = static_cast<std::size_t>(iy) * W + ix;
      const double a = alpha * solid_angle_[i];
      sum_ray += a * rays_[i].cast<double>();
      sum_px += alpha * Eigen::Vector2d(ix, iy);
      omega += a;
      area += alpha;
    }
  }
  det.area_px = area;
  det.centre_px = area > 0 ? Eigen::Vector2d(sum_px / area) : Eigen::Vector2d(bx, by);
  det.radius_px = std::sqrt(area / 3.14159265358979323846);
  if (area < options_.min_blob_px || omega <= 0.0) {
    det.reason = NoMeasurement::kTooSmall;
    return det;
  }
  if (bx == 0 || by == 0 || bx + bw == W || by + bh == H) {
    det.reason = NoMeasurement::kAtBorder;
    return det;
  }

  const Eigen::Vector3d dir_E = sum_ray.normalized();
  const double rho = std::acos(std::clamp(1.0 - omega / (2.0 * 3.14159265358979323846), -1.0, 1.0));
  const double R = options_.ball_radius_m;
  const double range = R / std::sin(rho);

  // (5) Covariance from what the image could tell: the local pixel size s at that eccentricity, and
  // the blob's size, since the centre and the solid angle average the edge errors of ~2 pi r pixels.
  const auto uv = camera_.RayToPixel(dir_E);
  const double s = camera_.PixelAngularSize(uv ? *uv : det.centre_px);
  const double edge_px = std::max(1.0, 2.0 * 3.14159265358979323846 * det.radius_px);
  const double sigma_angle = options_.angular_noise_px * s / std::sqrt(std::max(1.0, 0.5 * edge_px));
  const double sigma_rho = options_.angular_noise_px * s / std::sqrt(edge_px);
  const double sigma_range_geom = range * range * std::cos(rho) / R * sigma_rho;
  const double sigma_range = std::hypot(sigma_range_geom, options_.depth_weber * range);

  BallMeasurement m;
  m.t_s = t_s;
  m.X_WE = X_WE;
  const Eigen::Vector3d p_E = dir_E * range;
  m.z = EyeSphericalFromPoint<double>(p_E);
  const double cos_el = std::max(0.05, std::cos(m.z[1]));
  m.R = Eigen::Vector3d(std::pow(sigma_angle / cos_el, 2), std::pow(sigma_angle, 2), std::pow(sigma_range, 2)).asDiagonal();
  det.measurement = m;
  return det;
}

std::optional<Gate> PredictGate(const BallEstimate& estimate, const Eigen::Isometry3d& X_WE, const CameraModel& camera) {
  const Eigen::Isometry3d X_EW = X_WE.inverse();
  const Eigen::Vector3d p_E = X_EW * estimate.p_W();
  const auto uv = camera.RayToPixel(p_E);
  if (!uv) return std::nullopt;
  // Jacobian of the projection by central differences (1 mm steps).
  Eigen::Matrix<double, 2, 3> J;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d dp = Eigen::Vector3d::Zero();
    dp[k] = 1e-3;
    const auto a = camera.RayToPixel(X_EW * (estimate.p_W() + dp));
    const auto b = camera.RayToPixel(X_EW * (estimate.p_W() - dp));
    if (!a || !b) return std::nullopt;
    J.col(k) = (*a - *b) / 2e-3;
  }
  Gate g;
  g.uv = *uv;
  // Plus a floor of a few pixels for the blob's own extent and the centroid's error.
  g.cov_px = J * estimate.P_pos() * J.transpose() + Eigen::Matrix2d::Identity() * 4.0;
  return g;
}

}  // namespace eyecatch::perception
