#pragma once
// A detection's streak (the ball's retinal motion over the exposure: perception/swept_cap_fit.h) as
// detect's JSON, and its score against the true retinal path where the labels give the ball at shutter
// open and close (a trial's timeline).

#include <optional>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "perception/ball_detector.h"

namespace eyecatch::tools {

// The retinal path of a ball from p_open_W (seen from X_WE_open) to p_close_W (from X_WE), as the
// detector measures it: d (azimuth, elevation) in rad.
Eigen::Vector2d TrueRetinalPath(const Eigen::Isometry3d& X_WE_open, const Eigen::Vector3d& p_open_W,
                                const Eigen::Isometry3d& X_WE, const Eigen::Vector3d& p_close_W);

// The streak's path and covariance (rad, rad^2), its length (arcmin), whether its direction is resolved,
// its rate over the exposure (rad/s); with a truth, that path and the streak's Mahalanobis distance from
// it (the sign that fits better: ungated, a streak's sign is not known).
struct StreakScores {
  int scored = 0, inside = 0;
  nlohmann::ordered_json Json(const perception::Streak& s, double exposure_s, const std::optional<Eigen::Vector2d>& truth);
  nlohmann::ordered_json Summary() const;
};

}  // namespace eyecatch::tools
