#pragma once
// What a filter's measurement update reports: the innovation nu = z - z_pred (through the model's
// residual hook), its covariance S, and the normalised innovation squared NIS = nu^T S^-1 nu, which is
// chi-square with M degrees of freedom when the filter is consistent. `applied` is false when the NIS
// exceeded the gate bound the update was given (the state is then left as it was).

#include <Eigen/Core>

namespace eyecatch::estimator {

template <int M>
struct Innovation {
  Eigen::Matrix<double, M, 1> residual = Eigen::Matrix<double, M, 1>::Zero();
  Eigen::Matrix<double, M, M> S = Eigen::Matrix<double, M, M>::Identity();
  double nis = 0.0;
  bool applied = false;
};

}  // namespace eyecatch::estimator
