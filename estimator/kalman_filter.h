#pragma once
// A linear Kalman filter templated on its sizes (state N, measurement M): the baseline of Yeo et al.
// 2012, whose observer converts each eye-frame measurement to a Cartesian position with linearised
// noise and runs a linear filter on it (estimator/ball_models.h does the conversion).
//   Predict:  x = F x + u;  P = F P F^T + Q.
//   Update:   nu = z - H x;  S = H P H^T + R;  K = P H^T S^-1;  x += K nu;
//             P = (I - K H) P (I - K H)^T + K R K^T  (Joseph form: symmetric and positive
//             semi-definite even when round-off makes K slightly suboptimal).
// The update is skipped when NIS = nu^T S^-1 nu exceeds max_nis (the gate), and returns nullopt when
// S is not positive definite; it never aborts.

#include <limits>
#include <optional>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "estimator/innovation.h"

namespace eyecatch::estimator {

template <int N, int M>
class KalmanFilter {
 public:
  using State = Eigen::Matrix<double, N, 1>;
  using StateCov = Eigen::Matrix<double, N, N>;
  using Measurement = Eigen::Matrix<double, M, 1>;
  using MeasurementCov = Eigen::Matrix<double, M, M>;
  using MeasurementMatrix = Eigen::Matrix<double, M, N>;

  void Reset(const State& x, const StateCov& P) {
    x_ = x;
    P_ = P;
  }
  const State& x() const { return x_; }
  const StateCov& P() const { return P_; }

  void Predict(const StateCov& F, const State& u, const StateCov& Q) {
    x_ = F * x_ + u;
    const StateCov P = F * P_ * F.transpose() + Q;
    P_ = 0.5 * (P + P.transpose());
  }

  std::optional<Innovation<M>> Update(const MeasurementMatrix& H, const Measurement& z, const MeasurementCov& R,
                                      double max_nis = std::numeric_limits<double>::infinity()) {
    const Eigen::Matrix<double, N, M> PHt = P_ * H.transpose();
    MeasurementCov S = H * PHt + R;
    S = 0.5 * (S + S.transpose());
    const Eigen::LLT<MeasurementCov> llt(S);
    if (llt.info() != Eigen::Success) return std::nullopt;
    Innovation<M> inn;
    inn.residual = z - H * x_;
    inn.S = S;
    inn.nis = inn.residual.dot(llt.solve(inn.residual));
    if (!(inn.nis <= max_nis)) return inn;
    const Eigen::Matrix<double, N, M> K = llt.solve(PHt.transpose()).transpose();
    x_ += K * inn.residual;
    const StateCov A = StateCov::Identity() - K * H;
    const StateCov P = A * P_ * A.transpose() + K * R * K.transpose();
    P_ = 0.5 * (P + P.transpose());
    inn.applied = true;
    return inn;
  }

 private:
  State x_ = State::Zero();
  StateCov P_ = StateCov::Identity();
};

}  // namespace eyecatch::estimator
