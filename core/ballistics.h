#pragma once
// Ball flight: gravity and optional quadratic air drag,
//   dp/dt = v,   dv/dt = g - k |v| v,   k = rho_air Cd A / (2 m).
// Without drag the flight is the closed-form quadratic (the report's internal model); with drag it is
// integrated by classical RK4 in steps of at most max_step_s. Templated on the scalar for autodiff.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace eyecatch {

struct BallisticParams {
  Eigen::Vector3d g_W{0.0, 0.0, -9.81};  // m/s^2
  double drag_k = 0.0;                    // 1/m; 0 means no drag
  double max_step_s = 0.005;

  static double DragK(double drag_coefficient, double radius_m, double mass_kg, double air_density = 1.204) {
    return 0.5 * air_density * drag_coefficient * 3.14159265358979323846 * radius_m * radius_m / mass_kg;
  }
};

template <typename T>
void PropagateBallistic(const BallisticParams& params, double dt, Eigen::Matrix<T, 3, 1>& p,
                        Eigen::Matrix<T, 3, 1>& v) {
  const Eigen::Matrix<T, 3, 1> g = params.g_W.template cast<T>();
  if (params.drag_k == 0.0) {
    p += v * T(dt) + T(0.5 * dt * dt) * g;
    v += g * T(dt);
    return;
  }
  using std::sqrt;
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(dt) / params.max_step_s)));
  const T h(dt / n);
  const T k(params.drag_k);
  auto accel = [&](const Eigen::Matrix<T, 3, 1>& vel) -> Eigen::Matrix<T, 3, 1> {
    return g - k * sqrt(vel.squaredNorm() + T(1e-30)) * vel;
  };
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix<T, 3, 1> k1v = accel(v), k1p = v;
    const Eigen::Matrix<T, 3, 1> k2v = accel(v + T(0.5) * h * k1v), k2p = v + T(0.5) * h * k1v;
    const Eigen::Matrix<T, 3, 1> k3v = accel(v + T(0.5) * h * k2v), k3p = v + T(0.5) * h * k2v;
    const Eigen::Matrix<T, 3, 1> k4v = accel(v + h * k3v), k4p = v + h * k3v;
    p += h / T(6) * (k1p + T(2) * k2p + T(2) * k3p + k4p);
    v += h / T(6) * (k1v + T(2) * k2v + T(2) * k3v + k4v);
  }
}

}  // namespace eyecatch
