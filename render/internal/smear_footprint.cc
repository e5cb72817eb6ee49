#include "render/internal/smear_footprint.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace eyecatch::render::internal {
namespace {

constexpr int kBlock = 4;

// The ball's centre at tau, linear between its equally spaced keyframes.
Eigen::Vector3d BallAt(std::span<const Eigen::Vector3d> ball, double tau) {
  if (ball.size() == 1) return ball.front();
  const int segments = static_cast<int>(ball.size()) - 1;
  const double x = std::clamp(tau, 0.0, 1.0) * segments;
  const int k = std::min(static_cast<int>(x), segments - 1);
  const double f = x - k;
  return (1 - f) * ball[static_cast<std::size_t>(k)] + f * ball[static_cast<std::size_t>(k) + 1];
}

struct Disc {
  Eigen::Vector2d uv;
  double r = 0;
};

// Where the camera sees the ball at one instant (nullopt: nowhere in the image).
std::optional<Disc> Seen(const CameraModel& camera, const Eigen::Vector3d& p_C, double radius_m) {
  const double d = p_C.norm();
  if (!(d > radius_m)) return std::nullopt;  // the camera inside the ball: nothing sensible to mark
  const double alpha = std::asin(radius_m / d);
  const Eigen::Vector3d dir = p_C / d;
  double grow = 1.0;
  std::optional<Eigen::Vector2d> uv = camera.RayToPixel(dir);
  if (!uv) {
    // The outline point nearest the visual axis (x), for a ball across the border.
    const Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
    const Eigen::Vector3d n = dir.cross(axis);
    if (n.norm() < 1e-12) return std::nullopt;
    uv = camera.RayToPixel(Eigen::AngleAxisd(0.999 * alpha, n.normalized()) * dir);
    if (!uv) return std::nullopt;
    grow = 2.0;
  }
  return Disc{*uv, grow * alpha / camera.PixelAngularSize(*uv)};
}

// Distance from p to the segment ab.
double ToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

void MarkCapsule(const Disc& a, const Disc& b, int bx, int by, std::vector<std::uint8_t>* blocks) {
  const double reach = std::max(a.r, b.r) + kBlockReach;
  const double u0 = std::min(a.uv.x(), b.uv.x()) - reach, u1 = std::max(a.uv.x(), b.uv.x()) + reach;
  const double v0 = std::min(a.uv.y(), b.uv.y()) - reach, v1 = std::max(a.uv.y(), b.uv.y()) + reach;
  // Block (i, j) covers pixels [4i, 4i + 3]: its centre at 4i + 1.5 in pixel coordinates.
  const int i0 = std::max(0, static_cast<int>(std::floor((u0 - 1.5) / kBlock)));
  const int i1 = std::min(bx - 1, static_cast<int>(std::ceil((u1 - 1.5) / kBlock)));
  const int j0 = std::max(0, static_cast<int>(std::floor((v0 - 1.5) / kBlock)));
  const int j1 = std::min(by - 1, static_cast<int>(std::ceil((v1 - 1.5) / kBlock)));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const Eigen::Vector2d c(kBlock * i + 1.5, kBlock * j + 1.5);
      if (ToSegment(c, a.uv, b.uv) <= reach) (*blocks)[static_cast<std::size_t>(j) * bx + i] = 1;
    }
  }
}

}  // namespace

std::vector<std::uint8_t> SmearBlocks(const CameraModel& camera, const CameraPath& path,
                                      std::span<const Eigen::Vector3d> ball, double radius_m) {
  const int bx = (camera.width() + kBlock - 1) / kBlock, by = (camera.height() + kBlock - 1) / kBlock;
  std::vector<std::uint8_t> blocks(static_cast<std::size_t>(bx) * by, 0);
  std::optional<Disc> previous;
  for (int s = 0; s <= kSmearSteps; ++s) {
    const double tau = static_cast<double>(s) / kSmearSteps;
    const std::optional<Disc> now = Seen(camera, path.PoseAt(tau).inverse() * BallAt(ball, tau), radius_m);
    if (now) MarkCapsule(*now, previous ? *previous : *now, bx, by, &blocks);
    previous = now;
  }
  return blocks;
}

}  // namespace eyecatch::render::internal
