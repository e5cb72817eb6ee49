#include "render/internal/mesh.h"

#include <cmath>
#include <map>
#include <utility>

namespace eyecatch::render::internal {

void Mesh::Append(const Mesh& other) {
  const int base = static_cast<int>(positions.size());
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  for (const auto& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(base));
}

Mesh MakeSphere(const Eigen::Vector3f& centre, float radius, int subdivisions) {
  const float g = (1.0f + std::sqrt(5.0f)) / 2.0f;
  std::vector<Eigen::Vector3f> v = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                                    {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      if (auto it = midpoint.find(key); it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return midpoint[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> next;
    next.reserve(f.size() * 4);
    for (const auto& t : f) {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    f = std::move(next);
  }
  Mesh m;
  m.normals = v;
  for (const auto& n : v) m.positions.push_back(centre + radius * n);
  m.triangles = std::move(f);
  return m;
}

Mesh MakeCapsule(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius, int segments) {
  const Eigen::Vector3f axis_raw = b - a;
  const float length = axis_raw.norm();
  if (length < 1e-6f) return MakeSphere(a, radius, 3);
  const Eigen::Vector3f w = axis_raw / length;
  const Eigen::Vector3f u = (std::abs(w.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY()).cross(w).normalized();
  const Eigen::Vector3f vv = w.cross(u);
  // Rings from the pole at a (latitude -pi/2) to the pole at b (+pi/2); the cylinder joins the two
  // equators, so a ring list with the equator doubled does both.
  const int half_rings = segments / 4 + 2;
  std::vector<std::pair<float, float>> rings;  // (latitude, offset along w)
  for (int i = 0; i <= half_rings; ++i) rings.push_back({-1.5707963f + 1.5707963f * i / half_rings, 0.0f});
  for (int i = 0; i <= half_rings; ++i) rings.push_back({1.5707963f * i / half_rings, length});
  Mesh m;
  for (const auto& [lat, off] : rings) {
    for (int s = 0; s < segments; ++s) {
      const float phi = 6.2831853f * s / segments;
      const Eigen::Vector3f n = std::cos(lat) * (std::cos(phi) * u + std::sin(phi) * vv) + std::sin(lat) * w;
      m.normals.push_back(n.normalized());
      m.positions.push_back(a + off * w + radius * n);
    }
  }
  const int nr = static_cast<int>(rings.size());
  for (int r = 0; r + 1 < nr; ++r) {
    for (int s = 0; s < segments; ++s) {
      const int s1 = (s + 1) % segments;
      const int i00 = r * segments + s, i01 = r * segments + s1, i10 = (r + 1) * segments + s, i11 = (r + 1) * segments + s1;
      m.triangles.push_back({i00, i01, i11});
      m.triangles.push_back({i00, i11, i10});
    }
  }
  return m;
}

Mesh MakeQuad(const Eigen::Vector3f& c0, const Eigen::Vector3f& c1, const Eigen::Vector3f& c2,
              const Eigen::Vector3f& c3) {
  Mesh m;
  const Eigen::Vector3f n = (c1 - c0).cross(c3 - c0).normalized();
  m.positions = {c0, c1, c2, c3};
  m.normals = {n, n, n, n};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

}  // namespace eyecatch::render::internal
