#pragma once
// Ceres residual of one sample of a submovement decomposition (motor/submovement_decomposition.h):
//   r_k = sum_i b_i v(t0_i, t_k, t0_i + T_i) - y_k            (D components)
// over N parameter blocks [t0_i, T_i, b_i (D)]. Private to motor: Ceres never leaves this module.

#include <vector>

#include <Eigen/Core>

#include "motor/min_jerk.h"

namespace eyecatch::motor::internal {

class SubmovementResidual {
 public:
  SubmovementResidual(double t_s, Eigen::VectorXd y, int submovements)
      : t_s_(t_s), y_(std::move(y)), n_(submovements) {}

  template <typename T>
  bool operator()(T const* const* blocks, T* residual) const {
    const int D = static_cast<int>(y_.size());
    for (int d = 0; d < D; ++d) residual[d] = T(-y_[d]);
    for (int i = 0; i < n_; ++i) {
      const T* p = blocks[i];
      const T bell = MinJerkVelocityT(p[0], p[1], t_s_);
      for (int d = 0; d < D; ++d) residual[d] += p[2 + d] * bell;
    }
    return true;
  }

 private:
  double t_s_;
  Eigen::VectorXd y_;
  int n_;
};

}  // namespace eyecatch::motor::internal
