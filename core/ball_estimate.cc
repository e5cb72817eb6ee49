#include "core/ball_estimate.h"

#include <algorithm>
#include <cmath>

namespace eyecatch {

double BallEstimate::PositionSigma() const { return std::sqrt(std::max(0.0, P_pos().trace())); }

BallEstimate PredictEstimate(const BallEstimate& e, double t_s, const BallisticParams& model) {
  const double dt = t_s - e.t_s;
  BallEstimate out = e;
  out.t_s = t_s;
  Eigen::Vector3d p = e.p_W(), v = e.v_W();
  PropagateBallistic(model, dt, p, v);
  out.x << p, v;
  Matrix6d F = Matrix6d::Identity();
  F.topRightCorner<3, 3>().diagonal().setConstant(dt);
  out.P = F * e.P * F.transpose();
  return out;
}

}  // namespace eyecatch
