#pragma once
// An extended Kalman filter templated on its sizes (state N, measurement M), on the same model types
// as the UKF, linearised at the current estimate:
//   Predict:  F = df/dx (x, dt);  x = f(x, dt);  P = F P F^T + Q.
//   Update:   H = dh/dx (x);  nu = residual(z, h(x));  S = H P H^T + R;  K = P H^T S^-1;  x += K nu;
//             P = (I - K H) P (I - K H)^T + K R K^T  (Joseph form).
// With iterations > 1 the update is the iterated EKF (Gauss-Newton on the MAP problem): relinearise
// at x_j, nu_j = residual(z, h(x_j)) - H_j (x - x_j), x_{j+1} = x + K_j nu_j; the NIS and the gate
// are those of the first linearisation.
// The models supply the Jacobians: a process model has `StateCov Jacobian(const State&, double dt)`,
// a measurement model `Eigen::Matrix<double, M, N> Jacobian(const State&)`; the ball models compute
// them by forward-mode autodiff (Ceres Jets) of the same templated functions the UKF evaluates.
// Gate and failure policy as in estimator/kalman_filter.h.

#include <limits>
#include <optional>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "estimator/innovation.h"
#include "estimator/model_hooks.h"

namespace eyecatch::estimator {

template <int N, int M>
class ExtendedKalmanFilter {
 public:
  using State = Eigen::Matrix<double, N, 1>;
  using StateCov = Eigen::Matrix<double, N, N>;
  using Measurement = Eigen::Matrix<double, M, 1>;
  using MeasurementCov = Eigen::Matrix<double, M, M>;

  explicit ExtendedKalmanFilter(int iterations = 1) : iterations_(iterations < 1 ? 1 : iterations) {}

  void Reset(const State& x, const StateCov& P) {
    x_ = x;
    P_ = P;
  }
  const State& x() const { return x_; }
  const StateCov& P() const { return P_; }

  template <typename ProcessModel>
  void Predict(const ProcessModel& f, double dt, const StateCov& Q) {
    const StateCov F = f.Jacobian(x_, dt);
    x_ = f(x_, dt);
    const StateCov P = F * P_ * F.transpose() + Q;
    P_ = 0.5 * (P + P.transpose());
  }

  template <typename MeasurementModel>
  std::optional<Innovation<M>> Update(const MeasurementModel& h, const Measurement& z, const MeasurementCov& R,
                                      double max_nis = std::numeric_limits<double>::infinity()) {
    Eigen::Matrix<double, M, N> H = h.Jacobian(x_);
    Eigen::Matrix<double, N, M> PHt = P_ * H.transpose();
    MeasurementCov S = H * PHt + R;
    S = 0.5 * (S + S.transpose());
    Eigen::LLT<MeasurementCov> llt(S);
    if (llt.info() != Eigen::Success) return std::nullopt;
    Innovation<M> inn;
    inn.residual = ModelResidual(h, z, Measurement(h(x_)));
    inn.S = S;
    inn.nis = inn.residual.dot(llt.solve(inn.residual));
    if (!(inn.nis <= max_nis)) return inn;
    Eigen::Matrix<double, N, M> K = llt.solve(PHt.transpose()).transpose();
    State x = x_ + K * inn.residual;
    for (int j = 1; j < iterations_; ++j) {
      const Eigen::Matrix<double, M, N> H_j = h.Jacobian(x);
      const Eigen::Matrix<double, N, M> PHt_j = P_ * H_j.transpose();
      MeasurementCov S_j = H_j * PHt_j + R;
      S_j = 0.5 * (S_j + S_j.transpose());
      llt.compute(S_j);
      if (llt.info() != Eigen::Success) break;
      H = H_j;
      K = llt.solve(PHt_j.transpose()).transpose();
      x = x_ + K * (ModelResidual(h, z, Measurement(h(x))) - H * (x_ - x));
    }
    x_ = x;
    const StateCov A = StateCov::Identity() - K * H;
    const StateCov P = A * P_ * A.transpose() + K * R * K.transpose();
    P_ = 0.5 * (P + P.transpose());
    inn.applied = true;
    return inn;
  }

 private:
  State x_ = State::Zero();
  StateCov P_ = StateCov::Identity();
  int iterations_ = 1;
};

}  // namespace eyecatch::estimator
