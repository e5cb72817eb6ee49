// DetectorOptions: IsValid refuses each of the clean measurement's calibration options out of its
// range and names it, the defaults are the constants the code used inline before they were options,
// and an option acts: the border's inside fraction decides whether a ball cut by the border is at_border.

#include "perception/ball_detector.h"

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "core/eye_coordinates.h"
#include "core/pinhole_camera.h"
#include "core/units.h"
#include "tests/perception/rendered_set.h"

namespace eyecatch::perception {
namespace {

TEST(DetectorOptions, IsValidRefusesEachCalibrationOutOfRangeAndNamesIt) {
  std::string why;
  ASSERT_TRUE(DetectorOptions{}.IsValid(&why)) << why;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const struct {
    const char* name;  // what the reason must name
    std::function<void(DetectorOptions&)> set;
  } cases[] = {
      {"fit_tolerance_px", [](DetectorOptions& o) { o.fit_tolerance_px = 0.0; }},
      {"binned_radius_px", [nan](DetectorOptions& o) { o.binned_radius_px = nan; }},
      {"max_binning", [](DetectorOptions& o) { o.max_binning = 0; }},
      {"low_snr_inflation", [](DetectorOptions& o) { o.low_snr_inflation = -1.0; }},
      {"matched_z", [nan](DetectorOptions& o) { o.matched_z = nan; }},
      {"matched_min_snr", [](DetectorOptions& o) { o.matched_min_snr = 4.0; }},  // < min_snr
      {"min_blob_px", [](DetectorOptions& o) { o.min_blob_px = 0; }},
      {"choice_min_px", [](DetectorOptions& o) { o.choice_min_px = 0; }},
      {"max_binning", [](DetectorOptions& o) { o.max_binning = DetectorOptions::kMaxBinning + 1; }},
      {"border_inside_fraction", [](DetectorOptions& o) { o.border_inside_fraction = 1.01; }},
      {"border_inside_fraction", [](DetectorOptions& o) { o.border_inside_fraction = 0.5; }},  // < min_inside_fraction
      {"border_inside_fraction", [nan](DetectorOptions& o) { o.border_inside_fraction = nan; }},
      {"outline_coverage_min", [](DetectorOptions& o) { o.outline_coverage_min = -0.1; }},
      {"outline_coverage_max", [](DetectorOptions& o) { o.outline_coverage_max = 1.1; }},
      {"outline_coverage_min < outline_coverage_max", [](DetectorOptions& o) { o.outline_coverage_min = 0.9; }},
      {"smear_pixelisation_px", [](DetectorOptions& o) { o.smear_pixelisation_px = -1.0; }},
      {"occluded_sigmas", [](DetectorOptions& o) { o.occluded_sigmas = -1.0; }},
      {"occlusion_smear_share", [](DetectorOptions& o) { o.occlusion_smear_share = -0.1; }},
      {"occlusion_smear_share", [](DetectorOptions& o) { o.occlusion_smear_share = 1.5; }},
      {"arc_subsample_to", [](DetectorOptions& o) { o.arc_subsample_to = 0; }},
      {"arc_subsample_to <= arc_subsample_above", [](DetectorOptions& o) { o.arc_subsample_to = 97; }},
      {"arc_subsample_above", [](DetectorOptions& o) { o.arc_subsample_above = 10; }},
      {"arc_max_cap_factor", [](DetectorOptions& o) { o.arc_max_cap_factor = 0.5; }},
      {"arc_tolerance_px", [](DetectorOptions& o) { o.arc_tolerance_px = 0.0; }},
      {"arc_tolerance_px", [nan](DetectorOptions& o) { o.arc_tolerance_px = nan; }},
      {"arc_band_px", [](DetectorOptions& o) { o.arc_band_px = -2.5; }},
      {"arc_refit_margin", [](DetectorOptions& o) { o.arc_refit_margin = -0.01; }},
      {"arc_refit_margin", [](DetectorOptions& o) { o.arc_refit_margin = 1.0; }},
      {"streak_rho_share", [](DetectorOptions& o) { o.streak_rho_share = -0.3; }},
      {"streak_across_share", [](DetectorOptions& o) { o.streak_across_share = -0.1; }},
      {"streak_along_share", [](DetectorOptions& o) { o.streak_along_share = -0.25; }},
      {"streak_along_unstamped", [](DetectorOptions& o) { o.streak_along_unstamped = -0.5; }},
      {"smeared_rho_share", [](DetectorOptions& o) { o.smeared_rho_share = -0.1; }},
      {"retinal_motion", [](DetectorOptions& o) { o.retinal_motion = true; }},
      {"streak_sigmas", [](DetectorOptions& o) { o.streak_sigmas = 0.0; }},
      {"streak_floor_px2", [](DetectorOptions& o) { o.streak_floor_px2 = -0.1; }},
      {"streak_rel", [nan](DetectorOptions& o) { o.streak_rel = nan; }},
      {"streak_spacing_px", [](DetectorOptions& o) { o.streak_spacing_px = 0.0; }},
      {"streak_max_positions", [](DetectorOptions& o) { o.streak_max_positions = 1; }},
      {"streak_inside_fraction", [](DetectorOptions& o) { o.streak_inside_fraction = 1.5; }},
      {"streak_length_share", [](DetectorOptions& o) { o.streak_length_share = -0.2; }},
      {"streak_radius_share", [](DetectorOptions& o) { o.streak_radius_share = -0.25; }},
      {"streak_max_diameters", [](DetectorOptions& o) { o.streak_max_diameters = 0.0; }},
  };
  for (const auto& c : cases) {
    DetectorOptions o;
    c.set(o);
    why.clear();
    EXPECT_FALSE(o.IsValid(&why)) << c.name;
    EXPECT_NE(why.find(c.name), std::string::npos) << c.name << ": " << why;
  }
}

TEST(DetectorOptions, TheDefaultsAreTheFormerInlineConstants) {
  // The outline's bounds were float literals compared with float coverages: the options, cast to
  // float, are the same floats (so that the detections keep their bits).
  const DetectorOptions o;
  EXPECT_EQ(static_cast<float>(o.outline_coverage_min), 0.15f);
  EXPECT_EQ(static_cast<float>(o.outline_coverage_max), 0.85f);
  EXPECT_EQ(o.border_inside_fraction, 0.995);
  EXPECT_EQ(o.arc_subsample_above, 96);
  EXPECT_EQ(o.arc_subsample_to, 64);
  EXPECT_EQ(o.arc_tolerance_px, 0.75);
  EXPECT_EQ(o.arc_refit_margin, 0.03);
  EXPECT_EQ(o.arc_max_cap_factor, 4.0);
}

TEST(DetectorOptions, TheBorderInsideFractionDecidesAtBorder) {
  // A ball cut by the right border of a pinhole image (as in BallDetector's border test): at_border,
  // measured with an inflated covariance. With the threshold just below its inside fraction, the same
  // ball is no longer at_border.
  testing::TestWorld world;
  const auto camera = PinholeCamera::FromFieldOfView(128, 128, DegToRad(60));
  DetectorOptions o;
  o.ball_color = world.scene.ball.color;
  o.ball_radius_m = world.scene.ball.radius_m;
  const BallDetector detector(camera, o);
  const Eigen::Isometry3d X_WE = world.Eye(0.1, 0.05);
  for (const double frac : {0.96, 0.98, 1.0}) {
    const Eigen::Vector3d p_E = DirectionFromAzEl(-std::atan(std::tan(camera.HalfFieldOfView()) * frac), 0.0);
    const auto frame = world.Render(camera, X_WE, X_WE * p_E);
    const Detection d = detector.Detect(frame.rgb.view(), {X_WE, 0.0, 0}, std::nullopt);
    if (d.reason != Reason::kAtBorder || !d.measurement) continue;
    ASSERT_GT(d.inside_fraction - 0.01, o.min_inside_fraction);
    DetectorOptions lower = o;
    lower.border_inside_fraction = d.inside_fraction - 0.01;
    const Detection e = BallDetector(camera, lower).Detect(frame.rgb.view(), {X_WE, 0.0, 0}, std::nullopt);
    EXPECT_NE(e.reason, Reason::kAtBorder) << frac;
    ASSERT_TRUE(e.measurement) << frac << " " << ReasonName(e.reason);
    if (e.reason == Reason::kNone) {  // no longer inflated by degraded_inflation
      EXPECT_LT(e.measurement->R(0, 0), d.measurement->R(0, 0)) << frac;
    }
    return;
  }
  FAIL() << "no ball cut by the border was measured at_border";
}

}  // namespace
}  // namespace eyecatch::perception
