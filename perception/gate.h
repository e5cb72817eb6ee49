#pragma once
// The gate: where the estimator expects the ball in this image, so that perception looks there first
// and rejects ball-coloured things elsewhere (a distractor is refused by the gate, never by the truth).
// PredictGate projects the predicted ball centre p_W through the eye pose and the camera model; the
// gate's covariance is J P_pos J^T (J the Jacobian of the projection at p_W) plus a floor of
// (2 px)^2 for the centroid's own error; the ball's predicted radius in pixels sizes the search window.

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/ball_estimate.h"
#include "core/camera_model.h"

namespace eyecatch::perception {

struct Gate {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();           // predicted centre (pixels)
  Eigen::Matrix2d cov_px = Eigen::Matrix2d::Identity();   // its covariance (pixels^2)
  double radius_px = 0.0;                                  // predicted ball radius (pixels, 0 = unknown)

  // Squared Mahalanobis distance of a pixel position from the predicted centre.
  double Distance2(const Eigen::Vector2d& uv_px) const;
};

// nullopt when the predicted centre is behind the eye or outside the image.
std::optional<Gate> PredictGate(const BallEstimate& estimate, const Eigen::Isometry3d& X_WE, const CameraModel& camera,
                                double ball_radius_m);

}  // namespace eyecatch::perception
