#pragma once
// The estimator's belief about the ball, in the world frame: x = [p_W; v_W] with covariance P. Motor
// reads it and predicts it forward with the same internal model (gravity, optional drag); nothing
// downstream of the renderer ever reads the true ball.

#include <Eigen/Core>

#include "core/ballistics.h"

namespace eyecatch {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct BallEstimate {
  double t_s = 0.0;
  Vector6d x = Vector6d::Zero();   // [p_W (m); v_W (m/s)]
  Matrix6d P = Matrix6d::Identity();

  Eigen::Vector3d p_W() const { return x.head<3>(); }
  Eigen::Vector3d v_W() const { return x.tail<3>(); }
  Eigen::Matrix3d P_pos() const { return P.topLeftCorner<3, 3>(); }
  // Root of the trace of the position covariance: the scalar uncertainty `est_sigma_m`.
  double PositionSigma() const;
};

// The estimate predicted to time t (no process noise: this is the internal model's extrapolation).
// The mean follows the ballistic model exactly; the covariance follows the gravity-only transition
// F = [I dt I; 0 I], which drag perturbs only slightly over a flight.
BallEstimate PredictEstimate(const BallEstimate& e, double t_s, const BallisticParams& model);

}  // namespace eyecatch
