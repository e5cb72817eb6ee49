#pragma once
// The offline reference: the ballistic trajectory that best explains all the measurements of a trial,
// the best any causal filter could do with them. Run once, after the trial.
//
// In:  measurements (any order) and the internal model (gravity, optional drag).
// Out: the state x0 = [p_W; v_W] at the first measurement's time t0 minimising
//        1/2 sum_i | L_i^-1 residual(z_i, h_i(x(t_i))) |^2,   L_i L_i^T = R_i,
//      where x(t) is x0 carried by the ballistic model (core/ballistics.h), h_i the eye-frame
//      measurement of frame i (estimator/ball_models.h) and residual wraps the angles; with the
//      covariance (J^T J)^-1 of x0 at the solution.
// How: a weighted linear least-squares fit of the gravity-only quadratic p(t) = p0 + v0 t + g t^2 / 2 to
//      the Cartesian conversions of the measurements starts Ceres' dense Levenberg-Marquardt
//      (ceres::TinySolver, Jacobians by Jets) on the exact eye-frame residuals. One residual block holds
//      every measurement, so an evaluation integrates the flight once (cheap with drag too).
//      Measurements whose NIS against the first solution exceeds the chi-square bound of
//      outlier_probability are dropped and the fit is run again, once.
// Failure (fewer than two measurements, a singular first fit, no convergence) is a value: ok false
// with a reason.

#include <string>
#include <vector>

#include "core/ball_estimate.h"
#include "core/ballistics.h"
#include "core/measurement.h"

namespace eyecatch::estimator {

struct TrajectoryFitOptions {
  BallisticParams model;
  double outlier_probability = 0.999;  // 1 = keep every measurement
  int max_iterations = 50;

  bool IsValid(std::string* why) const;
};

struct TrajectoryFit {
  bool ok = false;
  std::string reason;          // why not, when !ok
  double t0_s = 0.0;           // time of x0: the first measurement's
  Vector6d x0 = Vector6d::Zero();
  Matrix6d P0 = Matrix6d::Identity();
  int measurements = 0;        // used in the final fit
  int outliers = 0;            // dropped after the first fit
  int iterations = 0;          // Levenberg-Marquardt iterations, both fits
  double cost = 0.0;           // 1/2 sum of squared whitened residuals of the final fit
  BallisticParams model;

  // The fitted state at t_s, carried by the model.
  Vector6d StateAt(double t_s) const;
};

TrajectoryFit FitTrajectory(const std::vector<BallMeasurement>& measurements, const TrajectoryFitOptions& options);

}  // namespace eyecatch::estimator
