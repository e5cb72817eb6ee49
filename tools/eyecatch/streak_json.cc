#include "tools/eyecatch/streak_json.h"

#include <cmath>

#include "core/eye_coordinates.h"
#include "core/rotation.h"
#include "core/units.h"

namespace eyecatch::tools {

using nlohmann::ordered_json;

Eigen::Vector2d TrueRetinalPath(const Eigen::Isometry3d& X_WE_open, const Eigen::Vector3d& p_open_W,
                                const Eigen::Isometry3d& X_WE, const Eigen::Vector3d& p_close_W) {
  const Eigen::Vector3d a_open = EyeSphericalFromPoint<double>(Eigen::Vector3d(X_WE_open.inverse() * p_open_W));
  const Eigen::Vector3d a_close = EyeSphericalFromPoint<double>(Eigen::Vector3d(X_WE.inverse() * p_close_W));
  return {WrapAngle(a_close[0] - a_open[0]), a_close[1] - a_open[1]};
}

ordered_json StreakScores::Json(const perception::Streak& s, double exposure_s, const std::optional<Eigen::Vector2d>& truth) {
  ordered_json j = {{"d_azel_rad", {s.d_azel.x(), s.d_azel.y()}},
                    {"cov_rad2", {{s.cov(0, 0), s.cov(0, 1)}, {s.cov(1, 0), s.cov(1, 1)}}},
                    {"length_arcmin", RadToDeg(s.length_rad) * 60.0},
                    {"resolved", s.resolved}};
  if (exposure_s > 0) j["rate_rad_s"] = {s.d_azel.x() / exposure_s, s.d_azel.y() / exposure_s};
  if (!truth) return j;
  const Eigen::Vector2d err = (s.d_azel - *truth).norm() <= (s.d_azel + *truth).norm() ? Eigen::Vector2d(s.d_azel - *truth)
                                                                                       : Eigen::Vector2d(-s.d_azel - *truth);
  const double md = std::sqrt(err.dot(s.cov.inverse() * err));
  ++scored;
  inside += md <= 3.0;
  j["truth"] = {{"d_azel_rad", {truth->x(), truth->y()}}, {"mahalanobis", md}, {"inside_3sigma", md <= 3.0}};
  return j;
}

ordered_json StreakScores::Summary() const {
  return {{"scored", scored}, {"inside_3sigma", scored ? ordered_json(static_cast<double>(inside) / scored) : ordered_json(nullptr)}};
}

}  // namespace eyecatch::tools
