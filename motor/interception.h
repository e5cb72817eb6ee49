#pragma once
// Where and when the predicted ball trajectory meets the arm's workspace, and how uncertain that point
// is: the decision variable of the proactive phase.

#include <optional>

#include <Eigen/Core>

#include "core/ball_estimate.h"
#include "core/ballistics.h"

namespace eyecatch::motor {

struct Interception {
  double t_s = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // predicted ball velocity there
  double sigma_m = 0.0;  // root of the trace of the predicted position covariance at t_s
};

// First entry of the predicted path into the sphere (centre, radius) within `horizon_s` of the
// estimate's time, to 1 ms; nullopt when the path does not pierce it.
std::optional<Interception> FindInterception(const BallEstimate& estimate, const Eigen::Vector3d& centre_W,
                                             double radius_m, double horizon_s, const BallisticParams& model);

// Where the hand can take the ball: the path's first entry into the sphere of preferred catch distance
// around the shoulder (the comfortable part of the workspace), or, for a path that passes the shoulder
// farther out but still within `reach_m` (a throw wide of the body), its closest point to the shoulder;
// a path predicted out of reach by less than twice that point's sigma, the reach's edge nearest to it.
// nullopt when the predicted path never comes that close.
std::optional<Interception> FindReachableInterception(const BallEstimate& estimate, const Eigen::Vector3d& shoulder_W,
                                                      double preferred_m, double reach_m, double horizon_s,
                                                      const BallisticParams& model);

// The point of the predicted path within `horizon_s` closest to `point_W`, and when.
Interception ClosestApproach(const BallEstimate& estimate, const Eigen::Vector3d& point_W, double horizon_s,
                             const BallisticParams& model);

}  // namespace eyecatch::motor
