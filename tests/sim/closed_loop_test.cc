// Closed-loop trials on the real renderer, detector, filter and controllers. Each trial runs once and
// several tests read it.

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/median.h"
#include "motor/submovement_decomposition.h"
#include "scenes/scene_loader.h"
#include "sim/closed_loop.h"
#include "sim/trial_runner.h"
#include "sim/trial_writer.h"
#include "tests/sanitizer.h"

namespace eyecatch::sim {
namespace {

// The mechanisms in isolation: the image-limited observer, with no visual delay and no suppression
// margins (frames taken during a saccade itself are still not used; the person's defaults are tested
// below and in human_comparison_test.cc).
const std::vector<std::string> kMachineObserver = {"perception.noise_model=image", "perception.latency_s=0",
                                                   "perception.suppression_before_s=0",
                                                   "perception.suppression_after_s=0"};

const TrialResult& Trial(const std::vector<std::string>& sets) {
  static std::map<std::vector<std::string>, TrialResult> cache;
  auto it = cache.find(sets);
  if (it == cache.end()) {
    std::vector<scenes::Override> overrides;
    for (const auto& s : kMachineObserver) overrides.push_back(scenes::ParseOverride(s));
    for (const auto& s : sets) overrides.push_back(scenes::ParseOverride(s));
    it = cache.emplace(sets, RunTrial(scenes::DefaultScene(overrides), RunOptions{})).first;
  }
  return it->second;
}

const TrialResult& Default() { return Trial({}); }

// The first tick at or after t.
const TickRecord& AtOrAfter(const TrialResult& r, double t) {
  for (const auto& rec : r.timeline) {
    if (rec.t_s >= t - 1e-9) return rec;
  }
  return r.timeline.back();
}

TEST(ClosedLoop, DefaultTrialCatchesTheBall) {
  const TrialResult& r = Default();
  EXPECT_TRUE(r.caught) << OutcomeReasonText(r) << " closest " << r.closest_palm_ball_m;
  EXPECT_EQ(ToString(r.outcome), "caught");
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
    // The frame seen as the saccade was programmed (the eye moves only after it); the tick before can
    // be the pre-launch fixation, where the ball sits on the fovea.
    const TickRecord& before = AtOrAfter(r, s.onset_s);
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
    if (a.phase != GazePhase::kPursuit || b.phase != GazePhase::kPursuit || (r.caught && b.t_s > r.catch_time_s)) continue;
    const double speed = std::hypot((b.gaze_az_deg - a.gaze_az_deg) * std::cos(b.gaze_el_deg * M_PI / 180),
                                    b.gaze_el_deg - a.gaze_el_deg) / (b.t_s - a.t_s);
    EXPECT_LT(speed, 80.0 * 1.05) << b.t_s;  // head rotation is compensated: this is gaze in the world
  }
}

TEST(ClosedLoop, WithoutEyeMovementsTheBallLeavesTheFoveaAndIsEstimatedWorse) {
  EYECATCH_SKIP_UNDER_ASAN("two more trials of the loop the default trial runs there");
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

// The report's coordination claims, in the default trial: the hand's reactive submovements are the
// saccades' motor programs, and the decision comes around the apex (its Fig. 4).
TEST(ClosedLoop, ReactiveHandSubmovementsStartWithSaccadesAndTheDecisionFallsNearTheApex) {
  const TrialResult& r = Default();
  ASSERT_TRUE(std::isfinite(r.decision_time_s));
  ASSERT_TRUE(std::isfinite(r.apex_time_s));
  EXPECT_LE(std::abs(r.decision_time_s - r.apex_time_s), 0.150) << "decision " << r.decision_time_s << " apex " << r.apex_time_s;
  // Every saccade before the decision starts with a hand submovement (the shared motor program); the
  // programs without a saccade re-plan the hand too.
  int with_saccade = 0;
  for (const auto& sac : r.saccades) {
    if (sac.onset_s >= r.decision_time_s) continue;
    double nearest = INFINITY;
    for (const auto& h : r.hand_submovements) nearest = std::min(nearest, std::abs(h.onset_s - sac.onset_s));
    EXPECT_LE(nearest, 0.030) << "saccade at " << sac.onset_s;
    ++with_saccade;
  }
  EXPECT_GE(with_saccade, 1);
  EXPECT_GE(std::count_if(r.hand_submovements.begin(), r.hand_submovements.end(),
                          [&](const Interval& h) { return h.onset_s < r.decision_time_s; }), 2);
  // Every submovement is recorded with its onset and end, and the final ones arrive with the ball.
  for (const auto* list : {&r.saccades, &r.head_submovements, &r.hand_submovements}) {
    for (const auto& i : *list) EXPECT_LT(i.onset_s, i.end_s);
  }
  EXPECT_FALSE(r.head_submovements.empty());
  ASSERT_TRUE(r.caught);
  const auto last = std::find_if(r.hand_submovements.rbegin(), r.hand_submovements.rend(), [](const Interval& i) { return i.final; });
  ASSERT_NE(last, r.hand_submovements.rend());
  EXPECT_NEAR(last->end_s, r.catch_time_s, 0.1);
}

// The same claim as the paper makes it, from the recorded movement alone: minimum-jerk submovements
// fitted (Ceres) to the palm's trajectory over the reactive phase begin with the motor programs, and
// every saccade there with one of them.
TEST(ClosedLoop, DecomposedReactivePalmSubmovementsBeginWithSaccades) {
  EYECATCH_SKIP_UNDER_ASAN("another trial and its decomposition (motor_test fits one there)");
  const TrialResult& r = Default();
  ASSERT_TRUE(std::isfinite(r.decision_time_s));
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  for (const auto& rec : r.timeline) {
    if (rec.t_s > r.decision_time_s + 1e-9) break;
    t.push_back(rec.t_s);
    p.push_back(rec.hand_W);
  }
  Eigen::MatrixXd x(static_cast<Eigen::Index>(p.size()), 3);
  for (std::size_t k = 0; k < p.size(); ++k) x.row(k) = p[k].transpose();
  motor::DecompositionOptions o;
  o.position = true;
  o.submovements = 0;
  for (const auto& h : r.hand_submovements) o.submovements += h.onset_s < r.decision_time_s - 1e-9 ? 1 : 0;
  ASSERT_GE(o.submovements, 2);
  const motor::Decomposition d = motor::DecomposeSubmovements(t, x, o);
  EXPECT_LT(d.rms_residual, 0.5e-3);  // the palm follows its plan to a fraction of a millimetre
  for (const auto& s : d.submovements) {
    double nearest = INFINITY;
    for (const auto& h : r.hand_submovements) nearest = std::min(nearest, std::abs(s.onset_s - h.onset_s));
    EXPECT_LE(nearest, 0.030) << "fitted submovement at " << s.onset_s;
  }
  for (const auto& sac : r.saccades) {
    if (sac.onset_s >= r.decision_time_s) continue;
    double nearest = INFINITY;
    for (const auto& s : d.submovements) nearest = std::min(nearest, std::abs(s.onset_s - sac.onset_s));
    EXPECT_LE(nearest, 0.030) << "saccade at " << sac.onset_s;
  }
}

TEST(ClosedLoop, DefaultCatchIsInThePalmFacingTheBallWithTheGraspClosing) {
  const TrialResult& r = Default();
  const scenes::MotorOptions m;
  ASSERT_EQ(ToString(r.outcome), "caught") << OutcomeReasonText(r);
  EXPECT_EQ(r.contact_time_s, r.catch_time_s);
  EXPECT_LT(r.contact_distance_m, m.capture_radius_m);
  EXPECT_LT(r.contact_attack_error_deg, m.palm_attack_tolerance_deg);
  EXPECT_GE(r.catch_time_s, r.grasp_closed_s - m.grasp_duration_s);
  EXPECT_LE(r.catch_time_s, r.grasp_closed_s + m.grasp_tolerance_s);
  // The timeline's grasp goes from open to shut.
  EXPECT_EQ(r.timeline.front().grasp, 0.0);
  EXPECT_EQ(r.timeline.back().grasp, 1.0);
}

TEST(ClosedLoop, ABallOutOfReachIsMissedAndSaysSo) {
  const TrialResult& r = Trial({"ball.launch.target=[0.3,1.8,1.15]", "eye.samples_per_pixel=1"});
  EXPECT_FALSE(r.caught);
  EXPECT_EQ(ToString(r.outcome), "missed");
  EXPECT_EQ(ToString(r.outcome_reason), "out_of_reach");
  EXPECT_TRUE(std::isnan(r.contact_time_s));
  EXPECT_GT(r.closest_palm_ball_m, 0.5);
}

std::uint64_t Fnv(const ImageRgb8& img) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 0; i < img.size(); ++i) h = (h ^ img.data()[i]) * 1099511628211ULL;
  return h;
}

TEST(ClosedLoop, SameOutputWithAnyThreadCount) {
  auto run = [](int threads, std::vector<std::uint64_t>* hashes) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
    // The person's defaults: the neural noise is drawn per frame, which must not depend on threads.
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

// The estimator's summary: statistics over the flight, and the offline reference (a ballistic fit to
// all the trial's measurements, which sees the future too) well below the causal filter's error.
TEST(ClosedLoop, EstimatorReportsItsStatisticsAndTheOfflineReference) {
  const TrialResult& r = Default();
  EXPECT_EQ(r.filter, FilterKind::kUkf);
  // Not overconfident: the mean NIS over the flight under the upper 95% bound of a mean of n chi-square(3)
  // draws, the mean NEES under twice the 6 of a consistent filter (and neither degenerate).
  EXPECT_GT(r.nis_mean, 0.5);
  EXPECT_LT(r.nis_mean, 3.0 + 1.96 * std::sqrt(6.0 / r.measurements));
  EXPECT_GT(r.nees_mean, 0.5);
  EXPECT_LT(r.nees_mean, 12.0);
  EXPECT_LE(r.rejected_measurements, r.measurements / 10);  // the gate rejects outliers, not the track
  EXPECT_GT(r.reference_measurements, r.measurements / 2);
  EXPECT_LT(r.reference_position_rmse_m, 0.5 * r.position_rmse_m);
  int gated = 0;
  for (const auto& rec : r.timeline) {
    if (rec.meas_reason == MeasReason::kNisGate) {
      ++gated;
      EXPECT_TRUE(std::isfinite(rec.nis)) << rec.t_s;  // a rejected measurement's NIS is logged
    }
    if (rec.meas) {
      EXPECT_NEAR(rec.meas_t_s, rec.t_s, 1e-9);  // no latency: measured and used at once
    }
  }
  const nlohmann::json estimator = nlohmann::json::parse(TrialJson(r)).at("estimator");
  EXPECT_EQ(estimator.at("filter"), "ukf");
  EXPECT_EQ(estimator.at("nis_mean").get<double>(), r.nis_mean);
  EXPECT_EQ(estimator.at("rejected_measurements").get<int>(), r.rejected_measurements);
  EXPECT_EQ(estimator.at("reference_position_rmse_m").get<double>(), r.reference_position_rmse_m);
  EXPECT_EQ(estimator.at("covariance_repairs").get<int>(), r.covariance_repairs);
}

// Visual latency: each measurement reaches the estimator at the first tick at least latency_s after
// its frame, stamped with the frame's time; nothing is estimated before the first one arrives.
TEST(ClosedLoop, VisualLatencyDeliversMeasurementsLateStampedWithTheirOwnTime) {
  EYECATCH_SKIP_UNDER_ASAN("another trial of the loop the person's default trial runs there");
  const double latency = 0.05;
  const TrialResult& r = Trial({"perception.latency_s=0.05"});
  int delivered = 0;
  double first_estimate = NAN;
  for (std::size_t i = 0; i < r.timeline.size(); ++i) {
    const TickRecord& rec = r.timeline[i];
    if (rec.has_estimate && std::isnan(first_estimate)) first_estimate = rec.t_s;
    if (!std::isfinite(rec.meas_t_s)) continue;
    ++delivered;
    EXPECT_GE(rec.t_s - rec.meas_t_s, latency - 1e-9) << rec.t_s;
    // ... and not a tick later than it had to be.
    if (i > 0) {
      EXPECT_LT(r.timeline[i - 1].t_s - rec.meas_t_s, latency - 1e-9) << rec.t_s;
    }
  }
  EXPECT_NEAR(first_estimate, latency, 1e-9);
  EXPECT_GT(delivered, static_cast<int>(r.timeline.size()) / 2);
  EXPECT_LT(r.position_rmse_m, 0.15);
}

// The person's defaults: every measurement is used a visual delay after its frame, none from a frame
// taken around a saccade, and the first saccade comes within a saccade's latency of the release.
TEST(ClosedLoop, ThePersonSeesLateAndNotAroundSaccades) {
  const scenes::Scene scene = scenes::DefaultScene();
  const TrialResult r = RunTrial(scene, RunOptions{});
  EXPECT_TRUE(r.caught) << OutcomeReasonText(r);
  const auto& p = scene.perception;
  ASSERT_GT(p.latency_s, 0.0);
  int used = 0, suppressed = 0;
  for (const auto& rec : r.timeline) {
    suppressed += rec.meas_reason == MeasReason::kSuppressed;
    if (!rec.meas) continue;
    ++used;
    EXPECT_GE(rec.t_s - rec.meas_t_s, p.latency_s - 1e-9) << rec.t_s;
    for (const auto& sac : r.saccades) {
      const bool near = rec.meas_t_s >= sac.onset_s - p.suppression_before_s && rec.meas_t_s <= sac.end_s + p.suppression_after_s;
      EXPECT_FALSE(near) << "frame at " << rec.meas_t_s << " used, saccade " << sac.onset_s << "-" << sac.end_s;
    }
  }
  EXPECT_GT(used, 10);
  EXPECT_GT(suppressed, 0);
  EXPECT_NEAR(r.observer.visual_delay_s, p.latency_s, 0.011);
  EXPECT_EQ(r.observer.saccade_frames_used, 0);
  EXPECT_GE(r.observer.first_saccade_s, 0.1);
  EXPECT_LE(r.observer.first_saccade_s, 0.3);
}

// The statistics match a frame to its measurement across an exposure (stamped at mid-exposure, half
// the shutter before the frame); a frame taken during a saccade is never used, even with no margins.
TEST(ClosedLoop, ObserverStatisticsCountWhatTheEstimatorUsed) {
  EYECATCH_SKIP_UNDER_ASAN("a trial with an exposure (BallDetector measures streaks there)");
  const TrialResult& r = Default();
  ASSERT_GT(r.observer.saccade_frames, 0);
  EXPECT_EQ(r.observer.saccade_frames_used, 0);
  EXPECT_NEAR(r.observer.visual_delay_s, 0.0, 1e-9);
  int suppressed = 0;
  for (const auto& rec : r.timeline) suppressed += rec.meas_reason == MeasReason::kSuppressed;
  EXPECT_EQ(suppressed, r.observer.saccade_frames);
  const TrialResult& exposed = Trial({"eye.exposure_s=0.01"});
  EXPECT_NEAR(exposed.observer.visual_delay_s, 0.005, 1e-9);
  EXPECT_LE(exposed.observer.saccade_frames_used, exposed.observer.saccade_frames);
}

// perception.retinal_motion with a 10 ms exposure: most measurements carry the ball's streak into the
// filter and the ball is caught. The streaks are inside their sigmas (PerceptionGrid.TheStreakIs...),
// yet the estimate does not gain from them: here the velocity RMSE over the flight is 1.11 times the
// positions-only one's (paired over 20 varied throws with the person's defaults about 1.02 times;
// README, Perception), not from the streak's sign (given the true one it stays). Held: no worse than
// 1.2 times, and the mean NEES within 1.2 times, until the cause is found.
TEST(ClosedLoop, RetinalMotionEntersTheFilterWithoutLosingTheBall) {
  EYECATCH_SKIP_UNDER_ASAN("two trials with an exposure (the swept-cap streak fit)");
  const TrialResult& positions = Trial({"eye.exposure_s=0.01"});
  const TrialResult& motion = Trial({"eye.exposure_s=0.01", "perception.retinal_motion=true"});
  std::printf("velocity RMSE %.3f against %.3f m/s, NEES %.2f against %.2f, %d of %d measurements with motion\n",
              motion.velocity_rmse_mps, positions.velocity_rmse_mps, motion.nees_mean, positions.nees_mean,
              motion.motion_measurements, motion.measurements);
  EXPECT_TRUE(motion.caught) << OutcomeReasonText(motion);
  EXPECT_EQ(positions.motion_measurements, 0);
  EXPECT_GT(motion.motion_measurements, motion.measurements / 2);
  EXPECT_LT(motion.velocity_rmse_mps, 1.2 * positions.velocity_rmse_mps);
  EXPECT_LT(motion.nees_mean, 1.2 * positions.nees_mean);
}

// perception.acuity_arcmin acts on the image-limited observer too: a coarser eye estimates worse.
TEST(ClosedLoop, AcuityActsOnTheImageObserverToo) {
  EYECATCH_SKIP_UNDER_ASAN("another trial of the loop the default trial runs there");
  const TrialResult& coarse = Trial({"perception.acuity_arcmin=30"});
  EXPECT_GT(coarse.position_rmse_m, 1.5 * Default().position_rmse_m);
}

}  // namespace
}  // namespace eyecatch::sim
