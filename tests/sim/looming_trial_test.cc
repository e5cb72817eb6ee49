// Depth from looming in the closed loop (perception.looming): the README's fast throws (0.6-0.9 s of
// flight), the same 30 without and with the ball's rate of expansion: with it the person catches more,
// the rates are inside their sigmas and the estimate stays as honest.

#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/median.h"
#include "scenes/scene_loader.h"
#include "scenes/trial_variation.h"
#include "sim/trial_runner.h"
#include "tests/sanitizer.h"

namespace eyecatch::sim {
namespace {


TEST(Looming, TheFastThrowsAreCaughtMoreOftenWithTheBallsExpansion) {
  EYECATCH_SKIP_UNDER_ASAN("60 trials; the release suite runs them");
  constexpr int kThrows = 30;
  int caught[2] = {0, 0};
  std::vector<double> nees[2], z_rms, inside;
  for (int k = 0; k < 2; ++k) {
    const scenes::Scene base = scenes::DefaultScene(std::vector<scenes::Override>{
        scenes::ParseOverride(k == 0 ? "perception.looming=false" : "perception.looming=true"),
        scenes::ParseOverride("vary.flight_time_s=[0.6,0.9]"), scenes::ParseOverride("vary.target_offset_m=[0.15,0.2,0.15]"),
        scenes::ParseOverride("vary.launch_offset_m=[0.3,0.5,0.1]")});
    for (int i = 0; i < kThrows; ++i) {
      const TrialResult r = RunTrial(scenes::VaryScene(base, static_cast<std::uint64_t>(i)), RunOptions{});
      caught[k] += r.caught;
      nees[k].push_back(r.nees_mean);
      if (k == 1) {
        z_rms.push_back(r.looming_error_sigmas_rms);
        inside.push_back(r.looming_inside_3sigma);
        EXPECT_GT(r.looming_measurements, 0) << i;
      }
    }
  }
  double inside_mean = 0.0;
  for (double s : inside) inside_mean += s / inside.size();
  std::printf("fast throws: without looming %d/%d caught (NEES median %.2f), with %d/%d (%.2f); rates' error in "
              "sigmas %.2f RMS (median of trials), %.1f%% inside 3 sigma\n",
              caught[0], kThrows, Median(nees[0]), caught[1], kThrows, Median(nees[1]), Median(z_rms), 100 * inside_mean);
  EXPECT_GE(caught[1], caught[0] + 1);
  EXPECT_GE(inside_mean, 0.97);
  EXPECT_GT(Median(z_rms), 0.7);
  EXPECT_LT(Median(z_rms), 1.3);
  EXPECT_LT(Median(nees[1]), 1.25 * Median(nees[0]));
  // The README's table (26 and 29 of 30), within a throw for another ISA's renders (README, Determinism).
  EXPECT_NEAR(caught[0], 26, 1);
  EXPECT_NEAR(caught[1], 29, 1);
}

}  // namespace
}  // namespace eyecatch::sim
