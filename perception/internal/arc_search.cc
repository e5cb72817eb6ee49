#include "perception/internal/arc_search.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace eyecatch::perception::internal {
namespace {

double Angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

}  // namespace

bool OnArc(const Arc& arc, const OutlineRay& r, double tolerance) {
  return std::abs(Angle(arc.axis, r.ray) - arc.rho) <= tolerance * r.pixel;
}

std::optional<Arc> LargestArc(const std::vector<OutlineRay>& outline_in, const std::vector<OutlineRay>& inner,
                              const Eigen::Vector3d& centre, double rho_min, double rho_max, double tolerance) {
  const int n = static_cast<int>(outline_in.size());
  if (n < 8) return std::nullopt;
  // Order the outline by its polar angle about the centre, so that index steps walk around the blob.
  const Eigen::Vector3d c = centre.normalized();
  const Eigen::Vector3d t1 = c.unitOrthogonal(), t2 = c.cross(t1);
  std::vector<std::pair<double, int>> order(n);
  for (int i = 0; i < n; ++i) order[i] = {std::atan2(outline_in[i].ray.dot(t2), outline_in[i].ray.dot(t1)), i};
  std::sort(order.begin(), order.end());
  std::vector<OutlineRay> outline(n);
  for (int i = 0; i < n; ++i) outline[i] = outline_in[order[i].second];

  std::optional<Arc> best;
  double best_spread = 0.0;
  const int stride = std::max(1, n / 24);
  for (const int k : {n / 6, n / 4, n / 3}) {
    if (k < 2) continue;
    for (int i = 0; i < n; i += stride) {
      const Eigen::Vector3d& a = outline[i].ray;
      const Eigen::Vector3d& b = outline[(i + k) % n].ray;
      const Eigen::Vector3d& d = outline[(i + 2 * k) % n].ray;
      Eigen::Vector3d axis = (b - a).cross(d - a);
      if (!(axis.norm() > 1e-12)) continue;
      axis.normalize();
      if (axis.dot(c) < 0) axis = -axis;
      Arc arc;
      arc.axis = axis;
      arc.rho = Angle(axis, a);
      if (arc.rho < rho_min || arc.rho > rho_max) continue;
      bool admissible = true;
      for (const OutlineRay& r : inner) {
        if (Angle(axis, r.ray) > arc.rho + tolerance * r.pixel) {
          admissible = false;
          break;
        }
      }
      if (!admissible) continue;
      for (const OutlineRay& r : outline) arc.inliers += OnArc(arc, r, tolerance);
      // Ties go to the triple spread widest (its circle is the best conditioned).
      const double spread = (b - a).cross(d - a).norm();
      if (!best || arc.inliers > best->inliers || (arc.inliers == best->inliers && spread > best_spread)) {
        best = arc;
        best_spread = spread;
      }
    }
  }
  if (best) best->fraction = static_cast<double>(best->inliers) / n;
  return best;
}

}  // namespace eyecatch::perception::internal
