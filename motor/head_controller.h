#pragma once
// Head: Eq. (4)-(5). At each motor program the head takes the part of the gaze shift beyond a dead zone,
//   xi = max(0, theta - 20 deg)                                   (Eq. 4)
// where theta is the angle between the head's destined gaze direction h_{i-1} and the gaze destination
// g. The head's gaze vector is a superposition of minimum-jerk submovements (Eq. 3) whose vectors are
//   b_i = (exp([w_i] xi) - I) h_{i-1},   w_i = h_{i-1} x g / |h_{i-1} x g|      (Eq. 5)
// (Eq. 5's g_{i-1} - p with the head at the origin and unit length), each lasting ~400 ms. With Eq. (2)
// the peak angular velocity is then 1.875 * 2 tan(xi / 2) / 0.4 s, about 4.7 xi per second: inside the
// 4-8 per second slope of the amplitude / peak velocity relation. The head's orientation follows from
// its gaze vector by Donders' law, two angles and no torsion: R_TH = R_h0 Rz(qz) Ry(qy) with R_h0 the
// torso (the head sits on it), qy > 0 looking down. Destinations are kept inside the neck's limits.

#include <vector>

#include <Eigen/Core>

#include "motor/submovement.h"

namespace eyecatch::motor {

struct HeadOptions {
  bool enabled = true;
  double dead_zone_rad = 20.0 * 3.14159265358979323846 / 180.0;  // Eq. (4)'s 0.349
  double duration_s = 0.4;
  Eigen::Vector2d lower{-1.396, -0.873};  // neck limits on (qz, qy)
  Eigen::Vector2d upper{1.396, 1.047};
};

struct HeadSubmovementRecord {
  double onset_s = 0.0;
  double end_s = 0.0;
  double amplitude_rad = 0.0;  // xi of Eq. (4), after the neck limits
};

struct HeadState {
  SubmovementSequence<3> gaze_T;  // the head's gaze vector in the torso frame (unit at destinations)
  std::vector<HeadSubmovementRecord> log;
};

class HeadController {
 public:
  explicit HeadController(const HeadOptions& options) : options_(options) {}

  HeadState Initial(const Eigen::Vector2d& q0) const;
  // At a motor program: `gaze_dir_T` is the gaze destination as a direction in the torso frame.
  void OnProgram(HeadState& state, double t, const Eigen::Vector3d& gaze_dir_T) const;
  // Donders' angles (qz, qy) of the head at t.
  Eigen::Vector2d Angles(const HeadState& state, double t) const { return AnglesOf(state.gaze_T.Position(t)); }
  // Angular speed of the head's gaze direction at t (rad/s).
  double AngularSpeed(const HeadState& state, double t) const;

  static Eigen::Vector3d Direction(const Eigen::Vector2d& q);       // head's forward axis in the torso frame
  static Eigen::Vector2d AnglesOf(const Eigen::Vector3d& dir_T);    // inverse
  static Eigen::Matrix3d Rotation(const Eigen::Vector2d& q);        // R_TH = Rz(qz) Ry(qy)

 private:
  HeadOptions options_;
};

}  // namespace eyecatch::motor
