#pragma once
// How the filters ask their models for differences, means and batches, so that angles can wrap and
// cheap models can run on all sigma points at once.
//
// A measurement model may define
//   Measurement Residual(const Measurement& a, const Measurement& b) const;   // a - b, wrapped
//   Measurement Mean(const Eigen::Matrix<double, M, K>& Z, const Eigen::Matrix<double, K, 1>& w) const;
// Without Residual the difference is a - b. Without Mean the weighted mean is taken about the first
// column through the residual, Z_0 + sum_i w_i Residual(Z_i, Z_0), which is the plain weighted sum
// when Residual is a - b (the weights sum to one) and the circular-safe mean for angles closer than pi
// to Z_0. Filters call only these two functions, never a - b on measurements.
//
// A process model may define
//   template <int K> void PropagateColumns(Eigen::Matrix<double, N, K>& X, double dt) const;
// advancing every column of X in place (the same values as calling it on each column); without it the
// filter calls the model column by column.

#include <Eigen/Core>

namespace eyecatch::estimator {

template <typename Model, typename Vector>
Vector ModelResidual(const Model& model, const Vector& a, const Vector& b) {
  if constexpr (requires { model.Residual(a, b); }) {
    return model.Residual(a, b);
  } else {
    return a - b;
  }
}

template <typename Model, int M, int K>
Eigen::Matrix<double, M, 1> ModelMean(const Model& model, const Eigen::Matrix<double, M, K>& Z,
                                      const Eigen::Matrix<double, K, 1>& w) {
  if constexpr (requires { model.Mean(Z, w); }) {
    return model.Mean(Z, w);
  } else if constexpr (requires { model.Residual(Eigen::Matrix<double, M, 1>(), Eigen::Matrix<double, M, 1>()); }) {
    const Eigen::Matrix<double, M, 1> ref = Z.col(0);
    Eigen::Matrix<double, M, 1> offset = Eigen::Matrix<double, M, 1>::Zero();
    for (int i = 0; i < K; ++i) offset += w[i] * model.Residual(Eigen::Matrix<double, M, 1>(Z.col(i)), ref);
    return ref + offset;
  } else {
    return Z * w;
  }
}

template <typename Model, int N, int K>
void ModelPropagate(const Model& f, Eigen::Matrix<double, N, K>& X, double dt) {
  if constexpr (requires { f.PropagateColumns(X, dt); }) {
    f.PropagateColumns(X, dt);
  } else {
    for (int i = 0; i < K; ++i) X.col(i) = f(Eigen::Matrix<double, N, 1>(X.col(i)), dt);
  }
}

}  // namespace eyecatch::estimator
