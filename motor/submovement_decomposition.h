#pragma once
// Submovement decomposition: N minimum-jerk submovements fitted to a recorded velocity or speed profile
// by nonlinear least squares, as the report describes (a pre-chosen number of submovements minimising
// the error between the captured and the composed profile).
//
// Model, Eq. (3) with Eq. (2):  v(t) = sum_i b_i v(t0_i, t, t0_i + T_i),   b_i in R^D.
//   D >= 1 velocity components, or a speed profile (D = 1 with `nonnegative`: amplitudes b_i >= 0, the
//   submovements adding up along one path).
// Unknowns per submovement: onset t0_i, duration T_i in [min_duration, max_duration], vector b_i.
// Cost: sum over samples k of |v(t_k) - y_k|^2, solved by Ceres (Levenberg-Marquardt; Jacobians by
// automatic differentiation of the templated Eq. 2 in motor/min_jerk.h).
// Multi-start: start 0 puts one bell on each of the N largest peaks of the profile (duration from the
// peak's width: a minimum-jerk bell is 0.541 T wide at half height); the others draw onsets and
// durations at random from RandomStream(seed, kDecompositionStart, {start}), amplitudes from the
// profile there. The best final cost wins; ties go to the earlier start. Single-threaded and
// deterministic.
//
// In:  sample times (strictly increasing, at least 3 N + 1 of them) and the profile (samples x D).
// Out: the submovements by onset, and the residual: RMS over samples and components, and the share of
//      the profile's energy left unexplained (|y - v|^2 / |y|^2, one minus the variance accounted for).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace eyecatch::motor {

struct DecompositionOptions {
  int submovements = 3;
  int starts = 24;
  double min_duration_s = 0.05;
  double max_duration_s = 1.5;
  bool nonnegative = false;  // amplitudes >= 0 (a speed profile)
  int max_iterations = 200;  // per start
  std::uint64_t seed = 1;

  bool IsValid(std::string* why) const;
};

struct FittedSubmovement {
  double onset_s = 0.0;
  double duration_s = 0.0;
  Eigen::VectorXd b;  // displacement (signal units times seconds)

  double end_s() const { return onset_s + duration_s; }
  double amplitude() const { return b.norm(); }
  double peak_speed() const { return 1.875 * b.norm() / duration_s; }
};

struct Decomposition {
  std::vector<FittedSubmovement> submovements;  // by onset
  double rms_residual = 0.0;                    // signal units
  double relative_residual = 0.0;               // |y - v|^2 / |y|^2
  int starts = 0;
  int best_start = 0;

  // The composed profile (samples x D) at times t, and one submovement's share of it.
  Eigen::MatrixXd Evaluate(const std::vector<double>& t) const;
  Eigen::MatrixXd EvaluateOne(int i, const std::vector<double>& t) const;
};

// `t` and `y` as above; options.IsValid() and the sample count are checked (EYECATCH_CHECK).
Decomposition DecomposeSubmovements(const std::vector<double>& t, const Eigen::MatrixXd& y,
                                    const DecompositionOptions& options);

}  // namespace eyecatch::motor
