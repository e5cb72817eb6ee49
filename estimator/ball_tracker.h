#pragma once
// The ball tracker: the estimator as the closed loop sees it. It starts with no estimate, is
// initialised by the first measurement (position from it, velocity from a wide zero-mean prior), then
// predicts to each frame time and updates with each measurement in the eye frame, using the eye pose
// the measurement carries. Without a measurement it only predicts. It never sees the true ball.

#include <memory>
#include <optional>
#include <string>

#include "core/ball_estimate.h"
#include "core/ballistics.h"
#include "core/measurement.h"

namespace eyecatch::estimator {

struct TrackerOptions {
  std::string filter = "ukf";
  BallisticParams model;                    // the internal model (gravity, optional drag)
  double accel_noise_psd = 0.05;            // m^2/s^3
  double initial_velocity_sigma_mps = 4.0;

  bool IsValid(std::string* why) const;
};

struct UpdateReport {
  bool initialised = false;  // this measurement started the track
  bool applied = false;      // it changed the estimate
  double nis = 0.0;          // normalised innovation squared (0 when initialising)
};

class BallTracker {
 public:
  explicit BallTracker(const TrackerOptions& options);
  ~BallTracker();
  BallTracker(BallTracker&&) noexcept;
  BallTracker& operator=(BallTracker&&) noexcept;

  // Predicts the estimate forward to t_s (no-op before initialisation or for t_s <= current time).
  void PredictTo(double t_s);
  // Predicts to the measurement's time, then updates (or initialises).
  UpdateReport Update(const BallMeasurement& measurement);

  const std::optional<BallEstimate>& estimate() const { return estimate_; }
  int covariance_repairs() const;

 private:
  class Filter;
  TrackerOptions options_;
  std::optional<BallEstimate> estimate_;
  std::unique_ptr<Filter> filter_;
};

}  // namespace eyecatch::estimator
