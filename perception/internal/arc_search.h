#pragma once
// The largest circular arc in a blob's outline: what is left of the ball's outline when something in
// front of it (the hand, told from pixels alone) or a smear has changed the rest. A deterministic
// consensus search: circles on the view sphere through triples of outline rays spread around the blob
// (a small circle through three unit vectors has its axis along the normal of their plane), each
// scored by the outline rays within `tolerance` local pixels of it; a circle is admissible only if
// the blob's inner rays lie inside it (the ball covers everything seen of it) and it is no smaller
// than the seen area allows. Used to start the cap fit on a blob that is not a whole disc.

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace eyecatch::perception::internal {

struct OutlineRay {
  Eigen::Vector3d ray;  // unit, E
  double pixel = 0.0;   // local pixel size (rad)
};

struct Arc {
  Eigen::Vector3d axis;
  double rho = 0.0;
  int inliers = 0;      // outline rays on the circle
  double fraction = 0;  // inliers / outline rays
};

// outline: the blob's edge rays; inner: rays just inside its edge; [rho_min, rho_max]: the admissible
// half-angles. nullopt with fewer than 8 outline rays or no admissible circle.
std::optional<Arc> LargestArc(const std::vector<OutlineRay>& outline, const std::vector<OutlineRay>& inner,
                              const Eigen::Vector3d& centre, double rho_min, double rho_max, double tolerance);

// Whether a ray lies on the arc's circle within the tolerance.
bool OnArc(const Arc& arc, const OutlineRay& r, double tolerance);

}  // namespace eyecatch::perception::internal
