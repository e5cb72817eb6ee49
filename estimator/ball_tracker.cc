#include "estimator/ball_tracker.h"

#include "core/check.h"
#include "core/eye_coordinates.h"
#include "estimator/ball_models.h"
#include "estimator/unscented_kalman_filter.h"

namespace eyecatch::estimator {

bool TrackerOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (filter != "ukf") return fail("filter must be ukf");
  if (!(accel_noise_psd >= 0)) return fail("accel_noise_psd must be >= 0");
  if (!(initial_velocity_sigma_mps > 0)) return fail("initial_velocity_sigma_mps must be > 0");
  return true;
}

class BallTracker::Filter {
 public:
  UnscentedKalmanFilter<6, 3> ukf;
};

BallTracker::BallTracker(const TrackerOptions& options) : options_(options), filter_(std::make_unique<Filter>()) {
  std::string why;
  EYECATCH_CHECK(options.IsValid(&why), why);
}
BallTracker::~BallTracker() = default;
BallTracker::BallTracker(BallTracker&&) noexcept = default;
BallTracker& BallTracker::operator=(BallTracker&&) noexcept = default;

int BallTracker::covariance_repairs() const { return filter_->ukf.repairs(); }

void BallTracker::PredictTo(double t_s) {
  if (!estimate_ || t_s <= estimate_->t_s) return;
  const double dt = t_s - estimate_->t_s;
  filter_->ukf.Predict(BallisticProcessModel{options_.model}, dt, WhiteAccelerationNoise(options_.accel_noise_psd, dt));
  estimate_->t_s = t_s;
  estimate_->x = filter_->ukf.x();
  estimate_->P = filter_->ukf.P();
}

namespace {
// d p_E / d z for z = [azimuth, elevation, range].
Eigen::Matrix3d SphericalJacobian(const Eigen::Vector3d& z) {
  const double ca = std::cos(z[0]), sa = std::sin(z[0]), ce = std::cos(z[1]), se = std::sin(z[1]), r = z[2];
  Eigen::Matrix3d J;
  J.col(0) << -r * ce * sa, r * ce * ca, 0.0;
  J.col(1) << -r * se * ca, -r * se * sa, r * ce;
  J.col(2) << ce * ca, ce * sa, se;
  return J;
}
}  // namespace

UpdateReport BallTracker::Update(const BallMeasurement& m) {
  UpdateReport report;
  if (!estimate_) {
    // Initialise: position from this measurement, velocity from the wide prior.
    const Eigen::Vector3d p_W = m.X_WE * PointFromEyeSpherical<double>(m.z);
    const Eigen::Matrix3d J = m.X_WE.linear() * SphericalJacobian(m.z);
    BallEstimate e;
    e.t_s = m.t_s;
    e.x << p_W, Eigen::Vector3d::Zero();
    e.P.setZero();
    e.P.topLeftCorner<3, 3>() = J * m.R * J.transpose();
    e.P.bottomRightCorner<3, 3>().diagonal().setConstant(options_.initial_velocity_sigma_mps *
                                                         options_.initial_velocity_sigma_mps);
    filter_->ukf.Reset(e.x, e.P);
    estimate_ = e;
    report.initialised = report.applied = true;
    return report;
  }
  PredictTo(m.t_s);
  const EyeMeasurementModel h{m.X_WE.inverse()};
  if (const auto inn = filter_->ukf.Update(h, m.z, m.R)) {
    report.applied = true;
    report.nis = inn->nis;
    estimate_->x = filter_->ukf.x();
    estimate_->P = filter_->ukf.P();
  }
  return report;
}

}  // namespace eyecatch::estimator
