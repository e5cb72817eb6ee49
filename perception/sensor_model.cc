#include "perception/sensor_model.h"

namespace eyecatch::perception {

double SensorModel::ChromaSigma(const Eigen::Vector3d& c) const {
  const double sum = c.sum();
  if (!noisy() || !(sum > 0.0)) return 0.0;
  // q = c / sum: d q / d c_j = (e_j - q) / sum, so Var summed over q's components is
  // sum_j Var(c_j) |e_j - q|^2 / sum^2, with |e_j - q|^2 = 1 - 2 q_j + |q|^2.
  const Eigen::Vector3d q = c / sum;
  double v = 0.0;
  for (int j = 0; j < 3; ++j) v += Variance(c[j]) * (1.0 - 2.0 * q[j] + q.squaredNorm());
  return std::sqrt(v) / sum;
}

double SensorModel::ClampedMean(double x) const {
  const double var = Variance(x);
  if (!(var > 0.0)) return std::clamp(x, 0.0, 1.0);
  // E[clamp(X, 0, 1)] = mu (Phi(b) - Phi(a)) + sigma (phi(a) - phi(b)) + 1 - Phi(b), a = -mu / sigma,
  // b = (1 - mu) / sigma.
  const double sigma = std::sqrt(var), a = -x / sigma, b = (1.0 - x) / sigma;
  auto Phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  auto phi = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * 3.14159265358979323846); };
  return x * (Phi(b) - Phi(a)) + sigma * (phi(a) - phi(b)) + 1.0 - Phi(b);
}

double SensorModel::Unclamp(double mean) const {
  if (!noisy()) return std::clamp(mean, 0.0, 1.0);
  // ClampedMean rises monotonically from x = 0 to 1: bisection (40 steps: below 1e-12).
  double lo = 0.0, hi = 1.0;
  if (mean <= ClampedMean(lo)) return 0.0;
  if (mean >= ClampedMean(hi)) return 1.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ClampedMean(mid) < mean ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

bool SensorModel::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(light_level >= 0.0)) return fail("sensor.light_level must be >= 0");
  if (!(read_noise_e >= 0.0)) return fail("sensor.read_noise_e must be >= 0");
  return true;
}

}  // namespace eyecatch::perception
