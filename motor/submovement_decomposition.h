#pragma once
// Submovement decomposition: N minimum-jerk submovements fitted to a recorded movement by nonlinear
// least squares, as the report describes (a pre-chosen number of submovements minimising the error
// between the captured and the composed trajectory).
//
// Model, Eq. (3) with Eq. (2), for a velocity profile (D >= 1 components),
//   v(t) = sum_i b_i v(t0_i, t, t0_i + T_i),       b_i in R^D,
// or for a speed profile (D = 1 with `nonnegative`: amplitudes b_i >= 0, adding up along one path), or
// for a position trajectory (`position`) its integral, with the starting position x_0 as unknown too:
//   x(t) = x_0 + sum_i b_i P(t0_i, t0_i + T_i, t),
// which needs no differentiation of the recording (none of its noise amplification, none of its
// truncation error).
// Unknowns per submovement: onset t0_i, duration T_i in [min_duration, max_duration], vector b_i; the
// bell's middle t0_i + T_i / 2 lies within the recording (a peak outside it cannot be identified).
// Cost: the sum over samples of the squared residual, solved by Ceres (Levenberg-Marquardt; Jacobians
// by automatic differentiation of the templated Eq. 2 in motor/min_jerk.h).
// Multi-start. Start 0 puts one bell on each of the N largest peaks of the speed (duration from the
// peak's width: a minimum-jerk bell is 0.541 T wide at half height). Even starts after it draw onsets
// and durations at random, amplitudes from the speed there; odd ones jolt the best fit so far (basin
// hopping: every bell moved by ~30 ms, durations and vectors by ~15%, the weakest bell put on the
// largest peak the best fit leaves unexplained, or every other time at random). Random numbers come
// from RandomStream(seed, kDecompositionStart, {start}). Every start is refined by Ceres.
// The best final cost wins; ties go to the earlier start. Single-threaded and deterministic.
//
// In:  sample times (strictly increasing, at least 3 N + 1 of them) and the recording (samples x D).
// Out: the submovements by onset, and the residual in the recording's units: RMS over samples and
//      components, and the share of the recording's energy (about its mean, for positions) left
//      unexplained (one minus the variance accounted for).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace eyecatch::motor {

struct DecompositionOptions {
  int submovements = 3;
  int starts = 50;
  double min_duration_s = 0.05;
  double max_duration_s = 1.5;
  bool nonnegative = false;  // amplitudes >= 0 (a speed profile)
  bool position = false;     // the recording is a position trajectory
  int max_iterations = 200;  // per start
  std::uint64_t seed = 1;

  bool IsValid(std::string* why) const;
};

struct FittedSubmovement {
  double onset_s = 0.0;
  double duration_s = 0.0;
  Eigen::VectorXd b;  // displacement (position units; velocity units times seconds)

  double end_s() const { return onset_s + duration_s; }
  double amplitude() const { return b.norm(); }
  double peak_speed() const { return 1.875 * b.norm() / duration_s; }
};

struct Decomposition {
  std::vector<FittedSubmovement> submovements;  // by onset
  Eigen::VectorXd x0;                           // starting position (position fits; else zero)
  double rms_residual = 0.0;                    // recording units
  double relative_residual = 0.0;               // unexplained share of the energy
  int starts = 0;
  int best_start = 0;

  // The composed velocity (samples x D) at times t, one submovement's share of it, and the composed
  // position (x0 plus the submovements' displacements so far).
  Eigen::MatrixXd Velocity(const std::vector<double>& t) const;
  Eigen::MatrixXd VelocityOne(int i, const std::vector<double>& t) const;
  Eigen::MatrixXd Position(const std::vector<double>& t) const;
};

// `t` and `y` as above; options.IsValid() and the sample count are checked (EYECATCH_CHECK).
Decomposition DecomposeSubmovements(const std::vector<double>& t, const Eigen::MatrixXd& y,
                                    const DecompositionOptions& options);

}  // namespace eyecatch::motor
