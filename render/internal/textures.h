#pragma once
// Procedural albedo of the static world, evaluated at the hit point: a ground of 1 m tiles with fine
// grain, walls of brick courses, so the background is never flat (the detector must cope with edges).

#include <Eigen/Core>

namespace eyecatch::render::internal {

Eigen::Vector3f GroundAlbedo(const Eigen::Vector3f& p_W);
Eigen::Vector3f WallAlbedo(const Eigen::Vector3f& p_W, int wall_index);
Eigen::Vector3f SkyRadiance(const Eigen::Vector3f& dir_W);

}  // namespace eyecatch::render::internal
