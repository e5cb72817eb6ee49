#include "estimator/internal/ball_filter.h"

#include "core/check.h"
#include "estimator/ball_models.h"
#include "estimator/extended_kalman_filter.h"
#include "estimator/kalman_filter.h"

namespace eyecatch::estimator::internal {
namespace {

// The UKF and EKF share their models and differ only in the filter type.
template <typename Filter>
class ModelFilter final : public BallFilter {
 public:
  ModelFilter(Filter filter, const BallisticParams& model, double q) : filter_(std::move(filter)), f_{model}, q_(q) {}

  BallEstimate Predict(const BallEstimate& belief, double t_s) override {
    if (!(t_s > belief.t_s)) return belief;
    const double dt = t_s - belief.t_s;
    filter_.Reset(belief.x, belief.P);
    filter_.Predict(f_, dt, WhiteAccelerationNoise(q_, dt));
    BallEstimate out;
    out.t_s = t_s;
    out.x = filter_.x();
    out.P = filter_.P();
    return out;
  }

  std::optional<Innovation<3>> Update(BallEstimate& belief, const BallMeasurement& m, double max_nis) override {
    filter_.Reset(belief.x, belief.P);
    auto inn = filter_.Update(EyeMeasurementModel{m.X_WE.inverse()}, m.z, m.R, max_nis);
    belief.x = filter_.x();
    belief.P = filter_.P();  // a repaired P is kept even when the update was gated
    return inn;
  }

  int repairs() const override {
    if constexpr (requires { filter_.repairs(); }) {
      return filter_.repairs();
    } else {
      return 0;
    }
  }

 private:
  Filter filter_;
  const BallisticProcessModel f_;
  const double q_;
};

class ConvertedKf final : public BallFilter {
 public:
  ConvertedKf(const BallisticParams& model, double q) : g_W_(model.g_W), q_(q) {}

  BallEstimate Predict(const BallEstimate& belief, double t_s) override {
    if (!(t_s > belief.t_s)) return belief;
    const double dt = t_s - belief.t_s;
    const LinearTransition tr = GravityTransition(g_W_, dt);
    kf_.Reset(belief.x, belief.P);
    kf_.Predict(tr.F, tr.u, WhiteAccelerationNoise(q_, dt));
    BallEstimate out;
    out.t_s = t_s;
    out.x = kf_.x();
    out.P = kf_.P();
    return out;
  }

  std::optional<Innovation<3>> Update(BallEstimate& belief, const BallMeasurement& m, double max_nis) override {
    const ConvertedMeasurement c = ConvertToWorld(m);
    Matrix36d H = Matrix36d::Zero();
    H.leftCols<3>().setIdentity();
    kf_.Reset(belief.x, belief.P);
    auto inn = kf_.Update(H, c.p_W, c.R_W, max_nis);
    belief.x = kf_.x();
    belief.P = kf_.P();
    return inn;
  }

 private:
  KalmanFilter<6, 3> kf_;
  const Eigen::Vector3d g_W_;
  const double q_;
};

}  // namespace

std::unique_ptr<BallFilter> MakeBallFilter(FilterKind kind, const UkfOptions& ukf, const BallisticParams& model,
                                           double accel_noise_psd) {
  switch (kind) {
    case FilterKind::kUkf:
      return std::make_unique<ModelFilter<UnscentedKalmanFilter<6, 3>>>(UnscentedKalmanFilter<6, 3>(ukf), model,
                                                                       accel_noise_psd);
    case FilterKind::kEkf:
      return std::make_unique<ModelFilter<ExtendedKalmanFilter<6, 3>>>(
          ExtendedKalmanFilter<6, 3>(ukf.update_iterations), model, accel_noise_psd);
    case FilterKind::kKf:
      return std::make_unique<ConvertedKf>(model, accel_noise_psd);
  }
  EYECATCH_CHECK(false, "unknown filter kind");
  return nullptr;
}

}  // namespace eyecatch::estimator::internal
