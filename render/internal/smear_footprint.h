#pragma once
// The smear tier's packets: the 4 x 4 pixel blocks near the ball's outline at some time of the
// exposure, as the (possibly moving) camera sees it. Analytic, from the ball's keyframes and the
// camera path, so that a faint streak (each pixel covered for a small part of the exposure, which a
// one-sample first look mostly misses) is found as surely as a bright one, before any ray is traced.
//
// The ball's centre at tau moves linearly between its keyframes (as Embree moves the instance) and is
// seen from the camera pose at tau, at kSteps + 1 equal times. A block is marked when its centre lies
// within r + kBlockReach pixels of the segment between two consecutive projected centres, r the
// larger of their outline radii in pixels (the angular radius over the pixel size there), and
// kBlockReach the block's half-diagonal with its 1-pixel ring (3 sqrt 2). A centre outside the image
// is replaced by the outline point nearest the visual axis, with twice the radius: a ball at the
// border still gets its visible part.

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/camera_model.h"
#include "render/internal/camera_path.h"

namespace eyecatch::render::internal {

inline constexpr int kSmearSteps = 64;
inline constexpr double kBlockReach = 4.25;

// One byte per block (blocks_x = ceil(width / 4), row-major): 1 near the ball's sweep. `ball` holds
// the centre at the keyframes, equally spaced over the exposure (at least one).
std::vector<std::uint8_t> SmearBlocks(const CameraModel& camera, const CameraPath& path,
                                      std::span<const Eigen::Vector3d> ball, double radius_m);

}  // namespace eyecatch::render::internal
