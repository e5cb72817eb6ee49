#pragma once
// Vergence: the depth at which the other eye's line of sight crosses the dominant eye's. Both eyes
// of a person converge on what they fixate; vergence follows a change of target depth like a
// first-order low-pass filter after the visual delay (Pobuda & Erkelens 1993, Biol Cybern 68: responses
// to constant disparities described as first-order low-pass filters). The controller's target is the
// estimated ball's depth along the dominant eye's line of sight (the estimate already carries the
// visual delay); with no estimate the eyes keep their depth. It filters the vergence angle, which is
// what the eye muscles set, as inverse depth (1/m: the "metre angle" of optometry), so a step from 4 m
// to 1 m and one from 1 m to 4 m take the same time:
//   a(t + dt) = a_target + (a(t) - a_target) exp(-dt / tau),   a = 1 / depth,
// with the target held between the near point of convergence and parallel lines of sight.
//
// OtherEyeDirection gives the other eye's line of sight: from its centre to the point at the vergence
// depth along the dominant eye's.

#include <Eigen/Core>

namespace eyecatch::motor {

struct VergenceOptions {
  double time_constant_s = 0.2;  // tau; 0 = the target at once
  double near_m = 0.1;           // the nearest depth the eyes converge on
};

class Vergence {
 public:
  // Starts converged at `depth_m` (clamped to the near point).
  Vergence(const VergenceOptions& options, double depth_m);

  // Moves toward `target_depth_m` over dt (an infinite target: parallel lines of sight).
  void Step(double target_depth_m, double dt);
  double depth_m() const { return 1.0 / inverse_depth_; }

 private:
  double Clamped(double inverse_depth) const;

  VergenceOptions options_;
  double inverse_depth_;
};

// The other eye's line of sight (unit, world): at the point `depth_m` along the dominant eye's.
Eigen::Vector3d OtherEyeDirection(const Eigen::Vector3d& dominant_centre_W, const Eigen::Vector3d& dominant_dir_W,
                                  const Eigen::Vector3d& other_centre_W, double depth_m);

}  // namespace eyecatch::motor
