#include "render/internal/scene_geometry.h"

#include <algorithm>

#include "core/check.h"
#include "render/internal/mesh.h"

namespace eyecatch::render::internal {
namespace {

// Embree's limit on motion steps.
constexpr int kMaxSteps = 129;

Eigen::Matrix<float, 3, 4> ToMatrix(const Eigen::Isometry3d& X) { return X.matrix().topRows<3>().cast<float>(); }

RTCGeometry MakeTriangleGeometry(RTCDevice device, const std::vector<Eigen::Vector3f>& positions,
                                 const std::vector<Eigen::Vector3i>& triangles) {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), positions.size()));
  for (std::size_t i = 0; i < positions.size(); ++i) {
    for (int c = 0; c < 3; ++c) v[3 * i + c] = positions[i][c];
  }
  auto* t = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles.size()));
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    for (int c = 0; c < 3; ++c) t[3 * i + c] = static_cast<unsigned>(triangles[i][c]);
  }
  rtcCommitGeometry(g);
  return g;
}

// An instance's shapes with their triangle meshes.
struct ShapeSet {
  std::vector<Shape> shapes;
  std::vector<std::vector<Eigen::Vector3f>> pos;
  std::vector<std::vector<Eigen::Vector3i>> tri;
  void Add(const Shape& s, const Mesh& m) {
    shapes.push_back(s);
    pos.push_back(m.positions);
    tri.push_back(m.triangles);
  }
};

// The static world: a 100 m ground and an open room of three textured walls, 3 m high, and the
// distractors. A textured shape's albedo multiplies its texture.
ShapeSet StaticWorld(const scenes::Scene& scene) {
  ShapeSet set;
  const Eigen::Vector3f ground_color = scene.world.ground_color.cast<float>();
  const Eigen::Vector3f wall_color = scene.world.wall_color.cast<float>();
  auto quad = [&](Texture texture, int wall, Eigen::Vector3f c0, Eigen::Vector3f c1, Eigen::Vector3f c2,
                  Eigen::Vector3f c3) {
    const Mesh m = MakeQuad(c0, c1, c2, c3);
    Shape s;
    s.kind = ShapeKind::kPlane;
    s.texture = texture;
    s.albedo = texture == Texture::kGround ? ground_color : wall_color;
    s.wall_index = static_cast<std::uint8_t>(wall);
    s.a = m.normals[0];
    set.Add(s, m);
  };
  quad(Texture::kGround, 0, {-50, -50, 0}, {50, -50, 0}, {50, 50, 0}, {-50, 50, 0});
  const float h = 3.0f;
  quad(Texture::kWall, 0, {8, 4, 0}, {8, -4, 0}, {8, -4, h}, {8, 4, h});      // back wall
  quad(Texture::kWall, 1, {-2, 4, 0}, {8, 4, 0}, {8, 4, h}, {-2, 4, h});      // left wall
  quad(Texture::kWall, 2, {8, -4, 0}, {-2, -4, 0}, {-2, -4, h}, {8, -4, h});  // right wall
  for (const auto& d : scene.world.distractors) {
    Shape s;
    s.kind = ShapeKind::kSphere;
    s.id = ObjectId::kDistractor;
    s.albedo = d.color.cast<float>();
    s.a = d.position.cast<float>();
    s.radius = static_cast<float>(d.radius_m);
    set.Add(s, MakeSphere(s.a, s.radius, 4));
  }
  return set;
}

// A body link's capsules, in the link's frame.
ShapeSet LinkShapes(const scenes::Scene& scene, const scenes::Humanoid& body, int link) {
  const Eigen::Vector3f colours[] = {scene.character.shirt_color.cast<float>(),
                                     scene.character.skin_color.cast<float>(), Eigen::Vector3f(0.12f, 0.12f, 0.14f)};
  ShapeSet set;
  for (const auto& c : body.shapes()) {
    if (c.link != link) continue;
    Shape s;
    s.kind = ShapeKind::kCapsule;
    s.id = ObjectId::kBody;
    s.albedo = colours[static_cast<int>(c.material)];
    s.a = c.a_L.cast<float>();
    s.b = c.b_L.cast<float>();
    s.radius = static_cast<float>(c.radius);
    set.Add(s, MakeCapsule(s.a, s.b, s.radius));
  }
  return set;
}

}  // namespace

SceneGeometry::SceneGeometry(const Device& device, const scenes::Scene& scene, const scenes::Humanoid& body)
    : device_(device), top_(device), texture_frequency_(static_cast<float>(1.0 / scene.world.texture_scale)) {
  // Rebuilt every frame over a few dozen instances: the binned SAH builder (medium) is both the
  // better tree and, measured, three times faster than the Morton one (low) at this size.
  rtcSetSceneBuildQuality(top_.get(), RTC_BUILD_QUALITY_MEDIUM);
  rtcSetSceneFlags(top_.get(), RTC_SCENE_FLAG_DYNAMIC);
  ShapeSet world = StaticWorld(scene);
  AddInstance(std::move(world.shapes), std::move(world.pos), std::move(world.tri), kMaskAll, -1, false);
  // The ball, in its own frame (centre at the origin).
  {
    Shape s;
    s.kind = ShapeKind::kSphere;
    s.id = ObjectId::kBall;
    s.albedo = scene.ball.color.cast<float>();
    s.a = Eigen::Vector3f::Zero();
    s.radius = static_cast<float>(scene.ball.radius_m);
    const Mesh m = MakeSphere(s.a, s.radius, 4);
    AddInstance({s}, {m.positions}, {m.triangles}, kMaskAll, -1, true);
  }
  // The body: one instance per link, one geometry per capsule (the head's seen by the third person only).
  for (int link = 0; link < scenes::kNumLinks; ++link) {
    ShapeSet set = LinkShapes(scene, body, link);
    if (set.shapes.empty()) continue;
    AddInstance(std::move(set.shapes), std::move(set.pos), std::move(set.tri),
                link == scenes::kHead ? kMaskThirdPerson : kMaskAll, link, false);
  }
  // Until the first SetMotion: everything at its model pose, one step.
  SceneState rest;
  for (auto& X : rest.X_WL) X = Eigen::Isometry3d::Identity();
  const SceneState* keys[] = {&rest};
  SetMotion(keys);
}

SceneGeometry::~SceneGeometry() {
  for (Instance& inst : instances_) rtcReleaseGeometry(inst.geometry);
}

void SceneGeometry::AddInstance(std::vector<Shape> shapes, std::vector<std::vector<Eigen::Vector3f>> positions,
                                std::vector<std::vector<Eigen::Vector3i>> triangles, unsigned mask, int link,
                                bool is_ball) {
  Instance inst;
  inst.scene = std::make_unique<internal::Scene>(device_);
  rtcSetSceneBuildQuality(inst.scene->get(), RTC_BUILD_QUALITY_HIGH);
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    RTCGeometry g = MakeTriangleGeometry(device_.get(), positions[i], triangles[i]);
    rtcAttachGeometry(inst.scene->get(), g);  // geomIDs follow the order of shapes
    rtcReleaseGeometry(g);
    num_triangles_ += static_cast<int>(triangles[i].size());
  }
  rtcCommitScene(inst.scene->get());
  inst.geometry = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(inst.geometry, inst.scene->get());
  rtcSetGeometryMask(inst.geometry, mask);
  const Eigen::Matrix<float, 3, 4> I = ToMatrix(Eigen::Isometry3d::Identity());
  rtcSetGeometryTransform(inst.geometry, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, I.data());
  rtcCommitGeometry(inst.geometry);
  const unsigned id = rtcAttachGeometry(top_.get(), inst.geometry);
  EYECATCH_CHECK(id == instances_.size(), "instance ids follow the order of instances");
  inst.link = link;
  inst.is_ball = is_ball;
  inst.mask = inst.current_mask = mask;
  inst.transforms = {I};
  inst.first_shape = static_cast<int>(shapes_.size());
  inst.num_shapes = static_cast<int>(shapes.size());
  for (const Shape& s : shapes) {
    shapes_.push_back(s);
    kind_.push_back(s.kind == ShapeKind::kPlane ? 0 : 1);
    moving_.push_back(0);
    texture_.push_back(static_cast<std::int32_t>(s.texture));
    wall_.push_back(s.wall_index);
    albedo_r_.push_back(s.albedo.x()), albedo_g_.push_back(s.albedo.y()), albedo_b_.push_back(s.albedo.z());
    // How far above a hit the shadow ray starts: beyond the facets' sag below the analytic surface
    // (at most 0.08 % of the radius for the icospheres, 1.9 % for the 20-segment capsules), so a convex
    // shape never shadows itself through its tessellation.
    const float sag = s.kind == ShapeKind::kPlane ? 0.0f : (s.kind == ShapeKind::kSphere ? 0.003f : 0.03f) * s.radius;
    offset_.push_back(1e-4f + sag);
  }
  first_shape_.push_back(inst.first_shape);
  instances_.push_back(std::move(inst));
}

void SceneGeometry::SetMotion(std::span<const SceneState* const> keyframes) {
  const int K = static_cast<int>(keyframes.size());
  EYECATCH_CHECK(K >= 1 && K <= kMaxSteps, "1 to 129 keyframes");
  keys_ = std::max(K, 2);
  const std::size_t n = shapes_.size() * static_cast<std::size_t>(keys_);
  for (auto* v : {&ax_, &ay_, &az_, &bx_, &by_, &bz_}) v->assign(n, 0.0f);
  std::vector<Eigen::Isometry3d> X(K);
  ball_moving_ = false;
  for (Instance& inst : instances_) {
    const bool moving_part = inst.is_ball || inst.link >= 0;
    for (int k = 0; k < K; ++k) {
      if (inst.is_ball) {
        X[k] = Eigen::Isometry3d(Eigen::Translation3d(keyframes[k]->p_WBall));
      } else if (inst.link >= 0) {
        X[k] = keyframes[k]->X_WL[inst.link];
      } else {
        X[k] = Eigen::Isometry3d::Identity();
      }
    }
    bool moving = false;
    for (int k = 1; k < K; ++k) moving = moving || X[k].matrix() != X[0].matrix();
    const int steps = moving ? K : 1;
    if (inst.is_ball) ball_moving_ = moving;
    if (moving_part) {
      // Only what changed since the last exposure is handed to Embree (the pelvis never moves).
      std::vector<Eigen::Matrix<float, 3, 4>> M(steps);
      for (int k = 0; k < steps; ++k) M[k] = ToMatrix(X[k]);
      const unsigned mask = !inst.is_ball || keyframes.back()->ball_visible ? inst.mask : kMaskThirdPerson;
      if (steps != inst.steps || M != inst.transforms || mask != inst.current_mask) {
        if (steps != inst.steps) rtcSetGeometryTimeStepCount(inst.geometry, static_cast<unsigned>(steps));
        for (int k = 0; k < steps; ++k) {
          rtcSetGeometryTransform(inst.geometry, static_cast<unsigned>(k), RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, M[k].data());
        }
        rtcSetGeometryMask(inst.geometry, mask);
        rtcCommitGeometry(inst.geometry);
        inst.steps = steps;
        inst.transforms = std::move(M);
        inst.current_mask = mask;
      }
    }
    // The shapes' world parameters at the keyframes, from the same float transforms Embree uses (a
    // still instance repeats its one pose, so that shading interpolates the same way for all).
    for (int s = inst.first_shape; s < inst.first_shape + inst.num_shapes; ++s) {
      const Shape& sh = shapes_[s];
      moving_[s] = steps > 1;
      for (int k = 0; k < keys_; ++k) {
        const Eigen::Matrix<float, 3, 4> M = ToMatrix(X[steps == 1 ? 0 : k]);
        const Eigen::Matrix3f L = M.leftCols<3>();
        const Eigen::Vector3f t = M.col(3);
        Eigen::Vector3f a, b;
        if (sh.kind == ShapeKind::kPlane) {
          a = (L * sh.a).normalized();
          b.setZero();
        } else {
          a = L * sh.a + t;
          b = L * sh.b + t;
        }
        const std::size_t i = static_cast<std::size_t>(s) * keys_ + k;
        ax_[i] = a.x(), ay_[i] = a.y(), az_[i] = a.z();
        bx_[i] = b.x(), by_[i] = b.y(), bz_[i] = b.z();
      }
    }
  }
  rtcCommitScene(top_.get());
}

ShadeTables SceneGeometry::tables() const {
  ShadeTables t;
  t.keys = keys_;
  t.ax = ax_.data(), t.ay = ay_.data(), t.az = az_.data();
  t.bx = bx_.data(), t.by = by_.data(), t.bz = bz_.data();
  t.kind = kind_.data(), t.texture = texture_.data(), t.wall = wall_.data(), t.moving = moving_.data();
  t.albedo_r = albedo_r_.data(), t.albedo_g = albedo_g_.data(), t.albedo_b = albedo_b_.data();
  t.offset = offset_.data();
  t.texture_frequency = texture_frequency_;
  return t;
}

}  // namespace eyecatch::render::internal
