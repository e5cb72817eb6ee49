#pragma once
// The Embree scene of one trial: a static world instanced once (ground, three textured walls,
// distractor spheres), the ball, and one instance per body link. Every surface is a tessellated
// analytic shape (plane, sphere, capsule): Embree traces the triangles (an all-triangle scene traces
// about twice as fast as one mixing analytic primitives), and shading takes the exact normal of the
// analytic shape at the hit, so no facet shows.
//
// Motion: each frame sets the moving instances at K keyframes of the exposure (Embree's multi-step
// instance motion blur: the transform is linear between steps); instances that do not move in this
// exposure get one step, so a still frame traces a still BVH. tables() gives every shape's world-frame
// parameters at each keyframe (ShadeTables), which shading interpolates the same way for normals.

#include <embree3/rtcore.h>

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "render/eye_renderer.h"
#include "render/internal/embree_handles.h"
#include "render/internal/shading.h"
#include "scenes/humanoid.h"
#include "scenes/scene.h"

namespace eyecatch::render::internal {

// Ray masks: eye rays do not see the head the eye sits in (nor its shadow).
constexpr unsigned kMaskEye = 1u, kMaskThirdPerson = 2u, kMaskAll = 3u;

enum class ShapeKind : std::uint8_t { kPlane, kSphere, kCapsule };
enum class Texture : std::uint8_t { kNone, kGround, kWall };

// One Embree geometry and what shading needs of it. Parameters are in the instance's frame: plane
// normal in a, sphere centre in a, capsule axis a-b.
struct Shape {
  ShapeKind kind = ShapeKind::kPlane;
  Texture texture = Texture::kNone;
  std::uint8_t wall_index = 0;
  ObjectId id = ObjectId::kBackground;
  Eigen::Vector3f albedo{0.5f, 0.5f, 0.5f};  // of a textured shape: the multiplier of its texture
  Eigen::Vector3f a{0, 0, 1}, b{0, 0, 0};
  float radius = 0.0f;
};

class SceneGeometry {
 public:
  SceneGeometry(const Device& device, const scenes::Scene& scene, const scenes::Humanoid& body);
  ~SceneGeometry();
  SceneGeometry(const SceneGeometry&) = delete;
  SceneGeometry& operator=(const SceneGeometry&) = delete;

  // Places the moving instances at the keyframes (equal steps over the exposure, at least one) and
  // commits the top-level scene. The ball's visibility is that of the last keyframe.
  void SetMotion(std::span<const SceneState* const> keyframes);

  RTCScene scene() const { return top_.get(); }
  int ShapeIndex(unsigned inst_id, unsigned geom_id) const { return first_shape_[inst_id] + static_cast<int>(geom_id); }
  const Shape& shape(int index) const { return shapes_[index]; }
  int num_triangles() const { return num_triangles_; }
  // Whether the ball moves during the exposure SetMotion placed.
  bool ball_moving() const { return ball_moving_; }

  // The shapes' tables for shading this exposure (light terms left for the caller to fill).
  ShadeTables tables() const;

 private:
  struct Instance {
    std::unique_ptr<internal::Scene> scene;
    RTCGeometry geometry = nullptr;
    int link = -1;          // body link, -1 for none
    bool is_ball = false;
    int first_shape = 0, num_shapes = 0;
    unsigned mask = kMaskAll;  // which rays see it
    // What Embree has now: time steps, object-to-world per step, mask (the ball's changes with
    // occlusion).
    int steps = 1;
    std::vector<Eigen::Matrix<float, 3, 4>> transforms;
    unsigned current_mask = kMaskAll;
  };

  void AddInstance(std::vector<Shape> shapes, std::vector<std::vector<Eigen::Vector3f>> positions,
                   std::vector<std::vector<Eigen::Vector3i>> triangles, unsigned mask, int link, bool is_ball);

  const Device& device_;
  internal::Scene top_;
  std::vector<Instance> instances_;
  std::vector<Shape> shapes_;
  std::vector<int> first_shape_;  // by instID
  int num_triangles_ = 0;
  bool ball_moving_ = false;
  float texture_frequency_ = 1.0f;  // 1 / world.texture_scale
  // Per shape (structure of arrays): kind, texture, wall, albedo and shadow-ray offset; and for the
  // current exposure its world a and b at each of keys_ keyframes (at least 2: a still shape repeats).
  std::vector<std::int32_t> kind_, texture_, wall_, moving_;
  std::vector<float> albedo_r_, albedo_g_, albedo_b_, offset_;
  int keys_ = 2;
  std::vector<float> ax_, ay_, az_, bx_, by_, bz_;
};

}  // namespace eyecatch::render::internal
