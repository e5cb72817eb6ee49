#pragma once
// motion.bvh: the character's motion as a Biovision hierarchy, for animation tools (Blender, MotionBuilder).
//
// HIERARCHY: ROOT pelvis and the humanoid's link tree as JOINTs (scenes/humanoid.h: ParentLink,
// LinkName), with End Sites at the head's centre and at the palm centres. A joint's OFFSET is its link
// origin in the parent link's frame at the zero posture (all joint angles 0: every link frame parallel
// to the pelvis's), in centimetres. The root has the channels Xposition Yposition Zposition Zrotation
// Xrotation Yrotation, every joint Zrotation Xrotation Yrotation, in degrees, in BVH's usual reading:
// a joint's transform in its parent is T(OFFSET) Rz Rx Ry, the root's in the world T(position) Rz Rx Ry.
//
// Axes: BVH's, Y up: (X, Y, Z) = the world's (y, z, x), i.e. left, up and forward of a character facing
// +x at yaw 0 (a rotation of the world frame, so handedness is kept): p_bvh = P p_W, R_bvh = P R P^T.
// A joint's rotation is R_PL = R_WP^T R_WL of the recorded link poses (TickRecord::X_WL).
//
// MOTION: frame k at k * frame_time_s, k = 0 .. floor(T / frame_time_s) for the last tick's time T;
// each frame's rotations and root position are those of the tick at that time, or, between two ticks,
// slerped (rotations) and interpolated (position) between them. With the default steps (10 and 20 ms,
// frame_time_s 0.01) every tick is a frame. Euler angles are kept continuous from frame to frame
// (of the two ZXY solutions and their 360 degree turns, the nearest to the previous frame's).

#include <string>

#include "scenes/humanoid.h"
#include "sim/trial_result.h"

namespace eyecatch::sim {

// `body` gives the offsets and end sites (the trial's character); `frame_time_s` > 0.
std::string MotionBvh(const TrialResult& result, const scenes::Humanoid& body, double frame_time_s);

}  // namespace eyecatch::sim
