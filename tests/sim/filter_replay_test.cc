// Issue 17's estimator question on the loop's own data: the measurements a trial handed its estimator,
// replayed through the UKF, EKF and KF (the same data for the three), scored against the true ball at
// each measurement's time. With the image-limited observer the spherical filters and the converted-
// measurement KF differed (the issue: 50 vs 43 mm); on today's loop data they do not, for either
// observer. Measured when written (6 natural throws each, RMSE at the measurements' times): the person
// UKF 109.9, EKF 110.0, KF 109.4 mm; the image-limited observer 22.8 mm for all three. The gap
// came from the loop of its time, each filter steering its own frames; replayed on one stream, the
// spherical filters and the converted KF agree to within 1%, so the person's noise does not make the
// choice matter.

#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "estimator/ball_tracker.h"
#include "scenes/ball_flight.h"
#include "scenes/scene_loader.h"
#include "scenes/trial_variation.h"
#include "sim/stage_options.h"
#include "sim/trial_runner.h"
#include "tests/sanitizer.h"

namespace eyecatch::sim {
namespace {

struct Replay {
  double sq = 0.0;
  int n = 0;
  double rmse() const { return n ? std::sqrt(sq / n) : NAN; }
};

// The filter's position error at each measurement of the flight, updated in delivery order.
Replay ReplayThrough(const scenes::Scene& scene, const TrialResult& r, const std::string& filter) {
  estimator::TrackerOptions o = TrackerOptionsFor(scene);
  o.filter = Parse<FilterKind>(filter).value();
  estimator::BallTracker tracker(o);
  const scenes::BallFlight flight(scene.ball, scene.duration_s + 1.0);
  const double end = std::isfinite(r.contact_time_s) ? r.contact_time_s : r.sim_time_s;
  Replay out;
  for (const BallMeasurement& m : r.delivered) {
    if (m.t_s >= end) break;
    tracker.PredictTo(m.t_s);
    tracker.Update(m);
    if (!tracker.estimate()) continue;
    out.sq += (tracker.estimate()->p_W() - flight.PositionAt(m.t_s)).squaredNorm();
    ++out.n;
  }
  return out;
}

std::vector<std::string> kNatural = {"ball.launch.position=[5.25,0.2,1.4]"};

void Compare(const std::vector<std::string>& observer, double* ukf, double* ekf, double* kf) {
  std::vector<scenes::Override> overrides;
  for (const auto& s : kNatural) overrides.push_back(scenes::ParseOverride(s));
  for (const auto& s : observer) overrides.push_back(scenes::ParseOverride(s));
  overrides.push_back({"vary", "{launch_offset_m: [1.75, 0.6, 0.15], target_offset_m: [0.1, 0.15, 0.15], flight_time_s: [0.8, 1.5]}"});
  const scenes::Scene base = scenes::DefaultScene(overrides);
  Replay u, e, k;
  for (int i = 0; i < 6; ++i) {
    const scenes::Scene trial = scenes::VaryScene(base, i);
    const TrialResult r = RunTrial(trial, RunOptions{});
    for (auto [replay, name] : {std::pair{&u, "ukf"}, {&e, "ekf"}, {&k, "kf"}}) {
      const Replay one = ReplayThrough(trial, r, name);
      replay->sq += one.sq, replay->n += one.n;
    }
  }
  *ukf = u.rmse(), *ekf = e.rmse(), *kf = k.rmse();
}

TEST(FilterReplay, ThePersonsNoiseMakesTheFiltersAlike) {
  EYECATCH_SKIP_UNDER_ASAN("twelve trials of numbers under the sanitizers; the release suite runs them");
  double ukf, ekf, kf;
  Compare({}, &ukf, &ekf, &kf);
  std::printf("person: UKF %.1f mm, EKF %.1f mm, KF %.1f mm\n", 1e3 * ukf, 1e3 * ekf, 1e3 * kf);
  double mu, me, mk;
  Compare({"perception.noise_model=image", "perception.latency_s=0"}, &mu, &me, &mk);
  std::printf("image-limited: UKF %.1f mm, EKF %.1f mm, KF %.1f mm\n", 1e3 * mu, 1e3 * me, 1e3 * mk);
  for (const auto& [a, b, c] : {std::tuple{ukf, ekf, kf}, std::tuple{mu, me, mk}}) {
    EXPECT_NEAR(b / a, 1.0, 0.03);
    EXPECT_NEAR(c / a, 1.0, 0.03);
  }
  EXPECT_GT(ukf, 2.0 * mu);  // the person's eyes are the worse
}

}  // namespace
}  // namespace eyecatch::sim
