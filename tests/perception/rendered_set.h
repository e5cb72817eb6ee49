#pragma once
// A seeded set of rendered eye images for perception tests: the ball at eccentricities 0-50 degrees and
// depths 0.5-8 m, in front of the textured walls and ground or the sky, shaded by the sun, some in the
// shadow of a grey sphere, on the foveated retina and on a pinhole camera. Generated in the test from a
// seed (core/random.h, StreamPurpose::kTest), through the renderer's public API only. The truth (the
// ball's centre in the eye frame) labels each image; a sample is redrawn when the ball would not be
// wholly visible (the id AOV, truth used for labelling only).

#include <cmath>
#include <memory>
#include <vector>

#include "core/camera_model.h"
#include "core/eye_coordinates.h"
#include "core/foveated_camera.h"
#include "core/pinhole_camera.h"
#include "core/random.h"
#include "core/rotation.h"
#include "core/units.h"
#include "render/eye_renderer.h"
#include "scenes/humanoid.h"
#include "scenes/scene_loader.h"

namespace eyecatch::testing {

// A world for perception tests: a scene (the default one unless given) rendered with the character
// at rest, through the renderer's public API.
struct TestWorld {
  explicit TestWorld(scenes::Scene s = scenes::DefaultScene()) : scene(std::move(s)) {}

  scenes::Scene scene;
  scenes::Humanoid body{scene.character};
  render::Renderer renderer{scene, body};
  scenes::HumanoidPose pose = body.ForwardKinematics(body.rest());

  Eigen::Vector3d EyePosition() const { return pose.X_WL[scenes::kHead] * body.X_HE0().translation(); }
  Eigen::Vector3d SunDirection() const { return scene.light.sun_direction.normalized(); }

  // The eye at its place in the head, with gaze (az, el) in the world.
  Eigen::Isometry3d Eye(double az, double el) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = EyePosition();
    X.linear() = RotationFromAzEl(az, el);
    return X;
  }
  Eigen::Isometry3d EyeLookingAt(const Eigen::Vector3d& target) const {
    const Eigen::Vector2d d = AzElFromDirection(target - EyePosition());
    return Eye(d.x(), d.y());
  }

  render::Frame Render(const CameraModel& camera, const render::Exposure& e, std::uint64_t frame_index, int spp = 4) {
    render::FrameRequest r;
    r.samples_per_pixel = spp;
    r.frame_index = frame_index;
    r.aovs = true;
    return renderer.Render(camera, e, r);
  }
  render::Frame Render(const CameraModel& camera, const Eigen::Isometry3d& X_WE, const Eigen::Vector3d& p_ball,
                       std::uint64_t frame_index = 0) {
    return Render(camera, Still(X_WE, p_ball), frame_index);
  }

  render::Exposure Still(const Eigen::Isometry3d& X_WE, const Eigen::Vector3d& p_ball) const {
    return render::Exposure::Still(X_WE, {p_ball, true, pose.X_WL});
  }
};

// The default world plus a grey sphere that shades part of the room from the sun.
struct ShadowWorld : TestWorld {
  static constexpr double kCasterRadius = 0.3;
  static Eigen::Vector3d CasterCentre() { return {3.0, 0.6, 2.4}; }
  static scenes::Scene MakeScene(scenes::Scene s = scenes::DefaultScene()) {
    scenes::Distractor caster;
    caster.position = CasterCentre();
    caster.radius_m = kCasterRadius;
    caster.color = Eigen::Vector3d(0.5, 0.5, 0.5);
    s.world.distractors.push_back(caster);
    return s;
  }
  ShadowWorld() : TestWorld(MakeScene()) {}
  // The same room seen through another eye (e.g. a noisy sensor: scene.eye.light_level).
  explicit ShadowWorld(scenes::Scene s) : TestWorld(MakeScene(std::move(s))) {}
};

struct RenderedSample {
  int index = 0;
  bool pinhole = false;
  bool shadowed = false;      // the ball lies (partly) in the caster's shadow
  double ecc_rad = 0.0, depth_m = 0.0;
  Eigen::Isometry3d X_WE;
  Eigen::Vector3d p_E;        // truth: ball centre in the eye frame
  render::Frame frame;
};

// Fraction of the pixels whose centre ray lies inside the ball's true cap that see the ball (1: whole).
inline double VisibleFraction(const CameraModel& camera, const render::Frame& f, const Eigen::Vector3d& p_E,
                              double radius, int* inside = nullptr) {
  const double rho = std::asin(std::min(1.0, radius / p_E.norm()));
  int n = 0, ball = 0;
  for (int y = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x) {
      if (!camera.IsValidPixel({double(x), double(y)})) continue;
      if (AngleBetween(camera.PixelToRay({double(x), double(y)}), p_E) >= rho) continue;
      ++n;
      ball += f.ids.at(x, y) == static_cast<std::uint32_t>(render::ObjectId::kBall);
    }
  }
  if (inside) *inside = n;
  return n > 0 ? static_cast<double>(ball) / n : 0.0;
}

// Draws `count` samples with seed `seed`: eccentricity uniform in [0, max_ecc], depth log-uniform in
// [0.5, 8] m; every `pinhole_every`-th on the pinhole camera, every `shadow_every`-th in the shadow.
inline std::vector<RenderedSample> MakeRenderedSet(ShadowWorld& world, const FoveatedCamera& fov, const PinholeCamera& pin,
                                                   int count, std::uint64_t seed, int pinhole_every, int shadow_every) {
  std::vector<RenderedSample> out;
  const double R = world.scene.ball.radius_m;
  for (int i = 0; (int)out.size() < count && i < 50 * count; ++i) {
    RandomStream rng(seed, StreamPurpose::kTest, {static_cast<std::uint64_t>(i)});
    RenderedSample s;
    s.index = i;
    s.pinhole = pinhole_every > 0 && (int)out.size() % pinhole_every == pinhole_every - 1;
    s.shadowed = !s.pinhole && shadow_every > 0 && (int)out.size() % shadow_every == shadow_every - 1;
    const CameraModel& camera = s.pinhole ? static_cast<const CameraModel&>(pin) : fov;
    const double max_ecc = s.pinhole ? 0.95 * std::atan(std::tan(pin.HalfFieldOfView()) * std::sqrt(2.0)) : DegToRad(50);
    s.ecc_rad = rng.Uniform(0.0, max_ecc);
    // Polar angle: anywhere, except that beyond the edge midpoints only the diagonals reach.
    double psi = rng.Uniform(0.0, 2 * kPi);
    const double edge = camera.HalfFieldOfView();
    if (s.ecc_rad > 0.95 * edge) psi = kPi / 4 + kPi / 2 * std::floor(rng.Uniform(0.0, 4.0)) + rng.Uniform(-0.15, 0.15);
    Eigen::Vector3d p_W;
    Eigen::Isometry3d X_WE;
    if (s.shadowed) {
      // The ball below the caster along the sun, a little off its axis (whole or part shadow).
      const Eigen::Vector3d sun = world.SunDirection();
      Eigen::Vector3d side = sun.cross(Eigen::Vector3d::UnitZ()).normalized();
      p_W = ShadowWorld::CasterCentre() - rng.Uniform(0.6, 1.4) * sun +
            rng.Uniform(-1.0, 1.0) * ShadowWorld::kCasterRadius * side;
      const Eigen::Vector3d to_ball = (p_W - world.EyePosition()).normalized();
      // Gaze: the ball's direction turned by the eccentricity about an axis at polar angle psi.
      Eigen::Vector3d t1, t2;
      t1 = Eigen::Vector3d::UnitZ().cross(to_ball).normalized();
      t2 = to_ball.cross(t1);
      const Eigen::Vector3d axis = std::cos(psi) * t1 + std::sin(psi) * t2;
      const Eigen::Vector3d gaze = Eigen::AngleAxisd(s.ecc_rad, axis) * to_ball;
      const Eigen::Vector2d ae = AzElFromDirection(gaze);
      X_WE = world.Eye(ae.x(), ae.y());
    } else {
      const double az = rng.Uniform(DegToRad(-45), DegToRad(45)), el = rng.Uniform(DegToRad(-35), DegToRad(25));
      X_WE = world.Eye(az, el);
      s.depth_m = std::exp(rng.Uniform(std::log(0.5), std::log(8.0)));
      const Eigen::Vector3d d_E(std::cos(s.ecc_rad), std::sin(s.ecc_rad) * std::cos(psi), std::sin(s.ecc_rad) * std::sin(psi));
      p_W = X_WE * (s.depth_m * d_E);
    }
    // In the room, above the ground, clear of the walls.
    if (p_W.z() < R + 0.02 || p_W.x() > 8 - R - 0.02 || std::abs(p_W.y()) > 4 - R - 0.02) continue;
    s.X_WE = X_WE;
    s.p_E = X_WE.inverse() * p_W;
    s.depth_m = s.p_E.norm();
    s.ecc_rad = AngleBetween(s.p_E, Eigen::Vector3d::UnitX());
    if (!camera.RayToPixel(s.p_E)) continue;
    s.frame = world.Render(camera, world.Still(X_WE, p_W), 1000 + i);
    int inside = 0;
    // Wholly visible (nothing in front, not cut by the border): the claims are about a clear view.
    if (VisibleFraction(camera, s.frame, s.p_E, R, &inside) < 1.0 || inside == 0) continue;
    bool at_border = false;
    Eigen::Vector3d t1, t2;
    t1 = s.p_E.unitOrthogonal();
    t2 = s.p_E.normalized().cross(t1);
    const double rho = std::asin(R / s.depth_m);
    for (int k = 0; k < 16 && !at_border; ++k) {
      const double a = 2 * kPi * k / 16, r = rho * 1.3 + 2 * camera.PixelAngularSize(*camera.RayToPixel(s.p_E));
      const Eigen::Vector3d d = std::cos(r) * s.p_E.normalized() + std::sin(r) * (std::cos(a) * t1 + std::sin(a) * t2);
      at_border = !camera.RayToPixel(d);
    }
    if (at_border) continue;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace eyecatch::testing
