#pragma once
// An unscented Kalman filter templated on its sizes (state N, measurement M), after the report's
// Section 2 (Predict and Update equations) and van der Merwe's scaled sigma points: 2N + 1 points
//   chi_0 = x,  chi_i = x + c L_i,  chi_{N+i} = x - c L_i,   L L^T = P,  c = sqrt(N + lambda),
//   lambda = alpha^2 (N + kappa) - N,
//   Wm_0 = lambda / (N + lambda),  Wc_0 = Wm_0 + 1 - alpha^2 + beta,  Wm_i = Wc_i = 1 / (2 (N + lambda)),
// with the weights computed once, at construction.
//   Predict:  chi_i -> f(chi_i, dt);  x = sum Wm_i chi_i;  P = sum Wc_i (chi_i - x)(chi_i - x)^T + Q.
//   Update:   sigma points redrawn from the predicted (x, P); Z_i = h(chi_i); z = mean(Z, Wm);
//             S = sum Wc_i (Z_i - z)(Z_i - z)^T + R;  Pxz = sum Wc_i (chi_i - x)(Z_i - z)^T;
//             K = Pxz S^-1;  x += K nu;  P -= K S K^T,   nu = z_meas - z.
//   Iterated update (update_iterations > 1; the iterated posterior linearisation filter of
//   Garcia-Fernandez et al. 2015): redraw sigma points from the posterior (x_j, P_j), regress h on them
//   (A = Pxz_j^T P_j^-1, Omega = Pzz_j - A P_j A^T) and redo the update of the prior with the linear
//   model z = A x + b + e, e ~ N(0, Omega): S = A P A^T + Omega + R, K = P A^T S^-1. It matters when
//   the prediction is far from the measurement compared with how curved h is there.
// Differences and means of measurements go through the model's hooks (estimator/model_hooks.h), so
// angles wrap. The update takes the measurement's own covariance R and a gate: when the NIS
// nu^T S^-1 nu of the first linearisation exceeds max_nis the state is left alone and the
// innovation says so.
//
// Models are types: a process model has `State operator()(const State&, double dt) const`, a
// measurement model `Measurement operator()(const State&) const` (plus the optional hooks).
//
// Failure policy. The square root is a Cholesky factor. When P has lost positive definiteness
// (round-off over a long or badly conditioned run), it is repaired, never aborted: symmetrised, then
// the smallest diagonal jitter eps * I that lets the factor succeed is added, eps starting at 1e-12 of
// the mean diagonal and growing tenfold; a P with non-finite entries is replaced by the identity.
// Every repair is counted (repairs()). An innovation covariance that is not positive definite makes
// Update return nullopt (the measurement is skipped; the loop goes on).

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "core/check.h"
#include "estimator/innovation.h"
#include "estimator/model_hooks.h"

namespace eyecatch::estimator {

struct UkfOptions {
  double alpha = 1.0;  // spread of the sigma points (0, 1]
  double beta = 2.0;   // prior knowledge of the distribution (2 is optimal for a Gaussian)
  double kappa = 0.0;  // secondary scaling
  int update_iterations = 1;  // 1: the standard update; more: iterated posterior linearisation

  bool IsValid(int state_size, std::string* why) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    if (!(alpha > 0.0 && std::isfinite(alpha))) return fail("ukf alpha must be > 0");
    if (!std::isfinite(beta) || !std::isfinite(kappa)) return fail("ukf beta and kappa must be finite");
    if (!(alpha * alpha * (state_size + kappa) > 0.0)) return fail("ukf needs alpha^2 (N + kappa) > 0");
    if (update_iterations < 1) return fail("ukf update_iterations must be >= 1");
    return true;
  }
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
  using Weights = Eigen::Matrix<double, kSigmaPoints, 1>;

  explicit UnscentedKalmanFilter(const UkfOptions& options = {}) {
    std::string why;
    EYECATCH_CHECK(options.IsValid(N, &why), why);
    const double lambda = options.alpha * options.alpha * (N + options.kappa) - N;
    scale_ = std::sqrt(N + lambda);
    wm_.setConstant(1.0 / (2.0 * (N + lambda)));
    wc_ = wm_;
    wm_[0] = lambda / (N + lambda);
    wc_[0] = wm_[0] + 1.0 - options.alpha * options.alpha + options.beta;
    iterations_ = options.update_iterations;
  }

  void Reset(const State& x, const StateCov& P) {
    x_ = x;
    P_ = P;
  }
  const State& x() const { return x_; }
  const StateCov& P() const { return P_; }
  const Weights& mean_weights() const { return wm_; }
  const Weights& covariance_weights() const { return wc_; }
  int repairs() const { return repairs_; }

  template <typename ProcessModel>
  void Predict(const ProcessModel& f, double dt, const StateCov& Q) {
    SigmaPoints chi = MakeSigmaPoints();
    ModelPropagate(f, chi, dt);
    x_ = chi * wm_;
    const SigmaPoints d = chi.colwise() - x_;
    // Small fixed sizes: coefficient-wise products (lazyProduct) beat Eigen's blocked GEMM here.
    const SigmaPoints d_w = d * wc_.asDiagonal();
    const StateCov P = d_w.lazyProduct(d.transpose()) + Q;
    P_ = 0.5 * (P + P.transpose());
  }

  // The unscented transform of the current belief through g (no noise added): the mean and
  // covariance of y = g(x), exact for affine g.
  template <int K, typename G>
  void Transform(const G& g, Eigen::Matrix<double, K, 1>* mean, Eigen::Matrix<double, K, K>* cov) {
    const SigmaPoints chi = MakeSigmaPoints();
    Eigen::Matrix<double, K, kSigmaPoints> Y;
    for (int i = 0; i < kSigmaPoints; ++i) Y.col(i) = g(State(chi.col(i)));
    *mean = ModelMean(g, Y, wm_);
    Eigen::Matrix<double, K, kSigmaPoints> d;
    for (int i = 0; i < kSigmaPoints; ++i) d.col(i) = ModelResidual(g, Eigen::Matrix<double, K, 1>(Y.col(i)), *mean);
    *cov = (d * wc_.asDiagonal()).lazyProduct(d.transpose());
  }

  // Updates with measurement z of covariance R unless its NIS exceeds max_nis. nullopt when the
  // innovation covariance is not positive definite (nothing is changed). The NIS and the gate are
  // those of the first (standard) linearisation.
  template <typename MeasurementModel>
  std::optional<Innovation<M>> Update(const MeasurementModel& h, const Measurement& z, const MeasurementCov& R,
                                      double max_nis = std::numeric_limits<double>::infinity()) {
    const SigmaPoints chi = MakeSigmaPoints(x_, P_);
    Regression reg = Regress(h, chi, x_);
    MeasurementCov S = reg.Pzz + R;
    S = 0.5 * (S + S.transpose());
    Eigen::LLT<MeasurementCov> llt(S);
    if (llt.info() != Eigen::Success) return std::nullopt;
    // S is positive definite (checked) and small: its closed-form inverse once beats repeated solves.
    const MeasurementCov S_inv = S.inverse();
    Innovation<M> inn;
    inn.residual = ModelResidual(h, z, reg.z);
    inn.S = S;
    inn.nis = inn.residual.dot(S_inv * inn.residual);
    if (!(inn.nis <= max_nis)) return inn;
    Eigen::Matrix<double, N, M> K = reg.Pxz.lazyProduct(S_inv);
    State x = x_ + K * inn.residual;
    StateCov P = P_ - K.lazyProduct(reg.Pxz.transpose());  // = P - K S K^T, as K S = Pxz
    // Iterated posterior linearisation (Garcia-Fernandez et al. 2015): the statistical linear
    // regression z ~ A x + b + e, e ~ N(0, Omega), of h over the current posterior, then the prior's
    // Kalman update with it. Iteration 0 above is the standard update.
    for (int j = 1; j < iterations_; ++j) {
      P = 0.5 * (P + P.transpose());
      const SigmaPoints chi_j = MakeSigmaPoints(x, P);
      reg = Regress(h, chi_j, x);
      const Eigen::LLT<StateCov> llt_P(P);
      if (llt_P.info() != Eigen::Success) break;
      const Eigen::Matrix<double, M, N> A = llt_P.solve(reg.Pxz).transpose();
      const MeasurementCov Omega = reg.Pzz - A * P * A.transpose();
      const Eigen::Matrix<double, N, M> PAt = P_ * A.transpose();
      MeasurementCov S_j = A * PAt + Omega + R;
      S_j = 0.5 * (S_j + S_j.transpose());
      llt.compute(S_j);
      if (llt.info() != Eigen::Success) break;
      K = llt.solve(PAt.transpose()).transpose();
      const Measurement nu = ModelResidual(h, z, reg.z) - A * (x_ - x);
      x = x_ + K * nu;
      P = P_ - K * S_j * K.transpose();
    }
    x_ = x;
    P_ = 0.5 * (P + P.transpose());
    inn.applied = true;
    return inn;
  }

 private:
  // Moments of h over sigma points chi of mean x: the mean z, Pzz and Pxz (no noise added).
  struct Regression {
    Measurement z;
    MeasurementCov Pzz;
    Eigen::Matrix<double, N, M> Pxz;
  };
  template <typename MeasurementModel>
  Regression Regress(const MeasurementModel& h, const SigmaPoints& chi, const State& x) const {
    Eigen::Matrix<double, M, kSigmaPoints> Z;
    for (int i = 0; i < kSigmaPoints; ++i) Z.col(i) = h(State(chi.col(i)));
    Regression r;
    r.z = ModelMean(h, Z, wm_);
    Eigen::Matrix<double, M, kSigmaPoints> dz;
    for (int i = 0; i < kSigmaPoints; ++i) dz.col(i) = ModelResidual(h, Measurement(Z.col(i)), r.z);
    const Eigen::Matrix<double, M, kSigmaPoints> dz_w = dz * wc_.asDiagonal();
    r.Pzz = dz_w.lazyProduct(dz.transpose());
    r.Pxz = (chi.colwise() - x).lazyProduct(dz_w.transpose());
    return r;
  }

  SigmaPoints MakeSigmaPoints() { return MakeSigmaPoints(x_, P_); }
  SigmaPoints MakeSigmaPoints(const State& x, StateCov& P) {
    const StateCov L = Factor(P);
    SigmaPoints chi;
    chi.col(0) = x;
    chi.template middleCols<N>(1) = (scale_ * L).colwise() + x;
    chi.template rightCols<N>(N) = (-scale_ * L).colwise() + x;
    return chi;
  }

  // The Cholesky factor of P, repairing P in place when it is not positive definite (see the header).
  StateCov Factor(StateCov& P_io) {
    if (!P_io.allFinite()) {  // LLT would "succeed" on NaN
      ++repairs_;
      P_io.setIdentity();
      return StateCov::Identity();
    }
    Eigen::LLT<StateCov> llt(P_io);
    if (llt.info() == Eigen::Success) return llt.matrixL();
    ++repairs_;
    const StateCov P = 0.5 * (P_io + P_io.transpose());
    double jitter = 1e-12 * std::max(P.diagonal().cwiseAbs().mean(), std::numeric_limits<double>::min());
    for (int k = 0; k < 60; ++k, jitter *= 10.0) {
      const StateCov Pj = P + jitter * StateCov::Identity();
      llt.compute(Pj);
      if (llt.info() == Eigen::Success) {
        P_io = Pj;
        return llt.matrixL();
      }
    }
    P_io.setIdentity();
    return StateCov::Identity();
  }

  State x_ = State::Zero();
  StateCov P_ = StateCov::Identity();
  double scale_ = 1.0;
  int iterations_ = 1;
  Weights wm_, wc_;
  int repairs_ = 0;
};

}  // namespace eyecatch::estimator
