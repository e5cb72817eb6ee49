#pragma once
// Head: Eq. (4)-(5). At each motor program the head takes the part of the gaze shift beyond a dead zone,
//   xi = max(0, theta - 20 deg),
// where theta is the angle between the head's (destined) direction and the gaze destination: the head's
// direction is rotated by xi toward it about w = h x g (Eq. 5's exp([w] xi)), as one minimum-jerk
// submovement of ~400 ms. With Eq. (2) the peak velocity is then 1.875 xi / 0.4 s = 4.7 xi per second,
// inside the 4-8 per second slope of the amplitude / peak velocity relation. The head's two angles are
// Donders' (no torsion): R_TH = Rz(qz) Ry(qy) in the torso frame, qy > 0 looking down.

#include <vector>

#include <Eigen/Core>

#include "motor/submovement.h"
#include "scenes/scene.h"

namespace eyecatch::motor {

struct HeadOptions {
  bool enabled = true;
  double dead_zone_rad = 20.0 * 3.14159265358979323846 / 180.0;  // Eq. (4)'s 0.349
  double duration_s = 0.4;
  Eigen::Vector2d lower{-1.396, -0.873};  // neck limits on (qz, qy)
  Eigen::Vector2d upper{1.396, 1.047};

  static HeadOptions FromScene(const scenes::MotorOptions& motor);
};

struct HeadSubmovementRecord {
  double onset_s = 0.0;
  double end_s = 0.0;
  double amplitude_rad = 0.0;
};

struct HeadState {
  SubmovementSequence<2> q;  // (qz, qy), radians
  std::vector<HeadSubmovementRecord> log;
};

class HeadController {
 public:
  explicit HeadController(const HeadOptions& options) : options_(options) {}

  HeadState Initial(const Eigen::Vector2d& q0) const;
  // At a motor program: `gaze_dir_T` is the gaze destination as a direction in the torso frame.
  void OnProgram(HeadState& state, double t, const Eigen::Vector3d& gaze_dir_T) const;
  Eigen::Vector2d Angles(const HeadState& state, double t) const { return state.q.Position(t); }

  static Eigen::Vector3d Direction(const Eigen::Vector2d& q);       // head's forward axis in the torso frame
  static Eigen::Vector2d AnglesOf(const Eigen::Vector3d& dir_T);    // inverse

 private:
  HeadOptions options_;
};

}  // namespace eyecatch::motor
