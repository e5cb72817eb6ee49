#pragma once
// The ball's process and measurement models, shared by the filters.
//
// Process: x = [p_W; v_W], ballistic flight with gravity (the report's quadratic internal model) and
// optional quadratic drag (core/ballistics.h). Process noise: continuous white acceleration of power
// spectral density q (m^2/s^3) on each axis, whose exact discretisation over dt is
//   Q = q [dt^3/3 I, dt^2/2 I; dt^2/2 I, dt I].
// Measurement: z = h(x) = [azimuth, elevation, range] of p_E = X_EW p_W (core/eye_coordinates.h), with
// azimuth and elevation residuals wrapped to (-pi, pi].

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/ball_estimate.h"
#include "core/ballistics.h"
#include "core/eye_coordinates.h"

namespace eyecatch::estimator {

using Vector6d = eyecatch::Vector6d;
using Matrix6d = eyecatch::Matrix6d;

struct BallisticProcessModel {
  BallisticParams params;

  template <typename T>
  Eigen::Matrix<T, 6, 1> operator()(const Eigen::Matrix<T, 6, 1>& x, double dt) const {
    Eigen::Matrix<T, 3, 1> p = x.template head<3>(), v = x.template tail<3>();
    PropagateBallistic(params, dt, p, v);
    Eigen::Matrix<T, 6, 1> out;
    out << p, v;
    return out;
  }
};

inline Matrix6d WhiteAccelerationNoise(double q, double dt) {
  Matrix6d Q = Matrix6d::Zero();
  Q.topLeftCorner<3, 3>().diagonal().setConstant(q * dt * dt * dt / 3.0);
  Q.topRightCorner<3, 3>().diagonal().setConstant(q * dt * dt / 2.0);
  Q.bottomLeftCorner<3, 3>().diagonal().setConstant(q * dt * dt / 2.0);
  Q.bottomRightCorner<3, 3>().diagonal().setConstant(q * dt);
  return Q;
}

struct EyeMeasurementModel {
  Eigen::Isometry3d X_EW = Eigen::Isometry3d::Identity();  // world to eye, of the measurement's frame

  template <typename T>
  Eigen::Matrix<T, 3, 1> operator()(const Eigen::Matrix<T, 6, 1>& x) const {
    const Eigen::Matrix<T, 3, 1> p_E = X_EW.linear().template cast<T>() * x.template head<3>() +
                                       X_EW.translation().template cast<T>();
    return EyeSphericalFromPoint<T>(p_E);
  }

  Eigen::Vector3d Residual(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    Eigen::Vector3d r = a - b;
    r[0] = std::remainder(r[0], 2.0 * 3.14159265358979323846);
    r[1] = std::remainder(r[1], 2.0 * 3.14159265358979323846);
    return r;
  }
};

}  // namespace eyecatch::estimator
