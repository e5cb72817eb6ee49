#pragma once
// What perception hands to the estimator: one eye-frame observation of the ball centre, made at the
// instant of one frame, with its covariance and the eye pose of that frame (the efference copy the
// estimator needs to work in the world frame).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace eyecatch {

struct BallMeasurement {
  double t_s = 0.0;                                 // when the frame was taken
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();  // eye pose of that frame
  Eigen::Vector3d z = Eigen::Vector3d::Zero();      // [azimuth, elevation, range] in E (core/eye_coordinates.h)
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // covariance of z (rad^2, rad^2, m^2)
};

}  // namespace eyecatch
