#pragma once
// Gaze = head + eye-in-head. The gaze controller says where the eye looks in the world; the eye turns
// in its socket S (a frame fixed in the head: origin at the eye's centre of rotation, x the primary
// direction) to look there, so head movements are counter-rotated by the eye. The eye-in-head
// direction is kept inside the oculomotor range (a cone of half-angle `range_rad` around the primary
// direction): beyond it the eye stays at the edge and the gaze falls short until the head catches up.
// The eye has no torsion about the socket's vertical (Fick gimbal: R_SE = Rz(az) Ry(-el)).
//
// In:  R_WS, the socket's orientation in the world (head pose times the eye's offset in the head);
//      the gaze direction in the world.
// Out: R_SE, the eye in its socket (x along the visual axis), and whether the range clipped it.

#include <Eigen/Core>

namespace eyecatch::motor {

struct EyeInHead {
  Eigen::Matrix3d R_SE = Eigen::Matrix3d::Identity();
  bool at_range_limit = false;
};

EyeInHead EyeInHeadFor(const Eigen::Matrix3d& R_WS, const Eigen::Vector3d& gaze_dir_W, double range_rad);

}  // namespace eyecatch::motor
