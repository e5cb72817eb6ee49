// The default trial in dim light (40 e- at white, 3 e- read noise): the pooled detector measures the
// ball while it is near the fovea, the first saccade fires within a saccade's latency of the first
// estimate though it stays uncertain (motor.saccade_max_wait_s), and the ball is caught, with the filter's mean
// NIS over the flight under twice the 3 of a consistent filter: no overconfident measurements (0.5 when
// written: the pooled covariances err on the safe side, which costs the estimate some accuracy).

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "scenes/scene_loader.h"
#include "sim/closed_loop.h"

namespace eyecatch {
namespace {

TEST(DimLightTrial, TheDefaultThrowIsCaughtAt40Electrons) {
  scenes::Scene scene = scenes::DefaultScene();
  scene.eye.light_level = 40.0;
  scene.eye.read_noise_e = 3.0;
  scene.output.eye_frames = scene.output.video = scene.output.plots = false;
  sim::ClosedLoop loop(scene);
  while (loop.Step()) {
  }
  const sim::TrialResult r = loop.Result();
  std::printf("%s at %.3f s, %zu saccades (first at %.3f s), %d measurements, position RMSE %.3f m, mean NIS %.2f\n",
              ToString(r.outcome).c_str(), r.catch_time_s, r.saccades.size(), r.saccades.empty() ? NAN : r.saccades[0].onset_s,
              r.measurements, r.position_rmse_m, r.nis_mean);
  EXPECT_TRUE(r.caught) << ToString(r.outcome) << ": " << OutcomeReasonText(r);
  ASSERT_FALSE(r.saccades.empty());
  // The first estimate comes with the first measurement, a visual delay after its frame.
  EXPECT_LE(r.saccades[0].onset_s, scene.perception.latency_s + scene.motor.saccade_max_wait_s + 0.02);
  EXPECT_GE(r.measurements, 30);
  EXPECT_LT(r.nis_mean, 6.0);
}

}  // namespace
}  // namespace eyecatch
