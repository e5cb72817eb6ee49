#pragma once
// A simulated throw for the estimator's tests and benchmarks, without rendering:
// - truth: the default underhand toss under the filter's own process model, ballistic flight plus
//   exact samples of the continuous white acceleration of PSD q (estimator/ball_models.h);
// - eye: at the character's eye, pursuing the ball with a 50 ms lag, so the ball sits a few degrees off
//   the fovea and the eye frame turns every frame;
// - measurements: the report's "neural" noise model in the eye frame, angles with spread
//   sigma = acuity (1 + e / E2) at eccentricity e (sigma / cos(elevation) for the azimuth), range with a
//   Weber fraction; R is the noise's true covariance; frames every 10 ms for 0.3 s, then every 20 ms
//   (the report's steps). Every draw comes from a stream keyed by (seed, run, what, frame).
// - retinal motion (exposure_s > 0): the ball's [az, el] at shutter close from the eye then less at open
//   from the eye then, over the exposure (core/measurement.h), with noise of speed_weber times the
//   retinal speed plus motion_floor_rad_s, and its sign dropped at random (a streak has none).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "core/eye_coordinates.h"
#include "core/measurement.h"
#include "core/random.h"
#include "estimator/ball_models.h"

namespace eyecatch::estimator::test {

inline constexpr double kArcmin = 3.14159265358979323846 / (180.0 * 60.0);

struct Scenario {
  Eigen::Vector3d p0{5.0, 0.2, 1.4}, v0{-3.8, -0.15, 5.6};  // the default underhand toss
  BallisticParams model;                                    // truth and filter alike
  double q = 0.05;                                          // m^2/s^3, truth and filter alike
  Eigen::Vector3d p_WE{0.08, 0.0, 1.58};                    // the eye
  double gaze_lag_s = 0.05;
  double acuity_rad = 1.0 * kArcmin;
  double e2_rad = 2.5 * 3.14159265358979323846 / 180.0;
  double depth_weber = 0.05;
  double exposure_s = 0.0;               // > 0: measurements carry the retinal motion
  double speed_weber = 0.065;
  double motion_floor_rad_s = 0.01;
  std::vector<double> checkpoints{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  double end_s = 1.1;
  std::uint64_t seed = 2024;
};

struct Frame {
  double t_s;
  Vector6d x;  // truth
};

// The frame times of the report: 10 ms during catch-up, 20 ms during pursuit.
inline std::vector<double> FrameTimes(const Scenario& s) {
  std::vector<double> t;
  for (int k = 0; k <= 30; ++k) t.push_back(0.01 * k);
  for (int k = 1; 0.3 + 0.02 * k <= s.end_s + 1e-9; ++k) t.push_back(0.3 + 0.02 * k);
  return t;
}

// The truth: ballistic flight plus exact samples of the white-acceleration noise.
inline std::vector<Frame> SimulateTruth(const Scenario& s, const std::vector<double>& times, int run) {
  RandomStream rng(s.seed, StreamPurpose::kTest, {static_cast<std::uint64_t>(run), 1});
  const BallisticProcessModel f{s.model};
  std::vector<Frame> out;
  Vector6d x;
  x << s.p0, s.v0;
  out.push_back({times[0], x});
  for (std::size_t k = 1; k < times.size(); ++k) {
    const double dt = times[k] - times[k - 1];
    const Eigen::LLT<Matrix6d> L(WhiteAccelerationNoise(s.q, dt));
    Vector6d n;
    for (int i = 0; i < 6; ++i) n[i] = rng.Normal();
    x = f(x, dt) + Eigen::Matrix<double, 6, 6>(L.matrixL()) * n;
    out.push_back({times[k], x});
  }
  return out;
}

inline Eigen::Isometry3d EyePose(const Eigen::Vector3d& p_WE, const Eigen::Vector3d& look_at) {
  const Eigen::Vector3d x = (look_at - p_WE).normalized();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitZ().cross(x).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << x, y, x.cross(y);
  X.translation() = p_WE;
  return X;
}

// The retinal motion over an exposure centred on frame k (the eye turning with its lagged target).
inline void AddMotion(const Scenario& s, const std::vector<Frame>& truth, std::size_t k, std::size_t lag,
                      RandomStream* rng, BallMeasurement* m) {
  const double h = 0.5 * s.exposure_s;
  auto ball_at = [&](std::size_t i, double dt) {
    return Eigen::Vector3d(truth[i].x.head<3>() + truth[i].x.tail<3>() * dt + 0.5 * dt * dt * s.model.g_W);
  };
  RetinalMotion& motion = m->motion.emplace();
  motion.exposure_s = s.exposure_s;
  motion.X_WE_open = EyePose(s.p_WE, ball_at(lag, -h));
  motion.X_WE_close = EyePose(s.p_WE, ball_at(lag, h));
  const Eigen::Vector3d a_open = EyeSphericalFromPoint<double>(Eigen::Vector3d(motion.X_WE_open.inverse() * ball_at(k, -h)));
  const Eigen::Vector3d a_close = EyeSphericalFromPoint<double>(Eigen::Vector3d(motion.X_WE_close.inverse() * ball_at(k, h)));
  const Eigen::Vector2d rate = (a_close - a_open).head<2>() / s.exposure_s;
  const double cos_el = std::cos(m->z[1]);
  const double sigma = s.speed_weber * std::hypot(rate.x() * cos_el, rate.y()) + s.motion_floor_rad_s;
  const Eigen::Vector2d sd(sigma / cos_el, sigma);
  motion.R = sd.cwiseAbs2().asDiagonal();
  motion.rate = rate;
  for (int i = 0; i < 2; ++i) motion.rate[i] += sd[i] * rng->Normal();
  if (rng->Uniform() < 0.5) motion.rate = -motion.rate;
}

inline BallMeasurement Measure(const Scenario& s, const std::vector<Frame>& truth, std::size_t k, int run) {
  // The eye looks where the ball was gaze_lag_s ago.
  std::size_t lag = k;
  while (lag > 0 && truth[k].t_s - truth[lag].t_s < s.gaze_lag_s - 1e-9) --lag;
  BallMeasurement m;
  m.t_s = truth[k].t_s;
  m.X_WE = EyePose(s.p_WE, truth[lag].x.head<3>());
  const Eigen::Vector3d p_E = m.X_WE.inverse() * Eigen::Vector3d(truth[k].x.head<3>());
  const Eigen::Vector3d z = EyeSphericalFromPoint<double>(p_E);
  const double ecc = std::acos(std::clamp(p_E.normalized().x(), -1.0, 1.0));
  const double sigma = s.acuity_rad * (1.0 + ecc / s.e2_rad);
  const Eigen::Vector3d sd(sigma / std::cos(z[1]), sigma, s.depth_weber * z[2]);
  m.R = sd.cwiseAbs2().asDiagonal();
  RandomStream rng(s.seed, StreamPurpose::kTest, {static_cast<std::uint64_t>(run), 2, k});
  m.z = z;
  for (int i = 0; i < 3; ++i) m.z[i] += sd[i] * rng.Normal();
  if (s.exposure_s > 0) AddMotion(s, truth, k, lag, &rng, &m);
  return m;
}

}  // namespace eyecatch::estimator::test
