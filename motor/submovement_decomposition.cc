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

// Per submovement: the bell's middle m = t0 + T / 2, T, b (D). The middle is bounded to the recording:
// a submovement whose peak lies outside it cannot be told apart.
using Blocks = std::vector<std::vector<double>>;

double Clamp(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }

// Velocity by central differences (one-sided at the ends): only to place the starting guesses of a
// position fit.
Eigen::MatrixXd Differentiate(const std::vector<double>& t, const Eigen::MatrixXd& x) {
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd v(n, x.cols());
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index a = std::max<Eigen::Index>(k - 1, 0), b = std::min<Eigen::Index>(k + 1, n - 1);
    v.row(k) = (x.row(b) - x.row(a)) / (t[b] - t[a]);
  }
  return v;
}

// The profile's size per sample: the speed (for a speed profile, its positive part).
std::vector<double> Magnitude(const Eigen::MatrixXd& y, bool nonnegative) {
  std::vector<double> m(y.rows());
  for (Eigen::Index k = 0; k < y.rows(); ++k) m[k] = nonnegative && y.cols() == 1 ? std::max(0.0, y(k, 0)) : y.row(k).norm();
  return m;
}

std::vector<double> Block(double t0, double T, const Eigen::VectorXd& b) {
  std::vector<double> p{t0 + T / 2, T};
  p.insert(p.end(), b.data(), b.data() + b.size());
  return p;
}

// The lightly smoothed size of a velocity profile, and its local maxima, largest first.
std::vector<int> Peaks(const Eigen::MatrixXd& v, bool nonnegative, std::vector<double>* size) {
  const int n = static_cast<int>(v.rows());
  const std::vector<double> raw = Magnitude(v, nonnegative);
  std::vector<double>& m = *size;
  m.resize(n);
  for (int k = 0; k < n; ++k) m[k] = (raw[std::max(k - 1, 0)] + 2 * raw[k] + raw[std::min(k + 1, n - 1)]) / 4;
  std::vector<int> peaks;
  for (int k = 0; k < n; ++k) {
    if ((k == 0 || m[k] >= m[k - 1]) && (k == n - 1 || m[k] > m[k + 1]) && m[k] > 0) peaks.push_back(k);
  }
  std::stable_sort(peaks.begin(), peaks.end(), [&](int a, int b) { return m[a] > m[b]; });
  return peaks;
}

// The full width at half height of the peak at k, as a bell's duration.
double PeakDuration(const std::vector<double>& t, const std::vector<double>& m, int k, const DecompositionOptions& o) {
  const int n = static_cast<int>(t.size());
  int lo = k, hi = k;
  while (lo > 0 && m[lo] > m[k] / 2) --lo;
  while (hi < n - 1 && m[hi] > m[k] / 2) ++hi;
  return Clamp((t[hi] - t[lo]) / kHalfHeightWidth, o.min_duration_s, o.max_duration_s);
}

// The velocity the blocks compose at the samples.
Eigen::MatrixXd BlocksVelocity(const std::vector<double>& t, const Blocks& blocks, int D) {
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(t.size()), D);
  for (const auto& p : blocks) {
    const Eigen::Map<const Eigen::VectorXd> b(p.data() + 2, D);
    for (std::size_t k = 0; k < t.size(); ++k) v.row(k) += b.transpose() * MinJerkVelocityT(p[0] - p[1] / 2, p[1], t[k]);
  }
  return v;
}

// Start 0: one bell on each of the N largest peaks of the profile.
Blocks PeakStart(const std::vector<double>& t, const Eigen::MatrixXd& y, const DecompositionOptions& o) {
  const int n = static_cast<int>(t.size());
  std::vector<double> m;
  const std::vector<int> peaks = Peaks(y, o.nonnegative, &m);
  Blocks blocks;
  const double span = t.back() - t.front();
  for (int i = 0; i < o.submovements; ++i) {
    double t_peak, T;
    int k;
    if (i < static_cast<int>(peaks.size())) {
      k = peaks[i];
      t_peak = t[k];
      T = PeakDuration(t, m, k, o);
    } else {  // fewer peaks than submovements: spread the rest evenly
      t_peak = t.front() + span * (i + 0.5) / o.submovements;
      k = static_cast<int>(std::lower_bound(t.begin(), t.end(), t_peak) - t.begin());
      k = std::min(k, n - 1);
      T = span / o.submovements;
    }
    T = Clamp(T, o.min_duration_s, o.max_duration_s);
    blocks.push_back(Block(Clamp(t_peak, t.front(), t.back()) - T / 2, T, y.row(k).transpose() * (T / 1.875)));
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
    const double t0 = rng.Uniform(t.front(), t.back()) - T / 2;
    int k = static_cast<int>(std::lower_bound(t.begin(), t.end(), t0 + T / 2) - t.begin());
    k = std::min(std::max(k, 0), static_cast<int>(t.size()) - 1);
    Eigen::VectorXd b = y.row(k).transpose() * (T / 1.875 * rng.Uniform(0.5, 1.5));
    if (o.nonnegative) b = b.cwiseAbs();
    blocks.push_back(Block(t0, T, b));
  }
  return blocks;
}

// Odd starts: a jolt of the best fit so far (basin hopping): every bell's middle moves by
// ~30 ms, its duration and vector by ~15%, and the weakest bell is moved: every other time onto the
// largest peak of what the best fit leaves unexplained, else to a random place.
Blocks JoltStart(const std::vector<double>& t, const Eigen::MatrixXd& v, const Blocks& best,
                 const DecompositionOptions& o, int start) {
  RandomStream rng(o.seed, StreamPurpose::kDecompositionStart, {static_cast<std::uint64_t>(start)});
  Blocks blocks = best;
  std::size_t weakest = 0;
  double weakest_norm = INFINITY;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    auto& p = blocks[i];
    double norm = 0;
    for (std::size_t d = 2; d < p.size(); ++d) norm += p[d] * p[d];
    if (norm < weakest_norm) weakest_norm = norm, weakest = i;
    p[0] = Clamp(p[0] + 0.03 * rng.Normal(), t.front(), t.back());
    p[1] = Clamp(p[1] * std::exp(0.15 * rng.Normal()), o.min_duration_s, o.max_duration_s);
    for (std::size_t d = 2; d < p.size(); ++d) p[d] *= 1.0 + 0.15 * rng.Normal();
    if (o.nonnegative) {
      for (std::size_t d = 2; d < p.size(); ++d) p[d] = std::max(p[d], 0.0);
    }
  }
  if ((start / 2) % 2 == 0) {
    std::vector<double> m;
    const Eigen::MatrixXd r = v - BlocksVelocity(t, best, static_cast<int>(v.cols()));
    const std::vector<int> peaks = Peaks(r, o.nonnegative, &m);
    if (!peaks.empty()) {
      const int k = peaks.front();
      const double T = PeakDuration(t, m, k, o);
      Eigen::VectorXd b = r.row(k).transpose() * (T / 1.875);
      if (o.nonnegative) b = b.cwiseMax(0.0);
      blocks[weakest] = Block(t[k] - T / 2, T, b);
      return blocks;
    }
  }
  blocks[weakest][0] = rng.Uniform(t.front(), t.back());
  return blocks;
}

// Solves one start in place (x0: the starting position of a position fit); returns the final cost (half
// the sum of squared residuals).
double Solve(const std::vector<double>& t, const Eigen::MatrixXd& y, const DecompositionOptions& o, Blocks& blocks,
             Eigen::VectorXd& x0) {
  const int D = static_cast<int>(y.cols());
  ceres::Problem problem;
  std::vector<double*> pointers;
  for (auto& b : blocks) pointers.push_back(b.data());
  if (o.position) pointers.push_back(x0.data());
  for (std::size_t k = 0; k < t.size(); ++k) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<internal::SubmovementResidual, 8>(
        new internal::SubmovementResidual(t[k], y.row(k).transpose(), o.submovements, o.position));
    for (int i = 0; i < o.submovements; ++i) cost->AddParameterBlock(2 + D);
    if (o.position) cost->AddParameterBlock(D);
    cost->SetNumResiduals(D);
    problem.AddResidualBlock(cost, nullptr, pointers);
  }
  for (int i = 0; i < o.submovements; ++i) {
    double* p = pointers[i];
    problem.SetParameterLowerBound(p, 0, t.front());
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
  if (position && nonnegative) return fail("a position fit has signed displacements");
  return true;
}

Eigen::MatrixXd Decomposition::VelocityOne(int i, const std::vector<double>& t) const {
  const FittedSubmovement& s = submovements.at(i);
  Eigen::MatrixXd v(t.size(), s.b.size());
  for (std::size_t k = 0; k < t.size(); ++k) v.row(k) = s.b.transpose() * MinJerkVelocity(s.onset_s, s.end_s(), t[k]);
  return v;
}

Eigen::MatrixXd Decomposition::Velocity(const std::vector<double>& t) const {
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(t.size(), x0.size());
  for (std::size_t i = 0; i < submovements.size(); ++i) v += VelocityOne(static_cast<int>(i), t);
  return v;
}

Eigen::MatrixXd Decomposition::Position(const std::vector<double>& t) const {
  Eigen::MatrixXd x = x0.transpose().replicate(t.size(), 1);
  for (const auto& s : submovements) {
    for (std::size_t k = 0; k < t.size(); ++k) x.row(k) += s.b.transpose() * MinJerkPosition(s.onset_s, s.end_s(), t[k]);
  }
  return x;
}

Decomposition DecomposeSubmovements(const std::vector<double>& t, const Eigen::MatrixXd& y,
                                    const DecompositionOptions& o) {
  std::string why;
  EYECATCH_CHECK(o.IsValid(&why), why);
  EYECATCH_CHECK(static_cast<Eigen::Index>(t.size()) == y.rows() && y.cols() >= 1 && y.cols() <= 6,
                 "one row of 1 to 6 components per sample");
  EYECATCH_CHECK(static_cast<int>(t.size()) >= 3 * o.submovements + 1, "too few samples for the submovements");
  for (std::size_t k = 1; k < t.size(); ++k) EYECATCH_CHECK(t[k] > t[k - 1], "sample times must increase");

  const int D = static_cast<int>(y.cols());
  const Eigen::MatrixXd v = o.position ? Differentiate(t, y) : y;  // where the starting guesses come from
  Decomposition best;
  double best_cost = std::numeric_limits<double>::infinity();
  Blocks best_blocks;
  Eigen::VectorXd best_x0 = Eigen::VectorXd::Zero(D);
  for (int start = 0; start < o.starts; ++start) {
    Eigen::VectorXd x0 = o.position ? Eigen::VectorXd(y.row(0).transpose()) : Eigen::VectorXd::Zero(D);
    const bool jolt = start % 2 == 1;
    Blocks blocks = start == 0 ? PeakStart(t, v, o) : jolt ? JoltStart(t, v, best_blocks, o, start) : RandomStart(t, v, o, start);
    if (jolt) x0 = best_x0;
    const double cost = Solve(t, y, o, blocks, x0);
    if (cost < best_cost) {
      best_cost = cost;
      best_blocks = blocks;
      best_x0 = x0;
      best.best_start = start;
    }
  }
  best.starts = o.starts;
  best.x0 = best_x0;
  for (const auto& p : best_blocks) {
    FittedSubmovement s;
    s.onset_s = p[0] - p[1] / 2;
    s.duration_s = p[1];
    s.b = Eigen::Map<const Eigen::VectorXd>(p.data() + 2, D);
    best.submovements.push_back(s);
  }
  std::stable_sort(best.submovements.begin(), best.submovements.end(),
                   [](const FittedSubmovement& a, const FittedSubmovement& b) { return a.onset_s < b.onset_s; });
  const Eigen::MatrixXd r = y - (o.position ? best.Position(t) : best.Velocity(t));
  best.rms_residual = std::sqrt(r.squaredNorm() / static_cast<double>(r.size()));
  const double energy = o.position ? (y.rowwise() - y.colwise().mean()).squaredNorm() : y.squaredNorm();
  best.relative_residual = energy > 0 ? r.squaredNorm() / energy : 0.0;
  return best;
}

}  // namespace eyecatch::motor
