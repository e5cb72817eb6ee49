#include "scenes/trial_variation.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/random.h"
#include "core/rotation.h"
#include "core/units.h"
#include "scenes/ball_flight.h"

namespace eyecatch::scenes {

std::uint64_t TrialSeed(std::uint64_t base_seed, std::uint64_t trial_index) {
  // 53 bits, so the seed survives a round trip through JSON numbers and YAML.
  return HashKey(base_seed, {0x7472696175ULL, trial_index}) >> 11;
}

Scene VaryScene(const Scene& base, std::uint64_t trial) {
  Scene s = base;
  s.nominal_ball = base.known_ball();  // what the observer expects, whatever is drawn below
  const VaryOptions& v = base.vary;
  RandomStream rng(base.seed, StreamPurpose::kTrialVariation, {trial});
  // Every draw happens whether or not its range is empty, so adding one range does not reshuffle the
  // others.
  auto sym = [&](double half) { return (2.0 * rng.Uniform() - 1.0) * half; };
  auto in = [&](const std::vector<double>& range, double fallback) {
    const double u = rng.Uniform();
    return range.size() == 2 ? range[0] + u * (range[1] - range[0]) : fallback;
  };
  BallLaunch& launch = s.ball.launch;
  const BallisticParams model0 = BallFlight::Model(base.ball);
  // The base target: given, or where the base velocity carries the ball at the flight time.
  Eigen::Vector3d target;
  if (launch.target) {
    target = *launch.target;
  } else {
    Eigen::Vector3d p = launch.position, vel = *launch.velocity;
    PropagateBallistic(model0, launch.flight_time_s, p, vel);
    target = p;
  }
  Eigen::Vector3d d_launch, d_target;
  for (int k = 0; k < 3; ++k) d_launch[k] = sym(v.launch_offset_m[k]);
  for (int k = 0; k < 3; ++k) d_target[k] = sym(v.target_offset_m[k]);
  launch.position += d_launch;
  launch.position.z() = std::max(launch.position.z(), base.ball.radius_m);
  target += d_target;
  target.z() = std::max(target.z(), base.ball.radius_m);
  launch.flight_time_s = in(v.flight_time_s, launch.flight_time_s);
  s.ball.radius_m = in(v.ball_radius_m, s.ball.radius_m);
  for (int k = 0; k < 3; ++k) s.ball.color[k] = std::clamp(s.ball.color[k] + sym(v.ball_color_jitter), 0.0, 1.0);
  s.light.sun_intensity = in(v.sun_intensity, s.light.sun_intensity);
  s.light.ambient = in(v.ambient, s.light.ambient);
  s.light.sun_direction = RotZ(DegToRad(sym(v.sun_azimuth_deg))) * s.light.sun_direction;
  // The world's look, drawn after the older keys so that their draws stay what they were.
  for (int k = 0; k < 3; ++k) {
    s.world.ground_color[k] = std::clamp(s.world.ground_color[k] + sym(v.ground_color_jitter), 0.0, kMaxWorldColor);
  }
  for (int k = 0; k < 3; ++k) {
    s.world.wall_color[k] = std::clamp(s.world.wall_color[k] + sym(v.wall_color_jitter), 0.0, kMaxWorldColor);
  }
  s.world.texture_scale = in(v.texture_scale, s.world.texture_scale);

  launch.target = target;
  launch.velocity = SolveLaunchVelocity(launch.position, target, launch.flight_time_s, BallFlight::Model(s.ball));
  if (!launch.velocity) {
    throw InputError(base.source, "vary", "trial " + std::to_string(trial) + ": no ballistic flight reaches its target");
  }
  s.seed = TrialSeed(base.seed, trial);
  s.name = base.name + "#" + std::to_string(trial);
  return s;
}

}  // namespace eyecatch::scenes
