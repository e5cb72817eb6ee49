#include "render/eye_renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <limits>
#include <numeric>
#include <optional>

#include "core/check.h"
#include "render/internal/camera_path.h"
#include "render/internal/embree_handles.h"
#include "render/internal/embree_isa.h"
#include "render/internal/pixel_sampler.h"
#include "render/internal/scene_geometry.h"
#include "render/internal/smear_footprint.h"
#include "render/internal/tile_renderer.h"

namespace eyecatch::render {

using internal::kLanes;
using internal::kTile;
using internal::PacketRecord;

namespace {
constexpr std::size_t kMaxKeyframes = 129;  // Embree's motion step limit

// f(i) for i in [0, n) (tiles or rows) on the worker threads.
template <class F>
void ForEach(int n, const F& f) {
  tbb::parallel_for(tbb::blocked_range<int>(0, n), [&](const tbb::blocked_range<int>& r) {
    for (int t = r.begin(); t < r.end(); ++t) f(t);
  });
}

// The tiles (row-major indices) a rectangle of pixels meets.
std::vector<int> TilesMeeting(const PixelRect& r, int tiles_x, int tiles_y) {
  std::vector<int> out;
  if (r.width <= 0 || r.height <= 0) return out;
  const int tx0 = std::clamp(r.x / kTile, 0, tiles_x), tx1 = std::clamp((r.x + r.width - 1) / kTile + 1, 0, tiles_x);
  const int ty0 = std::clamp(r.y / kTile, 0, tiles_y), ty1 = std::clamp((r.y + r.height - 1) / kTile + 1, 0, tiles_y);
  for (int ty = ty0; ty < ty1; ++ty) {
    for (int tx = tx0; tx < tx1; ++tx) out.push_back(ty * tiles_x + tx);
  }
  return out;
}
}  // namespace

struct RecordedRays::Data {
  unsigned mask = 0;
  std::vector<std::vector<PacketRecord>> tiles;  // by tile index, in the order traced
};
RecordedRays::RecordedRays() : data_(std::make_unique<Data>()) {}
RecordedRays::~RecordedRays() = default;
RecordedRays::RecordedRays(RecordedRays&&) noexcept = default;
RecordedRays& RecordedRays::operator=(RecordedRays&&) noexcept = default;
std::int64_t RecordedRays::primary_rays() const {
  std::int64_t n = 0;
  for (const auto& t : data_->tiles) {
    for (const auto& p : t) n += p.shadow ? 0 : std::popcount(p.valid);
  }
  return n;
}
std::int64_t RecordedRays::shadow_rays() const {
  std::int64_t n = 0;
  for (const auto& t : data_->tiles) {
    for (const auto& p : t) n += p.shadow ? std::popcount(p.valid) : 0;
  }
  return n;
}

class Renderer::Impl {
 public:
  Impl(const scenes::Scene& scene, const scenes::Humanoid& body);

  Frame Render(const CameraModel& camera, const Exposure& exposure, const FrameRequest& request,
               RecordedRays::Data* record);
  std::uint64_t TraceBare(const RecordedRays::Data& rays) const;
  // Adaptive sampling over the traced tiles (of `tiles` in the frame).
  void RenderAdaptive(float threshold_levels, const std::vector<int>& traced, int tiles, internal::FrameJob* job);
  const std::string& isa() const { return isa_; }

  // The smear tier's sampler and 4 x 4 blocks where the eye sees the ball move (none when the request
  // has no tier above its samples, or the ball is still or hidden from the eye).
  struct SmearTier {
    std::optional<internal::PixelSampler> sampler;
    std::vector<std::uint8_t> blocks;
  };
  int num_triangles() const { return geometry_.num_triangles(); }

 private:
  // What every tile of the frame reads: the scene, camera, path, sampler, light and the frame's outputs.
  void SetUpJob(const CameraModel& camera, const internal::CameraPath& path, const internal::PixelSampler& sampler,
                const FrameRequest& request, Frame* frame, internal::FrameJob* job) const;
  void SetUpSmearTier(const CameraModel& camera, const internal::CameraPath& path, const Exposure& e,
                      const std::vector<const SceneState*>& states, const FrameRequest& request, SmearTier* tier,
                      internal::FrameJob* job) const;

  std::string isa_;
  internal::Device device_;
  internal::SceneGeometry geometry_;
  Eigen::Vector3f sun_dir_;
  float sun_, ambient_;
  alignas(64) float sun_x_[kLanes], sun_y_[kLanes], sun_z_[kLanes];  // shadow ray directions
  std::uint64_t seed_;
  double ball_radius_m_;
  internal::SensorNoise eye_noise_;
  internal::AdaptivePass adaptive_;  // adaptive sampling's buffers, kept between frames
};

Renderer::Impl::Impl(const scenes::Scene& scene, const scenes::Humanoid& body)
    : isa_(ToString(internal::ChosenIsa())), device_(isa_), geometry_(device_, scene, body),
      sun_dir_(scene.light.sun_direction.normalized().cast<float>()),
      sun_(static_cast<float>(scene.light.sun_intensity)), ambient_(static_cast<float>(scene.light.ambient)),
      seed_(scene.seed), ball_radius_m_(scene.ball.radius_m) {
  std::fill_n(sun_x_, kLanes, sun_dir_.x());
  std::fill_n(sun_y_, kLanes, sun_dir_.y());
  std::fill_n(sun_z_, kLanes, sun_dir_.z());
  eye_noise_.light_level = scene.eye.light_level;
  eye_noise_.read_noise_e = scene.eye.read_noise_e;
}

void Renderer::Impl::SetUpJob(const CameraModel& camera, const internal::CameraPath& path,
                              const internal::PixelSampler& sampler, const FrameRequest& request, Frame* frame,
                              internal::FrameJob* job) const {
  const int W = camera.width(), H = camera.height();
  frame->rgb = ImageRgb8(W, H, 3);
  if (request.aovs) {
    frame->depth = ImageF(W, H, 1, std::numeric_limits<float>::infinity());  // invalid pixels see nothing
    frame->ids = Image<std::uint32_t>(W, H, 1, 0u);
    frame->samples = Image<std::uint16_t>(W, H, 1, std::uint16_t{0});
  }
  job->geometry = &geometry_;
  job->camera = &camera;
  job->path = &path;
  job->sampler = &sampler;
  job->tables = geometry_.tables();
  job->tables.sun_x = sun_dir_.x(), job->tables.sun_y = sun_dir_.y(), job->tables.sun_z = sun_dir_.z();
  job->tables.sun = sun_;
  job->tables.ambient = ambient_;
  job->sun_x = sun_x_, job->sun_y = sun_y_, job->sun_z = sun_z_;
  job->mask = request.view == View::kEye ? internal::kMaskEye : internal::kMaskThirdPerson;
  job->all_valid = camera.AllPixelsValid();
  job->aovs = request.aovs;
  if (request.view == View::kEye && request.sensor_noise) job->noise = eye_noise_;
  job->seed = seed_;
  job->frame_index = request.frame_index;
  job->width = W;
  job->height = H;
  job->tiles_x = (W + kTile - 1) / kTile;
  job->frame = frame;
}

void Renderer::Impl::SetUpSmearTier(const CameraModel& camera, const internal::CameraPath& path, const Exposure& e,
                                    const std::vector<const SceneState*>& states, const FrameRequest& request,
                                    SmearTier* tier, internal::FrameJob* job) const {
  if (!(request.smear_samples_per_pixel > request.samples_per_pixel && geometry_.ball_moving() &&
        (request.view != View::kEye || e.close.ball_visible))) {
    return;
  }
  std::vector<Eigen::Vector3d> ball;
  for (const SceneState* s : states) ball.push_back(s->p_WBall);
  tier->blocks = internal::SmearBlocks(camera, path, ball, ball_radius_m_);
  tier->sampler.emplace(seed_, request.frame_index, request.smear_samples_per_pixel);
  job->smear_sampler = &*tier->sampler;
  job->smear_blocks = tier->blocks.data();
  job->smear_blocks_x = (camera.width() + 3) / 4, job->smear_blocks_y = (camera.height() + 3) / 4;
}

Frame Renderer::Impl::Render(const CameraModel& camera, const Exposure& e, const FrameRequest& request,
                             RecordedRays::Data* record) {
  EYECATCH_CHECK(e.X_WC_inner.size() == e.inner.size(), "Exposure: X_WC_inner and inner differ in length");
  EYECATCH_CHECK(e.inner.size() + 2 <= kMaxKeyframes, "Exposure: at most 127 inner keyframes");
  EYECATCH_CHECK(request.samples_per_pixel >= 1, "FrameRequest: samples_per_pixel >= 1");
  std::vector<const SceneState*> states = {&e.open};
  std::vector<Eigen::Isometry3d> poses = {e.X_WC_open};
  for (std::size_t k = 0; k < e.inner.size(); ++k) states.push_back(&e.inner[k]), poses.push_back(e.X_WC_inner[k]);
  states.push_back(&e.close);
  poses.push_back(e.X_WC_close);
  geometry_.SetMotion(states);
  const internal::CameraPath path(poses);
  const internal::PixelSampler sampler(seed_, request.frame_index, request.samples_per_pixel);
  Frame frame;
  internal::FrameJob job;
  SetUpJob(camera, path, sampler, request, &frame, &job);
  const int tiles = job.tiles_x * ((camera.height() + kTile - 1) / kTile);
  if (record) {
    record->mask = job.mask;
    record->tiles.assign(tiles, {});
    job.record = &record->tiles;
  }
  std::vector<internal::RayCount> counts(tiles);
  job.counts = &counts;
  std::vector<int> traced;
  if (request.region) {
    traced = TilesMeeting(*request.region, job.tiles_x, (camera.height() + kTile - 1) / kTile);
  } else {
    traced.resize(static_cast<std::size_t>(tiles));
    std::iota(traced.begin(), traced.end(), 0);
  }
  SmearTier tier;
  SetUpSmearTier(camera, path, e, states, request, &tier, &job);
  // A camera moving in the exposure moves every pixel: adaptive sampling would refine them all.
  if (request.adaptive_sampling && request.samples_per_pixel > 1 && !path.moving()) {
    RenderAdaptive(request.adaptive_threshold, traced, tiles, &job);
  } else {
    ForEach(static_cast<int>(traced.size()), [&](int i) { internal::RenderTile(job, traced[static_cast<std::size_t>(i)]); });
  }
  for (const internal::RayCount& c : counts) {
    frame.primary_rays += c.primary, frame.shadow_rays += c.shadow, frame.full_primary_rays += c.full_primary;
  }
  return frame;
}

// Pass 1 over the traced tiles (the whole frame, or a region's), the neighbour tests and edge flags over the whole
// frame, then pass 2 over the traced tiles: each a loop over fixed tiles or rows, so what is refined never depends
// on which thread ran which part.
void Renderer::Impl::RenderAdaptive(float threshold_levels, const std::vector<int>& traced, int tiles,
                                    internal::FrameJob* job) {
  internal::AdaptivePass& a = adaptive_;
  a.threshold_levels = threshold_levels;
  a.sums.resize(static_cast<std::size_t>(tiles) * 3 * kTile * kTile);  // pass 1 writes every traced entry
  a.look.Resize(job->width, job->height);
  a.right.resize(a.look.shape.size());
  a.down.resize(a.look.shape.size());
  a.edge.resize(a.look.shape.size());
  // A region: the pixels not traced count as invalid and still, so they are no traced pixel's
  // neighbour and mark no edge (nothing of an earlier frame is left in them).
  if (traced.size() < static_cast<std::size_t>(tiles)) {
    std::fill(a.look.shape.begin(), a.look.shape.end(), internal::kInvalidPixel);
    std::fill(a.look.moving.begin(), a.look.moving.end(), std::uint8_t{0});
  }
  job->adaptive = &a;
  const int n = static_cast<int>(traced.size());
  ForEach(n, [&](int i) { internal::RenderTileFirstPass(*job, traced[static_cast<std::size_t>(i)]); });
  ForEach(job->height, [&](int y) { internal::MarkPairs(a.look, a.threshold_levels, y, y + 1, a.right.data(), a.down.data()); });
  ForEach(job->height, [&](int y) { internal::MarkEdges(a.look, a.right.data(), a.down.data(), y, y + 1, a.edge.data()); });
  ForEach(n, [&](int i) { internal::RenderTileRefine(*job, traced[static_cast<std::size_t>(i)]); });
  job->adaptive = nullptr;
}

std::uint64_t Renderer::Impl::TraceBare(const RecordedRays::Data& rays) const {
  std::atomic<std::uint64_t> checksum{0};
  const int tiles = static_cast<int>(rays.tiles.size());
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles), [&](const tbb::blocked_range<int>& r) {
    std::uint64_t sum = 0;
    for (int t = r.begin(); t < r.end(); ++t) sum += internal::TraceRecorded(geometry_.scene(), rays.mask, rays.tiles[t]);
    checksum.fetch_add(sum, std::memory_order_relaxed);
  });
  return checksum.load();
}

Renderer::Renderer(const scenes::Scene& scene, const scenes::Humanoid& body)
    : impl_(std::make_unique<Impl>(scene, body)) {}
Renderer::~Renderer() = default;
Frame Renderer::Render(const CameraModel& camera, const Exposure& exposure, const FrameRequest& request) {
  return impl_->Render(camera, exposure, request, nullptr);
}
Frame Renderer::RecordRays(const CameraModel& camera, const Exposure& exposure, const FrameRequest& request,
                           RecordedRays* rays) {
  EYECATCH_CHECK(rays != nullptr, "RecordRays needs somewhere to record");
  return impl_->Render(camera, exposure, request, rays->data_.get());
}
std::uint64_t Renderer::TraceBare(const RecordedRays& rays) const { return impl_->TraceBare(*rays.data_); }
const std::string& Renderer::isa() const { return impl_->isa(); }
int Renderer::num_triangles() const { return impl_->num_triangles(); }

}  // namespace eyecatch::render
