#pragma once
// The true flight of the ball: released at t = 0 from the launch position with the launch velocity,
// under gravity and optional quadratic drag (core/ballistics.h); before t = 0 (an exposure that opens
// before the release) the same flight run backwards, with drag as without. Only the renderer (to draw it) and the
// scoring (to label and judge) read it.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/ballistics.h"
#include "scenes/scene.h"

namespace eyecatch::scenes {

class BallFlight {
 public:
  // `ball.launch.velocity` must be resolved (the loader does it).
  BallFlight(const BallOptions& ball, double duration_s);

  static BallisticParams Model(const BallOptions& ball);

  Eigen::Vector3d PositionAt(double t_s) const;
  Eigen::Vector3d VelocityAt(double t_s) const;
  // Time of the highest point (vertical velocity zero), or 0 when the ball never rises.
  double ApexTime() const;
  const BallisticParams& model() const { return model_; }

 private:
  void Backwards(double t_s, Eigen::Vector3d* p, Eigen::Vector3d* v) const;

  BallisticParams model_;
  Eigen::Vector3d p0_, v0_;
  // With drag: states every kTableStep seconds, interpolated by cubic Hermite.
  static constexpr double kTableStep = 0.001;
  std::vector<Eigen::Vector3d> table_p_, table_v_;
};

// The release velocity that carries the ball from p0 to `target` in `flight_time_s`, or nullopt when
// the solve fails (drag so strong that no velocity within 50 m/s does it).
std::optional<Eigen::Vector3d> SolveLaunchVelocity(const Eigen::Vector3d& p0, const Eigen::Vector3d& target,
                                                   double flight_time_s, const BallisticParams& model);

}  // namespace eyecatch::scenes
