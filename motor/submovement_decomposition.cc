#include "motor/submovement_decomposition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <ceres/ceres.h>

#include "core/check.h"
#include "core/random.h"
#include "motor/internal/submovement_residual.h"

namespace eyecatch::motor {
namespace {

// Full width at half height of Eq. (2), as a share of the duration: s (1 - s) = 1 / sqrt(32).
constexpr double kHalfHeightWidth = 0.5411961001461970;

using Blocks = std::vector<std::vector<double>>;  // per submovement: t0, T, b (D)

double Clamp(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }

// The profile's size per sample: the speed (for a speed profile, its positive part).
std::vector<double> Magnitude(const Eigen::MatrixXd& y, bool nonnegative) {
  std::vector<double> m(y.rows());
  for (Eigen::Index k = 0; k < y.rows(); ++k) m[k] = nonnegative && y.cols() == 1 ? std::max(0.0, y(k, 0)) : y.row(k).norm();
  return m;
}

std::vector<double> Block(double t0, double T, const Eigen::VectorXd& b) {
  std::vector<double> p{t0, T};
  p.insert(p.end(), b.data(), b.data() + b.size());
  return p;
}

// Start 0: one bell on each of the N largest peaks of the (lightly smoothed) profile.
Blocks PeakStart(const std::vector<double>& t, const Eigen::MatrixXd& y, const DecompositionOptions& o) {
  const int n = static_cast<int>(t.size());
  const std::vector<double> raw = Magnitude(y, o.nonnegative);
  std::vector<double> m(n);
  for (int k = 0; k < n; ++k) m[k] = (raw[std::max(k - 1, 0)] + 2 * raw[k] + raw[std::min(k + 1, n - 1)]) / 4;
  std::vector<int> peaks;
  for (int k = 0; k < n; ++k) {
    if ((k == 0 || m[k] >= m[k - 1]) && (k == n - 1 || m[k] > m[k + 1]) && m[k] > 0) peaks.push_back(k);
  }
  std::stable_sort(peaks.begin(), peaks.end(), [&](int a, int b) { return m[a] > m[b]; });
  Blocks blocks;
  const double span = t.back() - t.front();
  for (int i = 0; i < o.submovements; ++i) {
    double t_peak, T;
    int k;
    if (i < static_cast<int>(peaks.size())) {
      k = peaks[i];
      // Half-height width of this peak.
      int lo = k, hi = k;
      while (lo > 0 && m[lo] > m[k] / 2) --lo;
      while (hi < n - 1 && m[hi] > m[k] / 2) ++hi;
      t_peak = t[k];
      T = (t[hi] - t[lo]) / kHalfHeightWidth;
    } else {  // fewer peaks than submovements: spread the rest evenly
      t_peak = t.front() + span * (i + 0.5) / o.submovements;
      k = static_cast<int>(std::lower_bound(t.begin(), t.end(), t_peak) - t.begin());
      k = std::min(k, n - 1);
      T = span / o.submovements;
    }
    T = Clamp(T, o.min_duration_s, o.max_duration_s);
    blocks.push_back(Block(t_peak - T / 2, T, y.row(k).transpose() * (T / 1.875)));
  }
  return blocks;
}

// Other starts: random onsets and durations, amplitudes from the profile at the bell's middle.
Blocks RandomStart(const std::vector<double>& t, const Eigen::MatrixXd& y, const DecompositionOptions& o, int start) {
  RandomStream rng(o.seed, StreamPurpose::kDecompositionStart, {static_cast<std::uint64_t>(start)});
  const double span = t.back() - t.front();
  const double T_hi = std::max(o.min_duration_s, std::min(o.max_duration_s, span));
  Blocks blocks;
  for (int i = 0; i < o.submovements; ++i) {
    const double T = std::exp(rng.Uniform(std::log(o.min_duration_s), std::log(T_hi)));
    const double t0 = rng.Uniform(t.front() - T / 2, t.back() - T / 2);
    int k = static_cast<int>(std::lower_bound(t.begin(), t.end(), t0 + T / 2) - t.begin());
    k = std::min(std::max(k, 0), static_cast<int>(t.size()) - 1);
    Eigen::VectorXd b = y.row(k).transpose() * (T / 1.875 * rng.Uniform(0.5, 1.5));
    if (o.nonnegative) b = b.cwiseAbs();
    blocks.push_back(Block(t0, T, b));
  }
  return blocks;
}

// Solves one start in place; returns the final cost (half the sum of squared residuals).
double Solve(const std::vector<double>& t, const Eigen::MatrixXd& y, const DecompositionOptions& o, Blocks& blocks) {
  const int D = static_cast<int>(y.cols());
  ceres::Problem problem;
  std::vector<double*> pointers;
  for (auto& b : blocks) pointers.push_back(b.data());
  for (std::size_t k = 0; k < t.size(); ++k) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<internal::SubmovementResidual, 8>(
        new internal::SubmovementResidual(t[k], y.row(k).transpose(), o.submovements));
    for (int i = 0; i < o.submovements; ++i) cost->AddParameterBlock(2 + D);
    cost->SetNumResiduals(D);
    problem.AddResidualBlock(cost, nullptr, pointers);
  }
  for (double* p : pointers) {
    problem.SetParameterLowerBound(p, 0, t.front() - o.max_duration_s);
    problem.SetParameterUpperBound(p, 0, t.back());
    problem.SetParameterLowerBound(p, 1, o.min_duration_s);
    problem.SetParameterUpperBound(p, 1, o.max_duration_s);
    if (o.nonnegative) {
      for (int d = 0; d < D; ++d) problem.SetParameterLowerBound(p, 2 + d, 0.0);
    }
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = o.max_iterations;
  options.function_tolerance = 1e-12;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return summary.final_cost;
}

}  // namespace

bool DecompositionOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (submovements < 1 || submovements > 64) return fail("submovements must be in [1, 64]");
  if (starts < 1) return fail("starts must be at least 1");
  if (!(min_duration_s > 0 && max_duration_s >= min_duration_s)) return fail("need 0 < min_duration_s <= max_duration_s");
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  return true;
}

Eigen::MatrixXd Decomposition::EvaluateOne(int i, const std::vector<double>& t) const {
  const FittedSubmovement& s = submovements.at(i);
  Eigen::MatrixXd v(t.size(), s.b.size());
  for (std::size_t k = 0; k < t.size(); ++k) v.row(k) = s.b.transpose() * MinJerkVelocity(s.onset_s, s.end_s(), t[k]);
  return v;
}

Eigen::MatrixXd Decomposition::Evaluate(const std::vector<double>& t) const {
  const Eigen::Index D = submovements.empty() ? 1 : submovements.front().b.size();
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(t.size(), D);
  for (std::size_t i = 0; i < submovements.size(); ++i) v += EvaluateOne(static_cast<int>(i), t);
  return v;
}

Decomposition DecomposeSubmovements(const std::vector<double>& t, const Eigen::MatrixXd& y,
                                    const DecompositionOptions& o) {
  std::string why;
  EYECATCH_CHECK(o.IsValid(&why), why);
  EYECATCH_CHECK(static_cast<Eigen::Index>(t.size()) == y.rows() && y.cols() >= 1 && y.cols() <= 6,
                 "one row of 1 to 6 components per sample");
  EYECATCH_CHECK(static_cast<int>(t.size()) >= 3 * o.submovements + 1, "too few samples for the submovements");
  for (std::size_t k = 1; k < t.size(); ++k) EYECATCH_CHECK(t[k] > t[k - 1], "sample times must increase");

  Decomposition best;
  double best_cost = std::numeric_limits<double>::infinity();
  Blocks best_blocks;
  for (int start = 0; start < o.starts; ++start) {
    Blocks blocks = start == 0 ? PeakStart(t, y, o) : RandomStart(t, y, o, start);
    const double cost = Solve(t, y, o, blocks);
    if (cost < best_cost) {
      best_cost = cost;
      best_blocks = blocks;
      best.best_start = start;
    }
  }
  best.starts = o.starts;
  const int D = static_cast<int>(y.cols());
  for (const auto& p : best_blocks) {
    FittedSubmovement s;
    s.onset_s = p[0];
    s.duration_s = p[1];
    s.b = Eigen::Map<const Eigen::VectorXd>(p.data() + 2, D);
    best.submovements.push_back(s);
  }
  std::stable_sort(best.submovements.begin(), best.submovements.end(),
                   [](const FittedSubmovement& a, const FittedSubmovement& b) { return a.onset_s < b.onset_s; });
  const Eigen::MatrixXd r = y - best.Evaluate(t);
  best.rms_residual = std::sqrt(r.squaredNorm() / static_cast<double>(r.size()));
  const double energy = y.squaredNorm();
  best.relative_residual = energy > 0 ? r.squaredNorm() / energy : 0.0;
  return best;
}

}  // namespace eyecatch::motor
