#include "scenes/ball_flight.h"

#include <cmath>

#include <Eigen/LU>

namespace eyecatch::scenes {

BallisticParams BallFlight::Model(const BallOptions& ball) {
  BallisticParams p;
  p.drag_k = BallisticParams::DragK(ball.drag_coefficient, ball.radius_m, ball.mass_kg);
  return p;
}

BallFlight::BallFlight(const BallOptions& ball, double duration_s)
    : model_(Model(ball)), p0_(ball.launch.position), v0_(ball.launch.velocity.value_or(Eigen::Vector3d::Zero())) {
  if (model_.drag_k == 0.0) return;
  const int n = static_cast<int>(std::ceil(duration_s / kTableStep)) + 2;
  table_p_.reserve(n);
  table_v_.reserve(n);
  Eigen::Vector3d p = p0_, v = v0_;
  for (int i = 0; i < n; ++i) {
    table_p_.push_back(p);
    table_v_.push_back(v);
    PropagateBallistic(model_, kTableStep, p, v);
  }
}

namespace {
// Cubic Hermite on [0, h] with end values and derivatives; returns value and derivative at s*h.
void Hermite(const Eigen::Vector3d& p0, const Eigen::Vector3d& m0, const Eigen::Vector3d& p1,
             const Eigen::Vector3d& m1, double h, double s, Eigen::Vector3d* p, Eigen::Vector3d* dp) {
  const double s2 = s * s, s3 = s2 * s;
  if (p) *p = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * h * m1;
  if (dp) {
    *dp = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * h * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * h * m1) / h;
  }
}
}  // namespace

// Before the release (a frame whose exposure opens before t = 0) the model run backwards from the
// release, as the vacuum flight's closed form is: with drag too, the ball of the first frames is where the
// observer's internal model of the flight puts it.
void BallFlight::Backwards(double t, Eigen::Vector3d* p, Eigen::Vector3d* v) const {
  *p = p0_, *v = v0_;
  PropagateBallistic(model_, t, *p, *v);
}

Eigen::Vector3d BallFlight::PositionAt(double t) const {
  if (table_p_.empty()) return p0_ + v0_ * t + 0.5 * model_.g_W * t * t;
  if (t < 0.0) {
    Eigen::Vector3d p, v;
    Backwards(t, &p, &v);
    return p;
  }
  const double x = std::clamp(t / kTableStep, 0.0, static_cast<double>(table_p_.size() - 2));
  const int i = static_cast<int>(x);
  Eigen::Vector3d p;
  Hermite(table_p_[i], table_v_[i], table_p_[i + 1], table_v_[i + 1], kTableStep, x - i, &p, nullptr);
  return p;
}

Eigen::Vector3d BallFlight::VelocityAt(double t) const {
  if (table_p_.empty()) return v0_ + model_.g_W * t;
  if (t < 0.0) {
    Eigen::Vector3d p, v;
    Backwards(t, &p, &v);
    return v;
  }
  const double x = std::clamp(t / kTableStep, 0.0, static_cast<double>(table_p_.size() - 2));
  const int i = static_cast<int>(x);
  Eigen::Vector3d v;
  Hermite(table_p_[i], table_v_[i], table_p_[i + 1], table_v_[i + 1], kTableStep, x - i, nullptr, &v);
  return v;
}

double BallFlight::ApexTime() const {
  if (table_p_.empty()) return std::max(0.0, -v0_.z() / model_.g_W.z());
  for (std::size_t i = 1; i < table_v_.size(); ++i) {
    if (table_v_[i].z() <= 0.0 && table_v_[i - 1].z() > 0.0) {
      const double a = table_v_[i - 1].z(), b = table_v_[i].z();
      return (static_cast<double>(i - 1) + a / (a - b)) * kTableStep;
    }
  }
  return 0.0;
}

std::optional<Eigen::Vector3d> SolveLaunchVelocity(const Eigen::Vector3d& p0, const Eigen::Vector3d& target,
                                                   double T, const BallisticParams& model) {
  const Eigen::Vector3d drag_free = (target - p0 - 0.5 * model.g_W * T * T) / T;
  if (model.drag_k == 0.0) return drag_free;
  auto miss = [&](const Eigen::Vector3d& v0) {
    Eigen::Vector3d p = p0, v = v0;
    PropagateBallistic(model, T, p, v);
    return Eigen::Vector3d(p - target);
  };
  Eigen::Vector3d v = drag_free;
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector3d r = miss(v);
    if (r.norm() < 1e-9) return v.norm() <= 50.0 ? std::optional(v) : std::nullopt;
    Eigen::Matrix3d J;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d dv = Eigen::Vector3d::Zero();
      dv[j] = 1e-6;
      J.col(j) = (miss(v + dv) - r) / 1e-6;
    }
    v -= J.partialPivLu().solve(r);
    if (!v.allFinite() || v.norm() > 200.0) return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace eyecatch::scenes
