// DetectorOptions' checks, and the names of the reasons (ball_detector.h).

#include <string>

#include "perception/ball_detector.h"

namespace eyecatch::perception {

bool DetectorOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(ball_radius_m > 0)) return fail("ball_radius_m must be > 0");
  if (!(ball_color.minCoeff() >= 0 && ball_color.sum() > 0)) return fail("ball_color must be non-negative, not black");
  if (min_blob_px < 1) return fail("min_blob_px must be >= 1");
  if (choice_min_px < 1) return fail("choice_min_px must be >= 1");
  if (!(chroma_tolerance > 0 && chroma_tolerance < 1)) return fail("chroma_tolerance must be in (0, 1)");
  if (!(min_brightness >= 0)) return fail("min_brightness must be >= 0");
  if (!(gate_sigmas > 0)) return fail("gate_sigmas must be > 0");
  if (!(binned_radius_px >= 0)) return fail("binned_radius_px must be >= 0");
  if (max_binning < 1 || max_binning > kMaxBinning) return fail("max_binning must be in [1, 8]");
  if (!(binned_max_smear >= 0)) return fail("binned_max_smear must be >= 0");
  if (!fit.IsValid(why)) return false;
  if (!(covariance_scale > 0)) return fail("covariance_scale must be > 0");
  if (!(depth_weber >= 0)) return fail("depth_weber must be >= 0");
  if (!(min_inside_fraction > 0 && min_inside_fraction <= 1)) return fail("min_inside_fraction must be in (0, 1]");
  if (!(min_visible_fraction > 0 && min_visible_fraction <= occluded_below && occluded_below <= 1)) {
    return fail("need 0 < min_visible_fraction <= occluded_below <= 1");
  }
  if (!(smear_above >= 0 && smear_above <= max_smear)) return fail("need 0 <= smear_above <= max_smear");
  if (!(faint_residual_share > 0)) return fail("faint_residual_share must be > 0");
  if (!(faint_seed_coverage > 0 && faint_seed_coverage < 1)) return fail("faint_seed_coverage must be in (0, 1)");
  if (!(faint_box_radii > 0)) return fail("faint_box_radii must be > 0");
  if (!(faint_min_contrast >= 0)) return fail("faint_min_contrast must be >= 0");
  if (!(faint_min_radiance >= 0)) return fail("faint_min_radiance must be >= 0");
  if (faint_sides_against < 0 || faint_sides_against > 7) return fail("faint_sides_against must be in [0, 7]");
  if (!(faint_ring_coverage > 0)) return fail("faint_ring_coverage must be > 0");
  if (faint_max_candidates < 1) return fail("faint_max_candidates must be >= 1");
  if (!(faint_max_smear >= max_smear)) return fail("need faint_max_smear >= max_smear");
  if (noise_model == NoiseModel::kNeural && !neural.IsValid(why)) return false;
  if (!(image_acuity_rad >= 0)) return fail("image_acuity_rad must be >= 0");
  if (!(color_jitter >= 0 && color_jitter <= 1)) return fail("color_jitter must be in [0, 1]");
  if (!(radius_min_m >= 0 && radius_max_m >= radius_min_m)) return fail("need 0 <= radius_min_m <= radius_max_m");
  if (!sensor.IsValid(why)) return false;
  if (!(pool_sigmas > 0)) return fail("pool_sigmas must be > 0");
  if (max_pool_radius < 1 || max_pool_radius > 16) return fail("max_pool_radius must be in [1, 16]");
  if (!(min_snr > 0)) return fail("min_snr must be > 0");
  if (!(matched_z >= 0)) return fail("matched_z must be >= 0");
  if (!(matched_colour_z >= 0)) return fail("matched_colour_z must be >= 0");
  if (!(matched_min_snr >= min_snr)) return fail("matched_min_snr must be >= min_snr");
  if (!(pooled_floor_px >= 0 && pooled_floor_rel >= 0)) return fail("pooled floors must be >= 0");
  if (!(low_snr_inflation >= 0)) return fail("low_snr_inflation must be >= 0");
  // The clean measurement's calibration.
  if (!(fit_tolerance_px > 0)) return fail("fit_tolerance_px must be > 0");
  if (!(border_inside_fraction >= min_inside_fraction && border_inside_fraction <= 1)) {
    return fail("need min_inside_fraction <= border_inside_fraction <= 1");
  }
  if (!(outline_coverage_min >= 0 && outline_coverage_min < outline_coverage_max && outline_coverage_max <= 1)) {
    return fail("need 0 <= outline_coverage_min < outline_coverage_max <= 1");
  }
  if (!(smear_pixelisation_px >= 0)) return fail("smear_pixelisation_px must be >= 0");
  if (!(occluded_sigmas >= 0)) return fail("occluded_sigmas must be >= 0");
  if (!(occlusion_smear_share >= 0 && occlusion_smear_share <= 1)) return fail("occlusion_smear_share must be in [0, 1]");
  if (!(arc_subsample_to >= 1 && arc_subsample_to <= arc_subsample_above)) {
    return fail("need 1 <= arc_subsample_to <= arc_subsample_above");
  }
  if (!(arc_max_cap_factor >= 1)) return fail("arc_max_cap_factor must be >= 1");
  if (!(arc_tolerance_px > 0)) return fail("arc_tolerance_px must be > 0");
  if (!(arc_band_px > 0)) return fail("arc_band_px must be > 0");
  if (!(arc_refit_margin >= 0 && arc_refit_margin < 1)) return fail("arc_refit_margin must be in [0, 1)");
  if (!(streak_rho_share >= 0)) return fail("streak_rho_share must be >= 0");
  if (!(streak_across_share >= 0)) return fail("streak_across_share must be >= 0");
  if (!(streak_along_share >= 0)) return fail("streak_along_share must be >= 0");
  if (!(streak_along_unstamped >= 0)) return fail("streak_along_unstamped must be >= 0");
  if (!(smeared_rho_share >= 0)) return fail("smeared_rho_share must be >= 0");
  if (retinal_motion && !streak_fit) return fail("retinal_motion needs streak_fit (the moments' streak is not calibrated)");
  if (!(streak_sigmas > 0)) return fail("streak_sigmas must be > 0");
  if (!(streak_floor_px2 >= 0)) return fail("streak_floor_px2 must be >= 0");
  if (!(streak_rel >= 0)) return fail("streak_rel must be >= 0");
  if (!(streak_spacing_px > 0)) return fail("streak_spacing_px must be > 0");
  if (streak_max_positions < 2) return fail("streak_max_positions must be >= 2");
  if (!(streak_length_share >= 0)) return fail("streak_length_share must be >= 0");
  if (!(streak_radius_share >= 0)) return fail("streak_radius_share must be >= 0");
  if (!(streak_max_diameters > 0)) return fail("streak_max_diameters must be > 0");
  if (!(streak_inside_fraction >= 0 && streak_inside_fraction <= 1)) return fail("streak_inside_fraction must be in [0, 1]");
  return true;
}

const char* ReasonName(Reason reason) {
  switch (reason) {
    case Reason::kNone: return "";
    case Reason::kNoBlob: return "no_blob";
    case Reason::kTooSmall: return "too_small";
    case Reason::kAtBorder: return "at_border";
    case Reason::kOutsideGate: return "outside_gate";
    case Reason::kOccluded: return "occluded";
    case Reason::kSmeared: return "smeared";
    case Reason::kLowSnr: return "low_snr";
    case Reason::kSuppressed: return "suppressed";
  }
  return "?";
}


}  // namespace eyecatch::perception
