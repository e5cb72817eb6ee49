// Adaptive sampling keeps perception's accuracy: the perception test set (sim/perception_grid.h) on the
// same seeded frames, rendered with full sampling and with adaptive sampling, gives the detector's
// errors statistically the same. The cells: bright and dim light; a still eye with a still ball, a
// still eye with the ball moving 10 ms, 10 ms of pursuit and of a saccade (the eye moving: adaptive
// sampling samples every pixel then, so those frames are equal by construction); the three cameras.
// Pooled per light level and over all: the median direction and range errors within 5 %, the shares
// measured and inside 3 sigma within 1 point.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "core/median.h"
#include "scenes/scene_loader.h"
#include "sim/perception_grid.h"
#include "tests/sanitizer.h"

namespace eyecatch::sim {
namespace {

struct Pooled {
  int frames = 0, measured = 0, inside = 0;
  double primary_rays = 0, full_primary_rays = 0;  // of the still eye's frames
  std::vector<double> direction_arcmin, range_percent;
};

Pooled Pool(const std::vector<GridCell>& cells, double light_level, bool all_lights) {
  Pooled p;
  for (const GridCell& c : cells) {
    if (!all_lights && c.light_level != light_level) continue;
    p.frames += c.frames, p.measured += c.measured, p.inside += c.direction_inside;
    if (c.exposure.motion == EyeMotion::kStill) {  // the moving eye's frames are sampled fully
      p.primary_rays += static_cast<double>(c.primary_rays);
      p.full_primary_rays += static_cast<double>(c.full_primary_rays);
    }
    p.direction_arcmin.insert(p.direction_arcmin.end(), c.direction_errors_arcmin.begin(), c.direction_errors_arcmin.end());
    p.range_percent.insert(p.range_percent.end(), c.range_errors_percent.begin(), c.range_errors_percent.end());
  }
  return p;
}

TEST(AdaptiveSampling, DetectionErrorsAreThoseOfFullSamplingOnTheSameFrames) {
  EYECATCH_SKIP_UNDER_ASAN("about a thousand frames; the release suite runs it");
  PerceptionGridOptions o;
  o.light_levels = {0.0, 100.0};
  o.exposures = {{0.0, EyeMotion::kStill}, {0.01, EyeMotion::kStill}, {0.01, EyeMotion::kPursuit},
                 {0.01, EyeMotion::kSaccade}};
  o.colors = {{1.0, 0.45, 0.05}};
  o.frames_per_cell = 12;
  o.seed = 7;
  scenes::Scene scene = scenes::DefaultScene();
  scene.eye.adaptive_sampling = false;
  const std::vector<GridCell> full = RunPerceptionGrid(scene, o);
  scene.eye.adaptive_sampling = true;
  const std::vector<GridCell> adaptive = RunPerceptionGrid(scene, o);
  ASSERT_EQ(full.size(), 24u);  // 2 lights x 4 exposures x 3 cameras
  ASSERT_EQ(adaptive.size(), full.size());
  struct Group {
    const char* name;
    double light;
    bool all;
  };
  for (const Group& g : {Group{"bright", 0.0, false}, Group{"dim", 100.0, false}, Group{"all", 0.0, true}}) {
    const char* name = g.name;
    const Pooled f = Pool(full, g.light, g.all), a = Pool(adaptive, g.light, g.all);
    ASSERT_EQ(a.frames, f.frames) << name;  // the same frames count (chosen by the centre-ray AOVs)
    ASSERT_GT(f.measured, 0.3 * f.frames) << name;
    const double fd = Median(f.direction_arcmin), ad = Median(a.direction_arcmin);
    const double fr = Median(f.range_percent), ar = Median(a.range_percent);
    const double f_in = static_cast<double>(f.inside) / f.measured, a_in = static_cast<double>(a.inside) / a.measured;
    const double share = a.primary_rays / a.full_primary_rays;
    EXPECT_EQ(f.primary_rays, f.full_primary_rays) << name;
    EXPECT_LT(share, 0.8) << name;  // adaptive sampling did act
    std::printf("%-6s %d frames, still eye's primary rays %.3f of full | measured %d / %d | median direction %.3f / %.3f arcmin | median range %.3f / %.3f %% | "
                "inside 3 sigma %.4f / %.4f (full / adaptive)\n",
                name, f.frames, share, f.measured, a.measured, fd, ad, fr, ar, f_in, a_in);
    EXPECT_NEAR(ad / fd, 1.0, 0.05) << name;
    EXPECT_NEAR(ar / fr, 1.0, 0.05) << name;
    EXPECT_NEAR(a_in, f_in, 0.01) << name;
    EXPECT_NEAR(static_cast<double>(a.measured) / a.frames, static_cast<double>(f.measured) / f.frames, 0.01) << name;
  }
}

}  // namespace
}  // namespace eyecatch::sim
