// The perception test set (sim/perception_grid.h) on a reduced grid: what holds in every cell of it
// today, asserted; the full grid and its table come from `eyecatch perception-grid` (README).

#include "sim/perception_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "scenes/scene_loader.h"
#include "tests/sanitizer.h"

namespace eyecatch::sim {
namespace {

int Sum(const std::vector<GridCell>& cells, int GridCell::*field) {
  int n = 0;
  for (const auto& c : cells) n += c.*field;
  return n;
}

TEST(PerceptionGrid, TheSameSeedGivesTheSameTableWithAnyThreadCount) {
  PerceptionGridOptions o;
  o.light_levels = {40.0};
  o.exposures = {{0.01, EyeMotion::kPursuit}};
  o.cameras = {CameraKind::kFoveated};
  o.frames_per_cell = 4;
  const std::string many = GridCsv(RunPerceptionGrid(scenes::DefaultScene(), o));
  std::string one;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = GridCsv(RunPerceptionGrid(scenes::DefaultScene(), o));
  }
  EXPECT_EQ(many, one);
  o.seed = 2;
  EXPECT_NE(GridCsv(RunPerceptionGrid(scenes::DefaultScene(), o)), many);
}

TEST(PerceptionGrid, BrightFramesAreMeasuredHonestlyOnEveryCameraAndBall) {
  // Bright light, still and 5 ms pursuit, the three cameras and both balls: 12 cells of 10 frames.
  PerceptionGridOptions o;
  o.light_levels = {0.0};
  o.exposures = {{0.0, EyeMotion::kStill}, {0.005, EyeMotion::kPursuit}};
  o.frames_per_cell = 10;
  o.seed = 31;
  const std::vector<GridCell> cells = RunPerceptionGrid(scenes::DefaultScene(), o);
  ASSERT_EQ(cells.size(), 12u);
  std::fputs(GridMarkdown(cells).c_str(), stdout);
  const int frames = Sum(cells, &GridCell::frames), measured = Sum(cells, &GridCell::measured);
  EXPECT_EQ(frames, 120);
  EXPECT_GE(measured, 0.85 * frames);
  EXPECT_GE(Sum(cells, &GridCell::direction_inside), 0.97 * measured);
  EXPECT_GE(Sum(cells, &GridCell::range_inside), 0.97 * measured);
  // The 5 ms frames' streaks (the swept cap's, perception/swept_cap_fit.h) against the true retinal
  // path: most such frames have one, and it holds the truth within 3 sigma in 95% or more (53 of 55
  // on this seed; the measured frames' 97% over every exposure: TheStreakIsAVelocityMeasurement...).
  const int streaks = Sum(cells, &GridCell::streaks), inside = Sum(cells, &GridCell::streak_inside);
  std::printf("streaks %d, inside 3 sigma %d\n", streaks, inside);
  EXPECT_GE(streaks, 0.8 * 60);
  EXPECT_GE(inside, 0.95 * streaks);
  for (const GridCell& c : cells) {
    // Sub-pixel: the median direction error of a still frame below a local pixel.
    if (c.exposure.exposure_s == 0.0 && c.measured > 0) {
      EXPECT_LT(c.median_direction_px, 1.0) << ToString(c.camera);
    }
    for (const auto& [reason, n] : c.reasons) {
      EXPECT_TRUE(reason.empty() || reason == "too_small" || reason == "no_blob" || reason == "smeared" ||
                  reason == "occluded" || reason == "at_border")
          << reason;
    }
  }
}

TEST(PerceptionGrid, TheSmearTierHoldsMoreLongStreaksWithinTheirSigmas) {
  EYECATCH_SKIP_UNDER_ASAN("two grids of long exposures; the release suite runs it");
  // Bright 10 and 20 ms exposures, pursuit and saccades, the three cameras and both balls, the same
  // frames rendered with the renderer's 4 time samples near the ball and with the smear tier's 16
  // (eye.smear_samples_per_pixel): speckle breaks a long streak into fragments the fit measures short.
  PerceptionGridOptions o;
  o.light_levels = {0.0};
  o.exposures = {{0.01, EyeMotion::kPursuit}, {0.02, EyeMotion::kPursuit}, {0.01, EyeMotion::kSaccade},
                 {0.02, EyeMotion::kSaccade}};
  o.frames_per_cell = 8;
  o.seed = 5;
  scenes::Scene scene = scenes::DefaultScene();
  scene.eye.smear_samples_per_pixel = 0;
  const std::vector<GridCell> off = RunPerceptionGrid(scene, o);
  scene.eye.smear_samples_per_pixel = 16;
  const std::vector<GridCell> tier = RunPerceptionGrid(scene, o);
  const int n_off = Sum(off, &GridCell::streaks), in_off = Sum(off, &GridCell::streak_inside);
  const int n_tier = Sum(tier, &GridCell::streaks), in_tier = Sum(tier, &GridCell::streak_inside);
  std::printf("streaks inside 3 sigma: %d of %d with 4 time samples, %d of %d with the smear tier\n", in_off, n_off,
              in_tier, n_tier);
  ASSERT_GE(n_off, 60);
  ASSERT_GE(n_tier, 60);
  // The README's figures (111 of 113 against 127 of 133 here): the tier's streaks inside 3 sigma in 97%
  // or more, a larger share than 4 samples'; and fewer streaks at all, the smooth smears the
  // segmentation misses.
  EXPECT_GE(in_tier, 0.97 * n_tier);
  EXPECT_GT(static_cast<double>(in_tier) / n_tier, static_cast<double>(in_off) / n_off);
  EXPECT_LT(n_tier, n_off);
}

TEST(PerceptionGrid, FaintStreaksMeasureLongExposuresTheColourTestMisses) {
  EYECATCH_SKIP_UNDER_ASAN("two grids of long exposures; the release suite runs it");
  // Bright 20 ms exposures, pursuit and saccades, the three cameras and both balls, on a seed none of
  // the README's figures come from, with perception.faint_streaks off and on: the same frames.
  PerceptionGridOptions o;
  o.light_levels = {0.0};
  o.exposures = {{0.02, EyeMotion::kPursuit}, {0.02, EyeMotion::kSaccade}};
  o.frames_per_cell = 12;
  o.seed = 13;
  scenes::Scene scene = scenes::DefaultScene();
  scene.perception.faint_streaks = false;
  const std::vector<GridCell> off = RunPerceptionGrid(scene, o);
  scene.perception.faint_streaks = true;
  const std::vector<GridCell> on = RunPerceptionGrid(scene, o);
  ASSERT_EQ(off.size(), on.size());
  int frames = 0, measured_off = 0, added = 0, added_inside = 0;
  for (std::size_t c = 0; c < off.size(); ++c) {
    ASSERT_EQ(off[c].frame_results.size(), on[c].frame_results.size());
    for (std::size_t i = 0; i < off[c].frame_results.size(); ++i) {
      const GridFrame &a = off[c].frame_results[i], &b = on[c].frame_results[i];
      ++frames;
      // The search runs only where the colour test measured nothing: what it measured stays.
      if (a.measured) {
        ++measured_off;
        EXPECT_TRUE(b.measured);
        EXPECT_EQ(a.direction_md, b.direction_md);
        continue;
      }
      if (!b.measured) continue;
      ++added;
      EXPECT_EQ(b.reason, perception::Reason::kSmeared);
      added_inside += b.direction_md <= 3.0 && std::abs(b.range_z) <= 3.0;
    }
  }
  std::printf("measured %d of %d frames without the faint search, %d more with it, %d of them inside 3 sigma\n",
              measured_off, frames, added, added_inside);
  // The README's figures: about two thirds of the frames the colour test misses measured, most of
  // them honestly (the rest fragments of wider smears, measured small).
  EXPECT_GE(added, 0.5 * (frames - measured_off));
  EXPECT_GE(added_inside, 0.9 * added);
}

TEST(PerceptionGrid, TheStreakIsAVelocityMeasurementInsideItsSigmas) {
  EYECATCH_SKIP_UNDER_ASAN("a grid of exposures; the release suite runs it");
  // Bright and 40 e-, 5-20 ms in pursuit and saccades, the three cameras and both balls (a seed no
  // figure of the README comes from): the streak every measured frame gives perception.retinal_motion
  // holds the ball's true retinal path within 3 sigma in 97% or more, and a resolved one is not biased
  // along it by more than a third of its sigma.
  PerceptionGridOptions o;
  o.light_levels = {0.0, 40.0};
  o.exposures = {{0.005, EyeMotion::kPursuit}, {0.01, EyeMotion::kPursuit}, {0.02, EyeMotion::kPursuit},
                 {0.01, EyeMotion::kSaccade}, {0.02, EyeMotion::kSaccade}};
  o.frames_per_cell = 6;
  o.seed = 11;
  const std::vector<GridCell> cells = RunPerceptionGrid(scenes::DefaultScene(), o);
  int streaks = 0, inside = 0, resolved = 0;
  double along = 0.0;
  for (const GridCell& c : cells) {
    for (const GridFrame& f : c.frame_results) {
      if (!f.measured || !f.streak) continue;
      ++streaks;
      inside += f.streak_md <= 3.0;
      if (f.streak_resolved) ++resolved, along += f.streak_along_z;
    }
  }
  std::printf("measured frames' streaks %d, inside 3 sigma %d; resolved %d, mean error along %.3f sigma\n", streaks,
              inside, resolved, along / std::max(1, resolved));
  ASSERT_GE(streaks, 120);
  ASSERT_GE(resolved, 60);
  EXPECT_GE(inside, 0.97 * streaks);
  EXPECT_LT(std::abs(along / resolved), 1.0 / 3.0);
}

TEST(PerceptionGrid, TheReadmesTableIsTheCommandsOutput) {
  EYECATCH_SKIP_UNDER_ASAN("a minute of rendering under the sanitizers; the release suite checks it");
  std::ifstream in(std::string(EYECATCH_SOURCE_DIR) + "/README.md");
  ASSERT_TRUE(in) << "README.md";
  std::stringstream text;
  text << in.rdbuf();
  const std::string readme = text.str();
  const std::string open = "<!-- perception-grid: eyecatch perception-grid --frames 16 -->\n", close = "<!-- /perception-grid -->";
  const auto a = readme.find(open), b = readme.find(close);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  PerceptionGridOptions o;  // the command's defaults with --frames 16
  o.frames_per_cell = 16;
  const std::vector<GridCell> cells = RunPerceptionGrid(scenes::DefaultScene(), o);
  EXPECT_EQ(readme.substr(a + open.size(), b - a - open.size()), GridSummary(cells));
  // What the README says of the table: with a noisy sensor down to 40 e- at white, over every exposure,
  // camera and ball, the measurements are honest (inside 3 sigma at 100 e- 97%, at 40 e- 95%).
  for (const auto& [light, share] : {std::pair{100.0, 0.97}, std::pair{40.0, 0.95}}) {
    std::vector<GridCell> level;
    for (const GridCell& c : cells) {
      if (c.light_level == light) level.push_back(c);
    }
    const int measured = Sum(level, &GridCell::measured);
    EXPECT_GE(measured, 100) << light << " e-";
    EXPECT_GE(Sum(level, &GridCell::direction_inside), share * measured) << light << " e-";
    EXPECT_GE(Sum(level, &GridCell::range_inside), share * measured) << light << " e-";
    // And of the ball's visibility (sim/visible_snr.h): a clearly visible ball is measured more often
    // than one near the noise, and the detector's measurements come mostly from clearly visible balls
    // or ones above what the ideal observer needs (an SNR of 8: the detector's own threshold).
    const int visible = Sum(level, &GridCell::visible), visible_measured = Sum(level, &GridCell::visible_measured);
    int frames = 0, below_ideal = 0;
    for (const GridCell& c : level) {
      frames += c.frames;
      for (const GridFrame& f : c.frame_results) below_ideal += f.measured && f.visible_snr < 8.0;
    }
    ASSERT_GT(visible, 0);
    EXPECT_GT(static_cast<double>(visible_measured) / visible,
              static_cast<double>(measured - visible_measured) / (frames - visible)) << light << " e-";
    EXPECT_LE(below_ideal, 0.05 * measured) << light << " e-";
  }
}

}  // namespace
}  // namespace eyecatch::sim
