// A ball whose size the person knows only to a range (vary.ball_radius_m), in the closed loop: the
// README's 20 varied throws of radii in [0.028, 0.042] m, tracked with the nominal size alone
// (estimator.size_hypotheses: 1, the radius's spread added to every range as if new) and with the
// size hypotheses (estimator/size_hypotheses.h). With the hypotheses the person catches far more,
// its estimate is honest, and it ends knowing the ball's size from its flight.

#include <cmath>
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


TEST(UnknownSize, TheFlightTellsThePersonTheBallsSize) {
  EYECATCH_SKIP_UNDER_ASAN("40 trials; the release suite runs them");
  constexpr int kThrows = 20;
  int caught[2] = {0, 0}, radius_close = 0;
  std::vector<double> nees[2];
  for (int k = 0; k < 2; ++k) {
    const scenes::Scene base = scenes::DefaultScene(std::vector<scenes::Override>{
        scenes::ParseOverride("vary.ball_radius_m=[0.028,0.042]"),
        scenes::ParseOverride(k == 0 ? "estimator.size_hypotheses=1" : "estimator.size_hypotheses=7")});
    for (int i = 0; i < kThrows; ++i) {
      const TrialResult r = RunTrial(scenes::VaryScene(base, static_cast<std::uint64_t>(i)), RunOptions{});
      caught[k] += r.caught;
      nees[k].push_back(r.nees_mean);
      if (k == 1) radius_close += std::abs(r.radius_estimate_m / r.throw_.ball_radius_m - 1.0) < 0.075;
    }
  }
  std::printf("unknown size: nominal only %d/%d caught (NEES median %.1f), hypotheses %d/%d (%.1f), radius within 7.5%%: %d\n",
              caught[0], kThrows, Median(nees[0]), caught[1], kThrows, Median(nees[1]), radius_close);
  EXPECT_GE(caught[1], caught[0] + 6);  // paired: +11 -2
  // The nominal size alone is confidently wrong (a 6-D belief's NEES is 6 when consistent); the
  // hypotheses are not.
  EXPECT_GT(Median(nees[0]), 6.0);
  EXPECT_LT(Median(nees[1]), 6.0);
  EXPECT_GE(radius_close, kThrows - 1);
  // The README's table (8 and 17 of 20, NEES 7.7 and 2.7), within a throw and 15% for another ISA's
  // renders (README, Determinism).
  EXPECT_NEAR(caught[0], 8, 1);
  EXPECT_NEAR(caught[1], 17, 1);
  EXPECT_NEAR(Median(nees[0]), 7.7, 0.15 * 7.7);
  EXPECT_NEAR(Median(nees[1]), 2.7, 0.15 * 2.7);
}

}  // namespace
}  // namespace eyecatch::sim
