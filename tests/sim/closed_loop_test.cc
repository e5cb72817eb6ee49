// Closed-loop trials on the real renderer, detector, filter and controllers. Each trial runs once and
// several tests read it.

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "scenes/scene_loader.h"
#include "sim/closed_loop.h"
#include "sim/trial_runner.h"
#include "sim/trial_writer.h"

namespace eyecatch::sim {
namespace {

const TrialResult& Trial(const std::vector<std::string>& sets) {
  static std::map<std::vector<std::string>, TrialResult> cache;
  auto it = cache.find(sets);
  if (it == cache.end()) {
    std::vector<scenes::Override> overrides;
    for (const auto& s : sets) overrides.push_back(scenes::ParseOverride(s));
    it = cache.emplace(sets, RunTrial(scenes::DefaultScene(overrides), RunOptions{})).first;
  }
  return it->second;
}

const TrialResult& Default() { return Trial({}); }

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The last tick before t and the first tick at or after t.
const TickRecord& Before(const TrialResult& r, double t) {
  const TickRecord* last = &r.timeline.front();
  for (const auto& rec : r.timeline) {
    if (rec.t_s >= t) break;
    last = &rec;
  }
  return *last;
}
const TickRecord& AtOrAfter(const TrialResult& r, double t) {
  for (const auto& rec : r.timeline) {
    if (rec.t_s >= t - 1e-9) return rec;
  }
  return r.timeline.back();
}

TEST(ClosedLoop, DefaultTrialCatchesTheBall) {
  const TrialResult& r = Default();
  EXPECT_TRUE(r.caught) << r.outcome_reason << " closest " << r.closest_palm_ball_m;
  EXPECT_EQ(r.outcome, "caught");
  EXPECT_GT(r.catch_time_s, 1.0);
  EXPECT_LT(r.catch_time_s, 1.25);
  EXPECT_FALSE(r.saccades.empty());
  EXPECT_GT(r.measurements, r.frames / 2);
  EXPECT_LT(r.position_rmse_m, 0.05);
}

TEST(ClosedLoop, SaccadesBringTheBallToTheFovea) {
  const TrialResult& r = Default();
  std::vector<double> ratios, area_gain;
  for (const auto& s : r.saccades) {
    if (r.caught && s.end_s >= r.catch_time_s) continue;
    const TickRecord& before = Before(r, s.onset_s);
    const TickRecord& after = AtOrAfter(r, s.end_s);
    ratios.push_back(after.ball_ecc_deg / before.ball_ecc_deg);
    area_gain.push_back(after.blob_area_px - before.blob_area_px);
  }
  ASSERT_GE(ratios.size(), 2u);
  EXPECT_LE(Median(ratios), 1.0 / 3.0);
  EXPECT_GT(Median(area_gain), 0.0);
}

TEST(ClosedLoop, PursuitIsVelocityLimited) {
  const TrialResult& r = Default();
  for (std::size_t i = 1; i < r.timeline.size(); ++i) {
    const auto &a = r.timeline[i - 1], &b = r.timeline[i];
    if (a.phase != "pursuit" || b.phase != "pursuit" || (r.caught && b.t_s > r.catch_time_s)) continue;
    const double speed = std::hypot((b.gaze_az_deg - a.gaze_az_deg) * std::cos(b.gaze_el_deg * M_PI / 180),
                                    b.gaze_el_deg - a.gaze_el_deg) / (b.t_s - a.t_s);
    EXPECT_LT(speed, 80.0 * 1.05) << b.t_s;  // head rotation is compensated: this is gaze in the world
  }
}

TEST(ClosedLoop, WithoutEyeMovementsTheBallLeavesTheFoveaAndIsEstimatedWorse) {
  const TrialResult& still = Trial({"motor.saccades=false", "motor.pursuit=false"});
  const TrialResult& moving = Default();
  const double end = still.caught ? still.catch_time_s : still.sim_time_s;
  double first_far = NAN;
  for (const auto& rec : still.timeline) {
    if (rec.t_s >= end) break;
    EXPECT_NEAR(rec.gaze_az_deg, still.timeline.front().gaze_az_deg, 1e-6);
    EXPECT_NEAR(rec.gaze_el_deg, still.timeline.front().gaze_el_deg, 1e-6);
    if (std::isnan(first_far) && rec.ball_ecc_deg > 10.0) first_far = rec.t_s;
  }
  ASSERT_FALSE(std::isnan(first_far)) << "the ball never left the central 10 degrees";
  // Position error over the flight where the still eye sees the ball beyond 10 degrees.
  const double stop = std::min(end, moving.caught ? moving.catch_time_s : moving.sim_time_s);
  auto mean_error = [&](const TrialResult& r) {
    double sum = 0;
    int n = 0;
    for (const auto& rec : r.timeline) {
      if (rec.t_s >= first_far && rec.t_s < stop && rec.has_estimate) sum += rec.est_error_m, ++n;
    }
    return n ? sum / n : NAN;
  };
  EXPECT_GT(mean_error(still), mean_error(moving));
}

TEST(ClosedLoop, OccludedBallIsPredictedOnlyAndGrowsUncertain) {
  const TrialResult& occ = Trial({"perception.occlusions=[[0.3,0.6]]"});
  const TrialResult& free = Default();
  double last_sigma = 0.0;
  double sigma_occ = 0, sigma_free = 0;
  int n_occ = 0, n_free = 0;
  for (const auto& rec : occ.timeline) {
    if (rec.t_s < 0.3 || rec.t_s >= 0.6) continue;
    EXPECT_FALSE(rec.meas) << rec.t_s;
    EXPECT_FALSE(rec.ball_visible);
    EXPECT_GT(rec.est_sigma_m, last_sigma) << rec.t_s;
    last_sigma = rec.est_sigma_m;
    // Predicted only, the estimate stays consistent with its growing uncertainty.
    EXPECT_LT(rec.est_error_m, 3 * rec.est_sigma_m) << rec.t_s;
    if (rec.t_s >= 0.45) sigma_occ += rec.est_sigma_m, ++n_occ;
  }
  for (const auto& rec : free.timeline) {
    if (rec.t_s >= 0.45 && rec.t_s < 0.6) sigma_free += rec.est_sigma_m, ++n_free;
  }
  ASSERT_GT(n_occ, 3);
  // Estimated worse: more uncertain than with the ball in view. (Its error in one trial need not be
  // larger: with the exact ballistic model a lucky state at the onset predicts to ~1 mm, as in seed 1;
  // seeds 2-5 give 21-29 mm hidden against 2-6 mm in view.)
  EXPECT_GT(sigma_occ / n_occ, 3 * sigma_free / n_free);
  // After the window, measurements resume.
  EXPECT_TRUE(AtOrAfter(occ, 0.65).meas);
}

std::uint64_t Fnv(const ImageRgb8& img) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 0; i < img.size(); ++i) h = (h ^ img.data()[i]) * 1099511628211ULL;
  return h;
}

TEST(ClosedLoop, SameOutputWithAnyThreadCount) {
  auto run = [](int threads, std::vector<std::uint64_t>* hashes) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
    ClosedLoop loop(scenes::DefaultScene(std::vector<scenes::Override>{scenes::ParseOverride("duration_s=0.35")}));
    while (loop.Step()) hashes->push_back(Fnv(loop.eye_frame().rgb));
    hashes->push_back(Fnv(loop.eye_frame().rgb));
    TrialResult r = loop.Result();
    return TimelineCsv(r);
  };
  std::vector<std::uint64_t> h1, h2;
  const std::string csv1 = run(1, &h1), csv2 = run(2, &h2);
  EXPECT_EQ(csv1, csv2);
  EXPECT_EQ(h1, h2);
  EXPECT_GE(h1.size(), 15u);
}

}  // namespace
}  // namespace eyecatch::sim
