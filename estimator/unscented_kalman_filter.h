#pragma once
// An unscented Kalman filter templated on its sizes (state N, measurement M), after the report's
// Section 2 and van der Merwe's scaled sigma points: 2N + 1 points
//   chi_0 = x,  chi_i = x + (sqrt((N + lambda) P))_i,  chi_{N+i} = x - (sqrt((N + lambda) P))_i,
//   lambda = alpha^2 (N + kappa) - N,
//   Wm_0 = lambda / (N + lambda),  Wc_0 = Wm_0 + 1 - alpha^2 + beta,  W_i = 1 / (2 (N + lambda)),
// computed once. Predict: chi -> f(chi, dt); x = sum Wm chi; P = sum Wc (chi - x)(chi - x)^T + Q.
// Update (report, Update equations): Z_i = h(chi_i); z = sum Wm Z_i; Pzz = sum Wc (Z - z)(Z - z)^T + R;
// Pxz = sum Wc (chi - x)(Z - z)^T; K = Pxz Pzz^-1; x += K (z_meas - z); P -= K Pzz K^T.
//
// Models are types: a process model has `State operator()(const State&, double dt) const`; a
// measurement model has `Measurement operator()(const State&) const` and, for angles,
// `Measurement Residual(const Measurement& a, const Measurement& b) const` (a - b, wrapped).
// The square root is a Cholesky factor; when P has lost positive definiteness (round-off over a long
// run), it is repaired by symmetrising and adding the smallest diagonal jitter that makes the factor
// succeed (1e-12 of the trace, growing tenfold), and the repair is counted, never aborted.

#include <cmath>
#include <optional>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace eyecatch::estimator {

struct UkfOptions {
  double alpha = 1.0;
  double beta = 2.0;
  double kappa = 0.0;
};

template <int N, int M>
class UnscentedKalmanFilter {
 public:
  using State = Eigen::Matrix<double, N, 1>;
  using StateCov = Eigen::Matrix<double, N, N>;
  using Measurement = Eigen::Matrix<double, M, 1>;
  using MeasurementCov = Eigen::Matrix<double, M, M>;
  static constexpr int kSigmaPoints = 2 * N + 1;
  using SigmaPoints = Eigen::Matrix<double, N, kSigmaPoints>;

  explicit UnscentedKalmanFilter(const UkfOptions& options = {}) {
    const double lambda = options.alpha * options.alpha * (N + options.kappa) - N;
    scale_ = std::sqrt(N + lambda);
    wm_.setConstant(1.0 / (2.0 * (N + lambda)));
    wc_ = wm_;
    wm_[0] = lambda / (N + lambda);
    wc_[0] = wm_[0] + 1.0 - options.alpha * options.alpha + options.beta;
  }

  void Reset(const State& x, const StateCov& P) {
    x_ = x;
    P_ = P;
  }
  const State& x() const { return x_; }
  const StateCov& P() const { return P_; }
  int repairs() const { return repairs_; }

  template <typename ProcessModel>
  void Predict(const ProcessModel& f, double dt, const StateCov& Q) {
    SigmaPoints chi = MakeSigmaPoints();
    for (int i = 0; i < kSigmaPoints; ++i) chi.col(i) = f(State(chi.col(i)), dt);
    x_ = chi * wm_;
    StateCov P = Q;
    for (int i = 0; i < kSigmaPoints; ++i) {
      const State d = chi.col(i) - x_;
      P += wc_[i] * d * d.transpose();
    }
    P_ = 0.5 * (P + P.transpose());
  }

  struct Innovation {
    Measurement residual;  // z_meas - z_pred (wrapped by the model)
    MeasurementCov S;      // Pzz
    double nis;            // residual^T S^-1 residual
  };

  // The innovation of a measurement against the current prediction, without updating.
  template <typename MeasurementModel>
  std::optional<Innovation> Innovate(const MeasurementModel& h, const Measurement& z, const MeasurementCov& R,
                                     Eigen::Matrix<double, N, M>* Pxz_out = nullptr) {
    const SigmaPoints chi = MakeSigmaPoints();
    Eigen::Matrix<double, M, kSigmaPoints> Z;
    for (int i = 0; i < kSigmaPoints; ++i) Z.col(i) = h(State(chi.col(i)));
    // Mean as the reference point plus the weighted mean of residuals (safe for wrapped angles).
    const Measurement ref = Z.col(0);
    Measurement mean_offset = Measurement::Zero();
    for (int i = 0; i < kSigmaPoints; ++i) mean_offset += wm_[i] * h.Residual(Z.col(i), ref);
    const Measurement z_pred = ref + mean_offset;
    MeasurementCov S = R;
    Eigen::Matrix<double, N, M> Pxz = Eigen::Matrix<double, N, M>::Zero();
    for (int i = 0; i < kSigmaPoints; ++i) {
      const Measurement dz = h.Residual(Z.col(i), z_pred);
      S += wc_[i] * dz * dz.transpose();
      Pxz += wc_[i] * (chi.col(i) - x_) * dz.transpose();
    }
    Innovation inn;
    inn.residual = h.Residual(z, z_pred);
    inn.S = 0.5 * (S + S.transpose());
    const Eigen::LDLT<MeasurementCov> ldlt(inn.S);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0).all()) return std::nullopt;
    inn.nis = inn.residual.dot(ldlt.solve(inn.residual));
    if (Pxz_out) *Pxz_out = Pxz;
    return inn;
  }

  // Returns the innovation used, or nullopt when the innovation covariance was not positive definite
  // (the update is skipped: an expected failure, not an abort).
  template <typename MeasurementModel>
  std::optional<Innovation> Update(const MeasurementModel& h, const Measurement& z, const MeasurementCov& R) {
    Eigen::Matrix<double, N, M> Pxz;
    auto inn = Innovate(h, z, R, &Pxz);
    if (!inn) return std::nullopt;
    const Eigen::Matrix<double, N, M> K = inn->S.ldlt().solve(Pxz.transpose()).transpose();
    x_ += K * inn->residual;
    const StateCov P = P_ - K * inn->S * K.transpose();
    P_ = 0.5 * (P + P.transpose());
    return inn;
  }

 private:
  SigmaPoints MakeSigmaPoints() {
    StateCov L = Factor();
    SigmaPoints chi;
    chi.col(0) = x_;
    for (int i = 0; i < N; ++i) {
      chi.col(1 + i) = x_ + scale_ * L.col(i);
      chi.col(1 + N + i) = x_ - scale_ * L.col(i);
    }
    return chi;
  }

  StateCov Factor() {
    Eigen::LLT<StateCov> llt(P_);
    if (llt.info() == Eigen::Success) return llt.matrixL();
    // Repair: symmetrise, then add growing diagonal jitter until the factor succeeds.
    ++repairs_;
    StateCov P = 0.5 * (P_ + P_.transpose());
    double jitter = 1e-12 * std::max(P.trace(), 1e-12);
    for (int k = 0; k < 40; ++k, jitter *= 10.0) {
      const StateCov Pj = P + jitter * StateCov::Identity();
      llt.compute(Pj);
      if (llt.info() == Eigen::Success) {
        P_ = Pj;
        return llt.matrixL();
      }
    }
    // Hopeless (non-finite entries): fall back to the diagonal's magnitudes.
    P_ = P.diagonal().cwiseAbs().asDiagonal();
    P_ += StateCov::Identity() * 1e-9;
    return P_.cwiseSqrt();
  }

  State x_ = State::Zero();
  StateCov P_ = StateCov::Identity();
  double scale_ = 1.0;
  Eigen::Matrix<double, kSigmaPoints, 1> wm_, wc_;
  int repairs_ = 0;
};

}  // namespace eyecatch::estimator
