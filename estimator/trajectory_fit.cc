#include "estimator/trajectory_fit.h"

#include <ceres/jet.h>
#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "core/eye_coordinates.h"
#include "estimator/ball_models.h"
#include "estimator/chi_square.h"

namespace eyecatch::estimator {
namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

double ScalarPart(double x) { return x; }
template <typename T, int N>
double ScalarPart(const ceres::Jet<T, N>& x) {
  return x.a;
}

// One measurement, ready for the residual: its frame, value and whitening L^-1 (R = L L^T).
struct Prepared {
  double t_s;
  Eigen::Matrix3d R_EW;
  Eigen::Vector3d p_EW;
  Eigen::Vector3d z;
  Eigen::Matrix3d L_inv;
};

// All whitened residuals in one block; the flight is integrated once, in time order.
struct Residuals {
  const std::vector<Prepared>* ms;
  BallisticParams model;
  double t0_s;

  int NumResiduals() const { return 3 * static_cast<int>(ms->size()); }

  template <typename T>
  bool operator()(const T* x, T* r) const {
    Eigen::Matrix<T, 3, 1> p(x[0], x[1], x[2]), v(x[3], x[4], x[5]);
    double t = t0_s;
    for (std::size_t i = 0; i < ms->size(); ++i) {
      const Prepared& m = (*ms)[i];
      if (m.t_s > t) PropagateBallistic(model, m.t_s - t, p, v);
      t = m.t_s;
      const Eigen::Matrix<T, 3, 1> p_E = m.R_EW.cast<T>() * p + m.p_EW.cast<T>();
      Eigen::Matrix<T, 3, 1> d = m.z.cast<T>() - EyeSphericalFromPoint<T>(p_E);
      for (int k = 0; k < 2; ++k) d[k] -= T(kTwoPi * std::round(ScalarPart(d[k]) / kTwoPi));
      const Eigen::Matrix<T, 3, 1> w = m.L_inv.cast<T>() * d;
      for (int k = 0; k < 3; ++k) r[3 * i + k] = w[k];
    }
    return true;
  }
};

using AutoDiff = ceres::TinySolverAutoDiffFunction<Residuals, Eigen::Dynamic, 6>;

// The gravity-only quadratic through the Cartesian conversions, by weighted linear least squares.
bool LinearGuess(const std::vector<BallMeasurement>& ms, double t0, const Eigen::Vector3d& g_W, Vector6d* x0) {
  Matrix6d N = Matrix6d::Zero();
  Vector6d b = Vector6d::Zero();
  for (const auto& m : ms) {
    const ConvertedMeasurement c = ConvertToWorld(m);
    const double tau = m.t_s - t0;
    Eigen::Matrix<double, 3, 6> A;
    A << Eigen::Matrix3d::Identity(), tau * Eigen::Matrix3d::Identity();
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(c.R_W);
    if (ldlt.info() != Eigen::Success) return false;
    const Eigen::Matrix<double, 3, 6> WA = ldlt.solve(A);
    N += A.transpose() * WA;
    b += WA.transpose() * (c.p_W - 0.5 * tau * tau * g_W);
  }
  const Eigen::LDLT<Matrix6d> ldlt(N);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0).all()) return false;
  *x0 = ldlt.solve(b);
  return x0->allFinite();
}

struct Solved {
  Vector6d x;
  double cost;
  int iterations;
  bool converged;
};

Solved Solve(const std::vector<Prepared>& ms, const BallisticParams& model, double t0, const Vector6d& guess,
             int max_iterations) {
  const Residuals residuals{&ms, model, t0};
  const AutoDiff f(residuals);
  ceres::TinySolver<AutoDiff> solver;
  solver.options.max_num_iterations = max_iterations;
  Vector6d x = guess;
  const auto& summary = solver.Solve(f, &x);
  const bool converged = summary.status != ceres::TinySolver<AutoDiff>::HIT_MAX_ITERATIONS && x.allFinite();
  return {x, summary.final_cost, summary.iterations, converged};
}

}  // namespace

bool TrajectoryFitOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(outlier_probability > 0 && outlier_probability <= 1)) return fail("outlier_probability must be in (0, 1]");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  return true;
}

Vector6d TrajectoryFit::StateAt(double t_s) const {
  Eigen::Vector3d p = x0.head<3>(), v = x0.tail<3>();
  PropagateBallistic(model, t_s - t0_s, p, v);
  Vector6d x;
  x << p, v;
  return x;
}

TrajectoryFit FitTrajectory(const std::vector<BallMeasurement>& measurements, const TrajectoryFitOptions& options) {
  TrajectoryFit fit;
  fit.model = options.model;
  std::string why;
  if (!options.IsValid(&why)) {
    fit.reason = why;
    return fit;
  }
  std::vector<BallMeasurement> ms = measurements;
  std::stable_sort(ms.begin(), ms.end(), [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
  if (ms.size() < 2) {
    fit.reason = "fewer than two measurements";
    return fit;
  }
  fit.t0_s = ms.front().t_s;
  Vector6d guess;
  if (!LinearGuess(ms, fit.t0_s, options.model.g_W, &guess)) {
    fit.reason = "singular linear fit";
    return fit;
  }
  std::vector<Prepared> prepared;
  prepared.reserve(ms.size());
  for (const auto& m : ms) {
    const Eigen::LLT<Eigen::Matrix3d> llt(m.R);
    if (llt.info() != Eigen::Success) continue;
    const Eigen::Isometry3d X_EW = m.X_WE.inverse();
    const Eigen::Matrix3d L = llt.matrixL();
    prepared.push_back({m.t_s, X_EW.linear(), X_EW.translation(), m.z, L.inverse()});
  }
  Solved s = Solve(prepared, options.model, fit.t0_s, guess, options.max_iterations);
  fit.iterations = s.iterations;
  // Drop the outliers of the first solution and fit again.
  const double bound = ChiSquareQuantile(options.outlier_probability, 3);
  if (std::isfinite(bound) && s.converged) {
    Eigen::VectorXd r(3 * prepared.size());
    Residuals{&prepared, options.model, fit.t0_s}(s.x.data(), r.data());
    std::vector<Prepared> kept;
    for (std::size_t i = 0; i < prepared.size(); ++i) {
      if (r.segment<3>(3 * i).squaredNorm() <= bound) kept.push_back(prepared[i]);
    }
    fit.outliers = static_cast<int>(prepared.size() - kept.size());
    if (fit.outliers > 0 && kept.size() >= 2) {
      prepared = std::move(kept);
      s = Solve(prepared, options.model, fit.t0_s, s.x, options.max_iterations);
      fit.iterations += s.iterations;
    } else {
      fit.outliers = 0;
    }
  }
  if (!s.converged) {
    fit.reason = "no convergence";
    return fit;
  }
  // Covariance of x0 from the Jacobian at the solution.
  const Residuals residuals{&prepared, options.model, fit.t0_s};
  const AutoDiff f(residuals);
  Eigen::VectorXd r(f.NumResiduals());
  Eigen::MatrixXd J(f.NumResiduals(), 6);
  f(s.x.data(), r.data(), J.data());
  const Matrix6d JtJ = J.transpose() * J;
  const Eigen::LLT<Matrix6d> llt(JtJ);
  if (llt.info() != Eigen::Success) {
    fit.reason = "singular information matrix";
    return fit;
  }
  fit.ok = true;
  fit.x0 = s.x;
  fit.P0 = llt.solve(Matrix6d::Identity());
  fit.measurements = static_cast<int>(prepared.size());
  fit.cost = s.cost;
  return fit;
}

}  // namespace eyecatch::estimator
