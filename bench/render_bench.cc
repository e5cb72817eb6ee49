// The eye renderer against its own floor: the default eye frame (256 x 256 foveated, 4 spp, shadows)
// rendered by the renderer, and the very same primary and shadow packets traced by a bare
// rtcIntersect16 + rtcOccluded16 loop over the same tiles, alternately in the same run.
//
// Counters (ratios from the same run, the machine is noisy):
//   vs_bare_embree  our frame rate / the bare loop's (1 = the renderer costs nothing beyond Embree):
//                   the median over iterations of bare / ours, each pair timed back to back (robust to
//                   the bursts of a shared machine)
//   frame_ms, bare_ms, Mrays_s (primary + shadow rays per second of ours)
//   rays            primary rays of the foveated frame
//   uniform_rays    primary rays of a uniform-acuity image (equidistant, every pixel MAR0) over the
//                   same field of view, at the same spp; uniform_ratio = uniform_rays / rays
//   pinhole_rays    the same for a pinhole whose centre pixel is MAR0 (its pixels shrink off-axis)
// Arguments: 0 = the ISA chosen without EYECATCH_EMBREE_ISA (the best the CPU runs: avx512 here),
// 1 = avx2, for the ISA policy's comparison.
// These render with full sampling (FrameRequest's default). BM_AdaptivePaired renders the same frame with
// full and with adaptive sampling (the scene's default, eye.adaptive_sampling) alternately:
//   adaptive_speedup  full frame time / adaptive frame time, the median of back-to-back pairs
//   full_ms, adaptive_ms; primary_full, primary_adaptive, shadow_full, shadow_adaptive (rays per frame);
//   primary_share     primary_adaptive / primary_full
// BM_SmearTierPaired renders a 10 ms exposure of the flying ball with and without the smear tier
// (16 samples near the moving ball: eye.smear_samples_per_pixel, off by default)
// alternately, adaptive sampling as the scene sets it; argument 0: the eye still (adaptive), 1: a
// 400 deg/s saccade (every pixel at spp):
//   smear_cost        tier frame time / no-tier frame time, the median of back-to-back pairs
//   primary_tier, primary_off (rays per frame), tier_pixels (pixels the tier sampled)
// BM_IsaPaired renders the frame with the best-ISA (avx512) and an avx2 renderer alternately: avx2_over_avx512 is
// the median ratio of their frame times. BM_UniformEquivalent renders the uniform image above, for the
// time it would cost.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <vector>

#include "core/fisheye_camera.h"
#include "core/foveated_camera.h"
#include "core/median.h"
#include "core/pinhole_camera.h"
#include "core/rotation.h"
#include "render/eye_camera.h"
#include "render/eye_renderer.h"
#include "scenes/ball_flight.h"
#include "scenes/humanoid.h"
#include "scenes/scene_loader.h"

namespace {

using namespace eyecatch;
using Clock = std::chrono::steady_clock;

struct Setup {
  scenes::Scene scene = scenes::DefaultScene();
  scenes::Humanoid body{scene.character};
  std::unique_ptr<CameraModel> camera = render::MakeEyeCamera(scene.eye);
  render::Exposure exposure;
  render::FrameRequest request;

  // The eye in its socket at rest, fixating the ball in flight at t (0.4 s: rising, 3 m away).
  explicit Setup(double t = 0.4, double exposure_s = 0.0, double saccade_deg_s = 0.0) {
    const scenes::BallFlight flight(scene.ball, scene.duration_s);
    const scenes::HumanoidPose pose = body.ForwardKinematics(body.rest());
    const Eigen::Vector3d eye = pose.X_WL[scenes::kHead] * body.X_HE0().translation();
    auto eye_at = [&](double ti, double az_offset) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = eye;
      const Eigen::Vector2d d = AzElFromDirection(flight.PositionAt(t) - eye);
      X.linear() = RotationFromAzEl(d.x() + az_offset, d.y());
      return X;
    };
    auto state_at = [&](double ti) {
      render::SceneState s;
      s.p_WBall = flight.PositionAt(ti);
      s.X_WL = pose.X_WL;
      return s;
    };
    const double rate = saccade_deg_s * 3.14159265358979 / 180.0;
    exposure.X_WC_open = eye_at(t - exposure_s, -rate * exposure_s);
    exposure.X_WC_close = eye_at(t, 0.0);
    exposure.open = state_at(t - exposure_s);
    exposure.close = state_at(t);
    if (exposure_s > 0) {
      for (int k = 1; k < scene.eye.exposure_steps - 1; ++k) {
        const double f = static_cast<double>(k) / (scene.eye.exposure_steps - 1);
        exposure.X_WC_inner.push_back(eye_at(t - (1 - f) * exposure_s, -rate * (1 - f) * exposure_s));
        exposure.inner.push_back(state_at(t - (1 - f) * exposure_s));
      }
    }
    request.samples_per_pixel = scene.eye.samples_per_pixel;
  }
};

void SetIsa(int arg) {
  if (arg == 1) {
    setenv("EYECATCH_EMBREE_ISA", "avx2", 1);
  } else {
    unsetenv("EYECATCH_EMBREE_ISA");
  }
}

void RunVsBare(benchmark::State& state, Setup& setup) {
  render::Renderer renderer(setup.scene, setup.body);
  render::RecordedRays rays;
  renderer.RecordRays(*setup.camera, setup.exposure, setup.request, &rays);
  double ours_s = 0, bare_s = 0;
  std::vector<double> ratios;
  std::uint64_t checksum = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const render::Frame f = renderer.Render(*setup.camera, setup.exposure, setup.request);
    const auto t1 = Clock::now();
    checksum += renderer.TraceBare(rays);
    const auto t2 = Clock::now();
    benchmark::DoNotOptimize(f.rgb.data());
    const double ours = std::chrono::duration<double>(t1 - t0).count();
    const double bare = std::chrono::duration<double>(t2 - t1).count();
    ours_s += ours;
    bare_s += bare;
    ratios.push_back(bare / ours);
    state.SetIterationTime(ours);
  }
  benchmark::DoNotOptimize(checksum);
  const double n = static_cast<double>(state.iterations());
  const double primary = static_cast<double>(rays.primary_rays()), shadow = static_cast<double>(rays.shadow_rays());
  state.counters["vs_bare_embree"] = eyecatch::Median(ratios);
  state.counters["frame_ms"] = 1e3 * ours_s / n;
  state.counters["bare_ms"] = 1e3 * bare_s / n;
  state.counters["Mrays_s"] = (primary + shadow) * n / ours_s * 1e-6;
  state.counters["rays"] = primary;
  state.counters["shadow_rays"] = shadow;
  state.SetLabel(renderer.isa());
}

void ReportUniform(benchmark::State& state, const Setup& setup) {
  const auto* fov = dynamic_cast<const FoveatedCamera*>(setup.camera.get());
  if (!fov) return;
  const double spp = setup.request.samples_per_pixel;
  const double rays = static_cast<double>(fov->width()) * fov->height() * spp;
  // The same horizontal and vertical field: the angles at the edge midpoints.
  const double half_h = fov->HalfFieldOfView(), half_v = fov->EccentricityAtRadius(0.5 * fov->height());
  const double uniform = std::ceil(2 * half_h / fov->mar0_rad()) * std::ceil(2 * half_v / fov->mar0_rad()) * spp;
  const double pinhole = std::ceil(2 * std::tan(half_h) / fov->mar0_rad()) * std::ceil(2 * std::tan(half_v) / fov->mar0_rad()) * spp;
  state.counters["uniform_rays"] = uniform;
  state.counters["uniform_ratio"] = uniform / rays;
  state.counters["pinhole_rays"] = pinhole;
  state.counters["pinhole_ratio"] = pinhole / rays;
}

void BM_EyeFrame(benchmark::State& state) {
  SetIsa(static_cast<int>(state.range(0)));
  Setup setup;
  RunVsBare(state, setup);
  ReportUniform(state, setup);
  SetIsa(0);
}
BENCHMARK(BM_EyeFrame)->Arg(0)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);

// A 10 ms exposure during a 400 deg/s saccade, the ball moving: motion-blurred instances and camera.
void BM_EyeFrameSaccadeBlur(benchmark::State& state) {
  Setup setup(0.4, 0.01, 400.0);
  RunVsBare(state, setup);
}
BENCHMARK(BM_EyeFrameSaccadeBlur)->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_IsaPaired(benchmark::State& state) {
  Setup setup;
  SetIsa(0);
  render::Renderer avx512(setup.scene, setup.body);
  SetIsa(1);
  render::Renderer avx2(setup.scene, setup.body);
  SetIsa(0);
  std::vector<double> ratios;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(avx512.Render(*setup.camera, setup.exposure, setup.request).rgb.data());
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(avx2.Render(*setup.camera, setup.exposure, setup.request).rgb.data());
    const auto t2 = Clock::now();
    ratios.push_back(std::chrono::duration<double>(t2 - t1).count() / std::chrono::duration<double>(t1 - t0).count());
  }
  state.counters["avx2_over_avx512"] = eyecatch::Median(ratios);
}
BENCHMARK(BM_IsaPaired)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Runs a then b back to back each iteration; returns the median of time(a) / time(b), and their total times.
template <class A, class B>
double PairedRatio(benchmark::State& state, const A& a, const B& b, double* a_s, double* b_s) {
  std::vector<double> ratios;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    a();
    const auto t1 = Clock::now();
    b();
    const auto t2 = Clock::now();
    const double ta = std::chrono::duration<double>(t1 - t0).count(), tb = std::chrono::duration<double>(t2 - t1).count();
    *a_s += ta, *b_s += tb;
    ratios.push_back(ta / tb);
  }
  return eyecatch::Median(ratios);
}

void BM_AdaptivePaired(benchmark::State& state) {
  Setup setup;
  render::Renderer renderer(setup.scene, setup.body);
  render::FrameRequest full = setup.request, adaptive = setup.request;
  full.adaptive_sampling = false;
  adaptive.adaptive_sampling = setup.scene.eye.adaptive_sampling;
  adaptive.adaptive_threshold = static_cast<float>(setup.scene.eye.adaptive_threshold);
  double full_s = 0, adaptive_s = 0;
  render::Frame f, a;
  const double speedup = PairedRatio(
      state, [&] { f = renderer.Render(*setup.camera, setup.exposure, full); },
      [&] { a = renderer.Render(*setup.camera, setup.exposure, adaptive); }, &full_s, &adaptive_s);
  const double n = static_cast<double>(state.iterations());
  state.counters["adaptive_speedup"] = speedup;
  state.counters["full_ms"] = 1e3 * full_s / n;
  state.counters["adaptive_ms"] = 1e3 * adaptive_s / n;
  state.counters["primary_full"] = static_cast<double>(f.primary_rays);
  state.counters["primary_adaptive"] = static_cast<double>(a.primary_rays);
  state.counters["shadow_full"] = static_cast<double>(f.shadow_rays);
  state.counters["shadow_adaptive"] = static_cast<double>(a.shadow_rays);
  state.counters["primary_share"] = static_cast<double>(a.primary_rays) / static_cast<double>(f.primary_rays);
}
BENCHMARK(BM_AdaptivePaired)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_SmearTierPaired(benchmark::State& state) {
  Setup setup(0.4, 0.01, state.range(0) == 1 ? 400.0 : 0.0);
  render::Renderer renderer(setup.scene, setup.body);
  render::FrameRequest tier = render::EyeFrameRequest(setup.scene.eye, 0), off = tier;
  tier.aovs = off.aovs = true;  // the samples AOV counts the tier's pixels (both pay for the AOVs)
  tier.smear_samples_per_pixel = 16;
  off.smear_samples_per_pixel = 0;
  render::Frame t, o;
  double tier_s = 0, off_s = 0;
  const double cost = PairedRatio(
      state, [&] { t = renderer.Render(*setup.camera, setup.exposure, tier); },
      [&] { o = renderer.Render(*setup.camera, setup.exposure, off); }, &tier_s, &off_s);
  int tier_pixels = 0;
  for (int y = 0; y < t.samples.height(); ++y) {
    for (int x = 0; x < t.samples.width(); ++x) tier_pixels += t.samples.at(x, y) == tier.smear_samples_per_pixel;
  }
  state.counters["smear_cost"] = cost;
  state.counters["primary_tier"] = static_cast<double>(t.primary_rays);
  state.counters["primary_off"] = static_cast<double>(o.primary_rays);
  state.counters["tier_pixels"] = tier_pixels;
}
BENCHMARK(BM_SmearTierPaired)->Arg(0)->Arg(1)->ArgName("saccade")->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The uniform-acuity image with the foveal resolution over the same field of view.
void BM_UniformEquivalent(benchmark::State& state) {
  Setup setup;
  const auto* fov = dynamic_cast<const FoveatedCamera*>(setup.camera.get());
  const int n = static_cast<int>(std::ceil(2 * fov->HalfFieldOfView() / fov->mar0_rad()));
  const FisheyeCamera uniform = FisheyeCamera::FromFieldOfView(n, n, 2 * fov->HalfFieldOfView());
  render::Renderer renderer(setup.scene, setup.body);
  for (auto _ : state) {
    const render::Frame f = renderer.Render(uniform, setup.exposure, setup.request);
    benchmark::DoNotOptimize(f.rgb.data());
  }
  state.counters["width"] = n;
  state.counters["rays"] = static_cast<double>(n) * n * setup.request.samples_per_pixel;
}
BENCHMARK(BM_UniformEquivalent)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
