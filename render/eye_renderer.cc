#include "render/eye_renderer.h"

#include <embree3/rtcore.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "core/check.h"
#include "core/random.h"
#include "render/internal/embree_handles.h"
#include "render/internal/mesh.h"
#include "render/internal/srgb.h"
#include "render/internal/textures.h"

namespace eyecatch::render {

using internal::Mesh;

namespace {

constexpr unsigned kMaskEye = 1u, kMaskThirdPerson = 2u, kMaskAll = 3u;

enum class Surface { kGround, kWall, kBall, kBody, kStatic };

// What shading needs of one Embree geometry.
struct Part {
  Surface surface = Surface::kStatic;
  Eigen::Vector3f albedo{0.5f, 0.5f, 0.5f};
  int wall_index = 0;
  ObjectId id = ObjectId::kBackground;
  Mesh mesh;
};

// One instanced sub-scene (the static world, the ball, one body link) and its parts by geomID.
struct Instance {
  std::unique_ptr<internal::Scene> scene;
  RTCGeometry geometry = nullptr;  // the instance in the top-level scene
  std::vector<Part> parts;
  int link = -1;                   // body link index, -1 for none
  // Object-to-world at shutter open and close (what Embree interpolates).
  Eigen::Matrix<float, 3, 4> M_open, M_close;
};

Eigen::Matrix<float, 3, 4> ToMatrix(const Eigen::Isometry3d& X) { return X.matrix().topRows<3>().cast<float>(); }

void SetTransforms(RTCGeometry g, const Eigen::Matrix<float, 3, 4>& open, const Eigen::Matrix<float, 3, 4>& close) {
  // Column-major 3x4, one per time step.
  rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, open.data());
  rtcSetGeometryTransform(g, 1, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, close.data());
}

RTCGeometry MakeTriangleGeometry(RTCDevice device, const Mesh& mesh) {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.positions.size()));
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    v[3 * i + 0] = mesh.positions[i].x();
    v[3 * i + 1] = mesh.positions[i].y();
    v[3 * i + 2] = mesh.positions[i].z();
  }
  auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                           3 * sizeof(unsigned), mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) t[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
  }
  rtcCommitGeometry(g);
  return g;
}

Eigen::Quaterniond Rotation(const Eigen::Isometry3d& X) { return Eigen::Quaterniond(X.linear()).normalized(); }

}  // namespace

class Renderer::Impl {
 public:
  Impl(const scenes::Scene& scene, const scenes::Humanoid& body);

  Frame Render(const CameraModel& camera, const Exposure& exposure, const FrameRequest& request);
  const std::string& isa() const { return isa_; }

 private:
  Instance& AddInstance(std::vector<Part> parts, unsigned mask, bool moving);
  void SetState(const Exposure& exposure, View view);
  // Traces one primary ray and shades it; returns linear RGB and fills depth/id when asked.
  Eigen::Vector3f Shade(const Eigen::Vector3f& org, const Eigen::Vector3f& dir, float time, unsigned mask,
                        float* depth, std::uint32_t* id) const;

  std::string isa_;
  internal::Device device_;
  internal::Scene top_;
  std::vector<Instance> instances_;
  int ball_instance_ = -1;
  int head_instance_ = -1;
  Eigen::Vector3f sun_dir_;
  float sun_, ambient_;
  std::uint64_t seed_;
};

namespace {
std::string PinnedIsa() {
  const char* env = std::getenv("EYECATCH_EMBREE_ISA");
  return env != nullptr && *env != '\0' ? env : "avx2";
}
}  // namespace

Renderer::Impl::Impl(const scenes::Scene& scene, const scenes::Humanoid& body)
    : isa_(PinnedIsa()), device_(isa_), top_(device_),
      sun_dir_(scene.light.sun_direction.normalized().cast<float>()),
      sun_(static_cast<float>(scene.light.sun_intensity)), ambient_(static_cast<float>(scene.light.ambient)),
      seed_(scene.seed) {
  // The static world: a 100 m ground and an open room of three textured walls, 3 m high.
  {
    std::vector<Part> parts(4);
    parts[0].surface = Surface::kGround;
    parts[0].mesh = internal::MakeQuad({-50, -50, 0}, {50, -50, 0}, {50, 50, 0}, {-50, 50, 0});
    const float h = 3.0f;
    parts[1].mesh = internal::MakeQuad({8, 4, 0}, {8, -4, 0}, {8, -4, h}, {8, 4, h});      // back wall
    parts[2].mesh = internal::MakeQuad({-2, 4, 0}, {8, 4, 0}, {8, 4, h}, {-2, 4, h});      // left wall
    parts[3].mesh = internal::MakeQuad({8, -4, 0}, {-2, -4, 0}, {-2, -4, h}, {8, -4, h});  // right wall
    for (int w = 1; w <= 3; ++w) parts[w].surface = Surface::kWall, parts[w].wall_index = w - 1;
    for (const auto& d : scene.world.distractors) {
      Part p;
      p.surface = Surface::kStatic;
      p.albedo = d.color.cast<float>();
      p.id = ObjectId::kDistractor;
      p.mesh = internal::MakeSphere(d.position.cast<float>(), static_cast<float>(d.radius_m), 4);
      parts.push_back(std::move(p));
    }
    AddInstance(std::move(parts), kMaskAll, false);
  }
  // The ball, in its own frame (centre at the origin).
  {
    std::vector<Part> parts(1);
    parts[0].surface = Surface::kBall;
    parts[0].albedo = scene.ball.color.cast<float>();
    parts[0].id = ObjectId::kBall;
    parts[0].mesh = internal::MakeSphere(Eigen::Vector3f::Zero(), static_cast<float>(scene.ball.radius_m), 4);
    ball_instance_ = static_cast<int>(instances_.size());
    AddInstance(std::move(parts), kMaskAll, true);
  }
  // The body: one instance per link, one part per material.
  const Eigen::Vector3f colours[] = {scene.character.shirt_color.cast<float>(),
                                     scene.character.skin_color.cast<float>(),
                                     Eigen::Vector3f(0.12f, 0.12f, 0.14f)};
  for (int link = 0; link < scenes::kNumLinks; ++link) {
    std::vector<Part> parts(3);
    for (int m = 0; m < 3; ++m) {
      parts[m].surface = Surface::kBody;
      parts[m].albedo = colours[m];
      parts[m].id = ObjectId::kBody;
    }
    bool any = false;
    for (const auto& c : body.shapes()) {
      if (c.link != link) continue;
      parts[static_cast<int>(c.material)].mesh.Append(
          internal::MakeCapsule(c.a_L.cast<float>(), c.b_L.cast<float>(), static_cast<float>(c.radius)));
      any = true;
    }
    if (!any) continue;
    std::erase_if(parts, [](const Part& p) { return p.mesh.triangles.empty(); });
    // The eye sits inside the head: eye rays do not see it (nor its shadow).
    const bool is_head = link == scenes::kHead;
    if (is_head) head_instance_ = static_cast<int>(instances_.size());
    AddInstance(std::move(parts), is_head ? kMaskThirdPerson : kMaskAll, true).link = link;
  }
}

Instance& Renderer::Impl::AddInstance(std::vector<Part> parts, unsigned mask, bool moving) {
  Instance inst;
  inst.scene = std::make_unique<internal::Scene>(device_);
  rtcSetSceneBuildQuality(inst.scene->get(), RTC_BUILD_QUALITY_HIGH);
  for (const Part& p : parts) {
    RTCGeometry g = MakeTriangleGeometry(device_.get(), p.mesh);
    rtcAttachGeometry(inst.scene->get(), g);  // geomIDs follow the order of parts
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(inst.scene->get());
  inst.parts = std::move(parts);
  inst.geometry = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(inst.geometry, inst.scene->get());
  rtcSetGeometryMask(inst.geometry, mask);
  inst.M_open = inst.M_close = ToMatrix(Eigen::Isometry3d::Identity());
  if (moving) {
    rtcSetGeometryTimeStepCount(inst.geometry, 2);
    SetTransforms(inst.geometry, inst.M_open, inst.M_close);
  } else {
    rtcSetGeometryTransform(inst.geometry, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, inst.M_open.data());
  }
  rtcCommitGeometry(inst.geometry);
  rtcAttachGeometry(top_.get(), inst.geometry);  // instIDs follow the order of instances_
  instances_.push_back(std::move(inst));
  return instances_.back();
}

void Renderer::Impl::SetState(const Exposure& e, View view) {
  for (Instance& inst : instances_) {
    const bool is_ball = &inst == &instances_[ball_instance_];
    if (!is_ball && inst.link < 0) continue;
    if (is_ball) {
      inst.M_open = ToMatrix(Eigen::Isometry3d(Eigen::Translation3d(e.open.p_WBall)));
      inst.M_close = ToMatrix(Eigen::Isometry3d(Eigen::Translation3d(e.close.p_WBall)));
      rtcSetGeometryMask(inst.geometry, e.close.ball_visible ? kMaskAll : kMaskThirdPerson);
    } else {
      inst.M_open = ToMatrix(e.open.X_WL[inst.link]);
      inst.M_close = ToMatrix(e.close.X_WL[inst.link]);
    }
    SetTransforms(inst.geometry, inst.M_open, inst.M_close);
    rtcCommitGeometry(inst.geometry);
  }
  rtcCommitScene(top_.get());
  (void)view;
}

Eigen::Vector3f Renderer::Impl::Shade(const Eigen::Vector3f& org, const Eigen::Vector3f& dir, float time,
                                      unsigned mask, float* depth, std::uint32_t* id) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = org.x(), rh.ray.org_y = org.y(), rh.ray.org_z = org.z();
  rh.ray.dir_x = dir.x(), rh.ray.dir_y = dir.y(), rh.ray.dir_z = dir.z();
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.time = time;
  rh.ray.mask = mask;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(top_.get(), &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
    if (depth) *depth = std::numeric_limits<float>::infinity();
    if (id) *id = static_cast<std::uint32_t>(ObjectId::kBackground);
    return internal::SkyRadiance(dir);
  }
  const Instance& inst = instances_[rh.hit.instID[0]];
  const Part& part = inst.parts[rh.hit.geomID];
  if (depth) *depth = rh.ray.tfar;
  if (id) *id = static_cast<std::uint32_t>(part.id);

  // Shading normal: the mesh's vertex normals, carried to the world by the instance transform at
  // this ray's time (the same linear interpolation Embree applies to the geometry).
  const Eigen::Vector3i& tri = part.mesh.triangles[rh.hit.primID];
  const float u = rh.hit.u, v = rh.hit.v;
  const Eigen::Vector3f n_O = (1 - u - v) * part.mesh.normals[tri[0]] + u * part.mesh.normals[tri[1]] +
                              v * part.mesh.normals[tri[2]];
  const Eigen::Matrix3f L = (1 - time) * inst.M_open.leftCols<3>() + time * inst.M_close.leftCols<3>();
  Eigen::Vector3f n = (L.inverse().transpose() * n_O).normalized();
  Eigen::Vector3f ng = (L.inverse().transpose() * Eigen::Vector3f(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z)).normalized();
  if (ng.dot(dir) > 0) ng = -ng;
  if (n.dot(ng) < 0) n = -n;

  const Eigen::Vector3f p = org + rh.ray.tfar * dir;
  Eigen::Vector3f albedo = part.albedo;
  if (part.surface == Surface::kGround) albedo = internal::GroundAlbedo(p);
  if (part.surface == Surface::kWall) albedo = internal::WallAlbedo(p, part.wall_index);

  float light = ambient_;
  const float cos_sun = n.dot(sun_dir_);
  if (cos_sun > 0 && ng.dot(sun_dir_) > 0) {
    RTCRay shadow;
    const Eigen::Vector3f o = p + 1e-4f * ng;
    shadow.org_x = o.x(), shadow.org_y = o.y(), shadow.org_z = o.z();
    shadow.dir_x = sun_dir_.x(), shadow.dir_y = sun_dir_.y(), shadow.dir_z = sun_dir_.z();
    shadow.tnear = 0.0f;
    shadow.tfar = std::numeric_limits<float>::infinity();
    shadow.time = time;
    shadow.mask = mask;
    shadow.id = 0;
    shadow.flags = 0;
    rtcOccluded1(top_.get(), &ctx, &shadow);
    if (shadow.tfar >= 0.0f) light += sun_ * cos_sun;  // tfar is set to -inf when occluded
  }
  return albedo * light;
}

Frame Renderer::Impl::Render(const CameraModel& camera, const Exposure& e, const FrameRequest& request) {
  SetState(e, request.view);
  const int W = camera.width(), H = camera.height();
  Frame frame;
  frame.rgb = ImageRgb8(W, H, 3);
  if (request.aovs) {
    frame.depth = ImageF(W, H, 1, 0.0f);
    frame.ids = Image<std::uint32_t>(W, H, 1, 0u);
  }
  const unsigned mask = request.view == View::kEye ? kMaskEye : kMaskThirdPerson;
  const int spp = request.samples_per_pixel;
  const int grid = static_cast<int>(std::lround(std::sqrt(static_cast<double>(spp))));
  const bool stratified = grid * grid == spp;
  // Time strata are visited in a scrambled order so that time and position decorrelate.
  const int time_stride = [&] {
    for (int s = static_cast<int>(spp * 0.618) | 1; s < 4 * spp + 3; s += 2) {
      int a = s, b = spp;
      while (b) a %= b, std::swap(a, b);
      if (a == 1) return s;
    }
    return 1;
  }();
  const Eigen::Quaterniond q_open = Rotation(e.X_WC_open), q_close = Rotation(e.X_WC_close);
  const Eigen::Vector3d p_open = e.X_WC_open.translation(), p_close = e.X_WC_close.translation();
  const std::uint64_t seed = seed_, frame_index = request.frame_index;

  tbb::parallel_for(tbb::blocked_range2d<int>(0, H, 16, 0, W, 16), [&](const tbb::blocked_range2d<int>& r) {
    for (int y = r.rows().begin(); y < r.rows().end(); ++y) {
      for (int x = r.cols().begin(); x < r.cols().end(); ++x) {
        std::uint8_t* out = &frame.rgb.at(x, y, 0);
        if (!camera.IsValidPixel({double(x), double(y)})) {
          out[0] = out[1] = out[2] = 0;
          continue;
        }
        RandomStream rng(seed, StreamPurpose::kPixelSample, {frame_index, std::uint64_t(y) * W + x});
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        for (int s = 0; s < spp; ++s) {
          double jx = rng.Uniform(), jy = rng.Uniform();
          if (stratified) jx = ((s % grid) + jx) / grid, jy = ((s / grid) + jy) / grid;
          const double tau = spp == 1 ? 1.0 : (((s * time_stride) % spp) + rng.Uniform()) / spp;
          const Eigen::Vector3d d_C = camera.PixelToRay({x - 0.5 + jx, y - 0.5 + jy});
          const Eigen::Vector3d d_W = q_open.slerp(tau, q_close) * d_C;
          const Eigen::Vector3d o_W = (1 - tau) * p_open + tau * p_close;
          sum += Shade(o_W.cast<float>(), d_W.cast<float>(), static_cast<float>(tau), mask, nullptr, nullptr);
        }
        const Eigen::Vector3f c = sum / static_cast<float>(spp);
        for (int k = 0; k < 3; ++k) out[k] = internal::LinearToSrgb8(c[k]);
        if (request.aovs) {
          const Eigen::Vector3d d_W = q_close * camera.PixelToRay({double(x), double(y)});
          Shade(p_close.cast<float>(), d_W.cast<float>(), 1.0f, mask, &frame.depth.at(x, y), &frame.ids.at(x, y));
        }
      }
    }
  });
  return frame;
}

Renderer::Renderer(const scenes::Scene& scene, const scenes::Humanoid& body)
    : impl_(std::make_unique<Impl>(scene, body)) {}
Renderer::~Renderer() = default;
Frame Renderer::Render(const CameraModel& camera, const Exposure& exposure, const FrameRequest& request) {
  return impl_->Render(camera, exposure, request);
}
const std::string& Renderer::isa() const { return impl_->isa(); }

}  // namespace eyecatch::render
