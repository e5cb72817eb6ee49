#include "estimator/ball_models.h"

#include "estimator/internal/jet_jacobian.h"

namespace eyecatch::estimator {

Matrix6d BallisticProcessModel::Jacobian(const Vector6d& x, double dt) const {
  return internal::JetJacobian<6>([&](const auto& xj) { return (*this)(xj, dt); }, x);
}

Matrix36d EyeMeasurementModel::Jacobian(const Vector6d& x) const {
  return internal::JetJacobian<3>([&](const auto& xj) { return (*this)(xj); }, x);
}

Eigen::Matrix3d EyePointJacobian(const Eigen::Vector3d& z) {
  const double ca = std::cos(z[0]), sa = std::sin(z[0]), ce = std::cos(z[1]), se = std::sin(z[1]), r = z[2];
  Eigen::Matrix3d J;
  J.col(0) << -r * ce * sa, r * ce * ca, 0.0;
  J.col(1) << -r * se * ca, -r * se * sa, r * ce;
  J.col(2) << ce * ca, ce * sa, se;
  return J;
}

ConvertedMeasurement ConvertToWorld(const BallMeasurement& m) {
  ConvertedMeasurement c;
  c.p_W = m.X_WE * PointFromEyeSpherical<double>(m.z);
  const Eigen::Matrix3d A = m.X_WE.linear() * EyePointJacobian(m.z);
  c.R_W = A * m.R * A.transpose();
  c.R_W = 0.5 * (c.R_W + c.R_W.transpose());
  return c;
}

}  // namespace eyecatch::estimator
