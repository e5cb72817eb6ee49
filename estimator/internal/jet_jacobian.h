#pragma once
// Forward-mode autodiff with Ceres Jets: the Jacobian of a function templated on its scalar, evaluated
// once with N dual numbers. Private to estimator/ (Ceres does not appear in a public header).

#include <ceres/jet.h>

#include <Eigen/Core>

namespace eyecatch::estimator::internal {

// df/dx at x for y = f(x), f: R^N -> R^M, f callable with Eigen::Matrix<ceres::Jet<double, N>, N, 1>.
template <int M, int N, typename F>
Eigen::Matrix<double, M, N> JetJacobian(const F& f, const Eigen::Matrix<double, N, 1>& x) {
  using Jet = ceres::Jet<double, N>;
  Eigen::Matrix<Jet, N, 1> xj;
  for (int i = 0; i < N; ++i) xj[i] = Jet(x[i], i);
  const Eigen::Matrix<Jet, M, 1> y = f(xj);
  Eigen::Matrix<double, M, N> J;
  for (int r = 0; r < M; ++r) J.row(r) = y[r].v.transpose();
  return J;
}

}  // namespace eyecatch::estimator::internal
