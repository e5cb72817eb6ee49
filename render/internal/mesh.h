#pragma once
// Triangle meshes with per-vertex normals, built by tessellating analytic shapes. All moving parts are
// triangles: an all-triangle scene traces about twice as fast as one mixing spheres or curves.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace eyecatch::render::internal {

struct Mesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;   // unit, per vertex
  std::vector<Eigen::Vector3i> triangles; // counter-clockwise seen from outside

  void Append(const Mesh& other);
};

// Icosphere: `subdivisions` 4 gives 5120 triangles, radial error below 0.05 % of the radius.
Mesh MakeSphere(const Eigen::Vector3f& centre, float radius, int subdivisions);
// Capsule around segment a-b (a sphere when a == b).
Mesh MakeCapsule(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius, int segments = 20);
// Axis-aligned rectangle with normal `normal`, corners c0..c3 counter-clockwise.
Mesh MakeQuad(const Eigen::Vector3f& c0, const Eigen::Vector3f& c1, const Eigen::Vector3f& c2,
              const Eigen::Vector3f& c3);

}  // namespace eyecatch::render::internal
