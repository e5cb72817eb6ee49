#pragma once
// Ceres residual of one sample of a submovement decomposition (motor/submovement_decomposition.h):
//   velocity:  r_k = sum_i b_i v(t0_i, t_k, t0_i + T_i) - y_k                   (Eq. 3)
//   position:  r_k = x_0 + sum_i b_i P(t0_i, t0_i + T_i, t_k) - y_k             (its integral)
// with D components, over N parameter blocks [m_i, T_i, b_i (D)], m_i = t0_i + T_i / 2 the bell's middle
// (its peak), and for positions one more block x_0 (D). Private to motor: Ceres never leaves this module.

#include <vector>

#include <Eigen/Core>

#include "motor/min_jerk.h"

namespace eyecatch::motor::internal {

class SubmovementResidual {
 public:
  SubmovementResidual(double t_s, Eigen::VectorXd y, int submovements, bool position)
      : t_s_(t_s), y_(std::move(y)), n_(submovements), position_(position) {}

  template <typename T>
  bool operator()(T const* const* blocks, T* residual) const {
    const int D = static_cast<int>(y_.size());
    for (int d = 0; d < D; ++d) residual[d] = position_ ? blocks[n_][d] - T(y_[d]) : T(-y_[d]);
    for (int i = 0; i < n_; ++i) {
      const T* p = blocks[i];
      const T t0 = p[0] - T(0.5) * p[1];
      const T shape = position_ ? MinJerkPositionT(t0, p[1], t_s_) : MinJerkVelocityT(t0, p[1], t_s_);
      for (int d = 0; d < D; ++d) residual[d] += p[2 + d] * shape;
    }
    return true;
  }

 private:
  double t_s_;
  Eigen::VectorXd y_;
  int n_;
  bool position_;
};

}  // namespace eyecatch::motor::internal
