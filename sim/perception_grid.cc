#include "sim/perception_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/median.h"
#include "core/check.h"
#include "core/eye_coordinates.h"
#include "core/foveated_camera.h"
#include "core/random.h"
#include "core/rotation.h"
#include "core/units.h"
#include "perception/ball_detector.h"
#include "render/eye_camera.h"
#include "render/eye_renderer.h"
#include "scenes/humanoid.h"
#include "sim/stage_options.h"
#include "sim/visible_snr.h"

namespace eyecatch::sim {
namespace {

// One drawn frame: the eye and the ball at shutter open and close.
struct Draw {
  Eigen::Isometry3d X_open, X_close;
  Eigen::Vector3d p_open, p_close;
};

// The streak against the ball's true retinal path over the exposure (GridFrame).
void ScoreStreak(const perception::Streak& s, const Draw& d, GridFrame* fr, GridCell* cell) {
  const Eigen::Vector3d a_open = EyeSphericalFromPoint<double>(Eigen::Vector3d(d.X_open.inverse() * d.p_open));
  const Eigen::Vector3d a_close = EyeSphericalFromPoint<double>(Eigen::Vector3d(d.X_close.inverse() * d.p_close));
  const Eigen::Vector2d truth(WrapAngle(a_close[0] - a_open[0]), a_close[1] - a_open[1]);
  const Eigen::Vector2d err = (s.d_azel - truth).norm() <= (s.d_azel + truth).norm() ? Eigen::Vector2d(s.d_azel - truth)
                                                                                      : Eigen::Vector2d(-s.d_azel - truth);
  const Eigen::Matrix2d info = s.cov.inverse();
  fr->streak = true, fr->streak_resolved = s.resolved;
  fr->streak_md = std::sqrt(err.dot(info * err));
  const double cos_el = std::cos(a_close[1]);
  auto length = [&](const Eigen::Vector2d& v) { return RadToDeg(std::hypot(v.x() * cos_el, v.y())) * 60.0; };
  fr->streak_true_arcmin = length(truth), fr->streak_arcmin = RadToDeg(s.length_rad) * 60.0;
  if (truth.norm() > 0) {
    const Eigen::Vector2d u = truth.normalized();
    fr->streak_along_z = err.dot(u) / std::sqrt(u.dot(s.cov * u));
  }
  ++cell->streaks;
  cell->streak_inside += fr->streak_md <= 3.0;
}

// A measurement against the ball at mid-exposure in the measurement's own eye frame: the cell's
// counts and error lists, the frame's errors in its own sigmas.
void ScoreMeasurement(const perception::Detection& det, const Draw& d, const CameraModel& camera, GridFrame* fr,
                      GridCell* cell, std::vector<double>* direction_px) {
  const BallMeasurement& m = *det.measurement;
  fr->measured = true;
  ++cell->measured;
  const Eigen::Vector3d p_E = m.X_WE.inverse() * (0.5 * (d.p_open + d.p_close));
  const Eigen::Vector3d zt = EyeSphericalFromPoint<double>(p_E);
  Eigen::Vector3d err = m.z - zt;
  err[0] = WrapAngle(err[0]);
  const double md2 = err.head<2>().dot(m.R.topLeftCorner<2, 2>().inverse() * err.head<2>());
  cell->direction_inside += md2 <= 9.0;
  cell->range_inside += std::abs(err[2]) <= 3.0 * std::sqrt(m.R(2, 2));
  const double angle = AngleBetween(PointFromEyeSpherical<double>(m.z), p_E);
  cell->direction_errors_arcmin.push_back(RadToDeg(angle) * 60.0);
  direction_px->push_back(angle / camera.PixelAngularSize(det.centre_px));
  cell->range_errors_percent.push_back(100.0 * std::abs(err[2]) / zt[2]);
  fr->direction_md = std::sqrt(md2);
  fr->range_z = err[2] / std::sqrt(m.R(2, 2));
  fr->direction_arcmin = cell->direction_errors_arcmin.back();
  fr->range_percent = 100.0 * err[2] / zt[2];
  fr->direction_sigma_arcmin = RadToDeg(std::sqrt(0.5 * m.R.topLeftCorner<2, 2>().trace())) * 60.0;
  fr->range_sigma_percent = 100.0 * std::sqrt(m.R(2, 2)) / zt[2];
  fr->rho_arcmin = RadToDeg(det.rho_rad) * 60.0;
}

// Whether the ball is wholly visible at close (every pixel whose centre ray lies inside its cap sees
// it, and there are at least min_pixels of them) and clear of the image's border at both ends (its cap, 1.3 times wider plus
// a degree, lands on the image).
bool Visible(const CameraModel& camera, const render::Frame& f, const Draw& d, double R, int min_pixels) {
  const Eigen::Vector3d p_E = d.X_close.inverse() * d.p_close;
  const double rho = std::asin(std::min(1.0, R / p_E.norm()));
  const auto centre = camera.RayToPixel(p_E);
  if (!centre) return false;
  const Eigen::Vector3d a = p_E.normalized();
  int inside = 0;
  for (int y = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x) {
      const Eigen::Vector2d uv(x, y);
      if (!camera.IsValidPixel(uv) || AngleBetween(camera.PixelToRay(uv), a) >= rho) continue;
      ++inside;
      if (f.ids.at(x, y) != static_cast<std::uint32_t>(render::ObjectId::kBall)) return false;
    }
  }
  if (inside < std::max(1, min_pixels)) return false;
  for (const Eigen::Vector3d& q : {p_E, Eigen::Vector3d(d.X_open.inverse() * d.p_open)}) {
    const Eigen::Vector3d n = q.normalized(), t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    const double r = 1.3 * std::asin(std::min(1.0, R / q.norm())) + DegToRad(1.0);
    for (int k = 0; k < 16; ++k) {
      const double phi = 2.0 * kPi * k / 16;
      const auto uv = camera.RayToPixel(std::cos(r) * n + std::sin(r) * (std::cos(phi) * t1 + std::sin(phi) * t2));
      if (!uv || !camera.IsValidPixel(*uv)) return false;
    }
  }
  return true;
}

// The ball's visible SNR in the frame (sim/visible_snr.h): the noiseless frame (the one measured
// when the sensor is clean) against the same exposure rendered without the ball.
double FrameVisibleSnr(render::Renderer& renderer, const CameraModel& camera, render::Exposure ex,
                       render::FrameRequest request, const render::Frame& f, const Draw& d, double R,
                       const scenes::EyeOptions& eye) {
  const perception::SensorModel sensor{eye.light_level, eye.read_noise_e};
  request.aovs = false;
  request.sensor_noise = false;
  const render::Frame clean = sensor.noisy() ? renderer.Render(camera, ex, request) : render::Frame{};
  ex.open.ball_visible = ex.close.ball_visible = false;
  const render::Frame none = renderer.Render(camera, ex, request);
  const Eigen::Vector3d p_open = d.X_open.inverse() * d.p_open, p_close = d.X_close.inverse() * d.p_close;
  const BallPath path{p_open.normalized(), p_close.normalized(), std::asin(std::min(1.0, R / p_close.norm()))};
  return VisibleSnr(camera, sensor.noisy() ? clean.rgb : f.rgb, none.rgb, path, sensor);
}

bool InRoom(const Eigen::Vector3d& p, double R) {
  return p.z() > R + 0.02 && p.x() < 8.0 - R - 0.02 && std::abs(p.y()) < 4.0 - R - 0.02;
}

Draw DrawFrame(RandomStream& rng, const Eigen::Vector3d& p_eye, const CameraModel& camera, const ExposureCase& e,
               const PerceptionGridOptions& o) {
  Draw d;
  const double az = rng.Uniform(DegToRad(-40), DegToRad(40)), el = rng.Uniform(DegToRad(-30), DegToRad(20));
  d.X_close = Eigen::Isometry3d::Identity();
  d.X_close.translation() = p_eye;
  d.X_close.linear() = RotationFromAzEl(az, el);
  const double max_ecc = std::min(DegToRad(o.max_ecc_deg), 0.9 * camera.HalfFieldOfView());
  const double ecc = rng.Uniform(0.0, max_ecc), psi = rng.Uniform(0.0, 2.0 * kPi);
  const double depth = std::exp(rng.Uniform(std::log(o.min_depth_m), std::log(o.max_depth_m)));
  const Eigen::Vector3d d_E(std::cos(ecc), std::sin(ecc) * std::cos(psi), std::sin(ecc) * std::sin(psi));
  d.p_close = d.X_close * (depth * d_E);
  const Eigen::Vector3d dir(rng.Normal(), rng.Normal(), rng.Normal());
  const double speed = rng.Uniform(o.ball_speed_mps[0], o.ball_speed_mps[1]);
  d.p_open = d.p_close - speed * e.exposure_s * dir.normalized();
  d.X_open = d.X_close;
  const Eigen::Vector3d axis = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
  const double* range = e.motion == EyeMotion::kSaccade ? o.saccade_deg_s : o.pursuit_deg_s;
  const double w = DegToRad(rng.Uniform(range[0], range[1]));
  if (e.motion != EyeMotion::kStill) {
    d.X_open.linear() = Eigen::AngleAxisd(-w * e.exposure_s, axis).toRotationMatrix() * d.X_close.linear();
  }
  return d;
}

// The renderers and detectors of every (light, colour) pair and camera, built once.
struct Rig {
  std::vector<scenes::Scene> scenes;  // [light][colour]
  std::vector<std::unique_ptr<scenes::Humanoid>> bodies;
  std::vector<std::unique_ptr<render::Renderer>> renderers;
  std::vector<std::unique_ptr<CameraModel>> cameras;  // [camera]
  std::vector<std::unique_ptr<perception::BallDetector>> detectors;  // [light][colour][camera]
};

Rig MakeRig(const scenes::Scene& base, const PerceptionGridOptions& o) {
  Rig rig;
  for (const CameraKind kind : o.cameras) {
    scenes::EyeOptions eye = base.eye;
    eye.camera = kind;
    eye.width = eye.height = o.image_size;
    // The size and the field of view fix the foveated retina's MAR0, as the scene loader derives it.
    eye.mar0_arcmin = FoveatedCamera::FromFieldOfView(eye.width, eye.height, DegToRad(eye.fov_deg), DegToRad(eye.e2_deg))
                          .mar0_rad() / kArcminToRad;
    rig.cameras.push_back(render::MakeEyeCamera(eye));
  }
  for (const double light : o.light_levels) {
    for (const Eigen::Vector3d& color : o.colors) {
      scenes::Scene s = base;
      s.eye.light_level = light;
      s.eye.read_noise_e = o.read_noise_e;
      s.ball.color = color;
      rig.scenes.push_back(s);
      rig.bodies.push_back(std::make_unique<scenes::Humanoid>(s.character));
      rig.renderers.push_back(std::make_unique<render::Renderer>(rig.scenes.back(), *rig.bodies.back()));
      // What the image shows: the image-limited observer, its acuity off (a person's noise on top is
      // Gaussian by construction and would only blur the score).
      perception::DetectorOptions options = DetectorOptionsFor(s);
      options.streak_fit = true;  // the streak is scored (GridFrame::streak_*)
      options.noise_model = NoiseModel::kImage;
      options.image_acuity_rad = 0.0;
      for (const auto& camera : rig.cameras) {
        rig.detectors.push_back(std::make_unique<perception::BallDetector>(*camera, options));
      }
    }
  }
  return rig;
}

}  // namespace

const char* EyeMotionName(EyeMotion motion) {
  switch (motion) {
    case EyeMotion::kStill: return "still";
    case EyeMotion::kPursuit: return "pursuit";
    case EyeMotion::kSaccade: return "saccade";
  }
  return "?";
}

std::vector<GridCell> RunPerceptionGrid(const scenes::Scene& base, const PerceptionGridOptions& o) {
  EYECATCH_CHECK(!o.light_levels.empty() && !o.exposures.empty() && !o.cameras.empty() && !o.colors.empty(),
                 "an empty perception grid");
  Rig rig = MakeRig(base, o);
  const scenes::HumanoidPose pose = rig.bodies[0]->ForwardKinematics(rig.bodies[0]->rest());
  const Eigen::Vector3d p_eye = pose.X_WL[scenes::kHead] * rig.bodies[0]->X_HE0().translation();
  const std::size_t n_colors = o.colors.size(), n_cameras = o.cameras.size();
  const int total = static_cast<int>(o.light_levels.size() * o.exposures.size() * n_cameras * n_colors);
  std::vector<GridCell> cells;
  int cell_index = 0;
  for (std::size_t li = 0; li < o.light_levels.size(); ++li) {
    for (const ExposureCase& e : o.exposures) {
      for (std::size_t ci = 0; ci < n_cameras; ++ci) {
       for (std::size_t k = 0; k < n_colors; ++k, ++cell_index) {
        GridCell cell;
        cell.light_level = o.light_levels[li];
        cell.exposure = e;
        cell.camera = o.cameras[ci];
        cell.color = o.colors[k];
        const CameraModel& camera = *rig.cameras[ci];
        std::vector<double> dir_err_px;  // the direction's errors in local pixels
        for (int attempt = 0; cell.frames < o.frames_per_cell && attempt < 50 * o.frames_per_cell; ++attempt) {
          RandomStream rng(o.seed, StreamPurpose::kTest, {static_cast<std::uint64_t>(cell_index), static_cast<std::uint64_t>(attempt)});
          const std::size_t pair = li * n_colors + k;
          const double R = rig.scenes[pair].ball.radius_m;
          const Draw d = DrawFrame(rng, p_eye, camera, e, o);
          if (!InRoom(d.p_open, R) || !InRoom(d.p_close, R)) continue;
          render::Exposure ex = render::Exposure::Still(d.X_close, {d.p_close, true, pose.X_WL});
          ex.X_WC_open = d.X_open;
          ex.open.p_WBall = d.p_open;
          render::FrameRequest request = render::EyeFrameRequest(
              base.eye, (static_cast<std::uint64_t>(cell_index) << 20) + static_cast<std::uint64_t>(attempt));
          request.aovs = true;
          const render::Frame f = rig.renderers[pair]->Render(camera, ex, request);
          if (!Visible(camera, f, d, R, o.min_visible_px)) continue;
          ++cell.frames;
          cell.primary_rays += f.primary_rays;
          cell.full_primary_rays += f.full_primary_rays;
          const double visible_snr = FrameVisibleSnr(*rig.renderers[pair], camera, ex, request, f, d, R, rig.scenes[pair].eye);
          const perception::FrameInfo info =
              e.exposure_s > 0 ? perception::FrameInfo(d.X_close, 1.0, request.frame_index, e.exposure_s, d.X_open)
                               : perception::FrameInfo(d.X_close, 1.0, request.frame_index);
          const perception::Detection det = rig.detectors[pair * n_cameras + ci]->Detect(f.rgb.view(), info, std::nullopt);
          ++cell.reasons[perception::ReasonName(det.reason)];
          GridFrame& fr = cell.frame_results.emplace_back();
          fr.visible_snr = visible_snr;
          const bool clear = visible_snr >= o.visible_snr;
          cell.visible += clear;
          fr.distance_m = (0.5 * (d.p_open + d.p_close) - d.X_close.translation()).norm();
          fr.ecc_deg = RadToDeg(AngleBetween(Eigen::Vector3d::UnitX(), d.X_close.inverse() * d.p_close));
          fr.reason = det.reason;
          fr.radius_px = det.radius_px;
          fr.snr = det.snr;
          if (det.streak) ScoreStreak(*det.streak, d, &fr, &cell);
          if (!det.measurement) continue;
          cell.visible_measured += clear;
          ScoreMeasurement(det, d, camera, &fr, &cell, &dir_err_px);
        }
        cell.median_direction_arcmin = Median(cell.direction_errors_arcmin);
        cell.median_direction_px = Median(dir_err_px);
        cell.median_range_percent = Median(cell.range_errors_percent);
        cells.push_back(cell);
        if (o.progress) o.progress(cell_index + 1, total);
       }
      }
    }
  }
  return cells;
}

namespace {

std::string LightName(double light) {
  if (light <= 0) return "bright";
  char b[32];
  std::snprintf(b, sizeof b, "%g e-", light);
  return b;
}

std::string ExposureName(const ExposureCase& e) {
  if (e.exposure_s <= 0) return "still";
  char b[48];
  std::snprintf(b, sizeof b, "%g ms %s", 1e3 * e.exposure_s, EyeMotionName(e.motion));
  return b;
}

std::string Reasons(const GridCell& c) {
  std::string s;
  for (const auto& [name, n] : c.reasons) {
    if (name.empty()) continue;
    if (!s.empty()) s += ' ';
    s += name + ":" + std::to_string(n);
  }
  return s;
}

double Share(int n, int of) { return of > 0 ? static_cast<double>(n) / of : std::nan(""); }

}  // namespace

std::string GridCsv(const std::vector<GridCell>& cells) {
  std::string out =
      "light_level,exposure_s,eye_motion,camera,ball_r,ball_g,ball_b,frames,measured,measured_share,direction_inside_3sigma,"
      "range_inside_3sigma,median_direction_arcmin,median_direction_px,median_range_percent,streaks,streak_inside_3sigma,visible,visible_measured,reasons\n";
  char b[288];
  for (const GridCell& c : cells) {
    std::snprintf(b, sizeof b, "%g,%g,%s,%s,%g,%g,%g,%d,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%d,%.3f,%d,%d,", c.light_level, c.exposure.exposure_s,
                  EyeMotionName(c.exposure.motion), ToString(c.camera).c_str(), c.color.x(), c.color.y(), c.color.z(), c.frames, c.measured, Share(c.measured, c.frames),
                  Share(c.direction_inside, c.measured), Share(c.range_inside, c.measured), c.median_direction_arcmin,
                  c.median_direction_px, c.median_range_percent, c.streaks, Share(c.streak_inside, c.streaks), c.visible,
                  c.visible_measured);
    out += b + Reasons(c) + "\n";
  }
  return out;
}

std::string GridFramesCsv(const std::vector<GridCell>& cells) {
  std::string out =
      "light_level,exposure_s,eye_motion,camera,ball_r,ball_g,ball_b,distance_m,ecc_deg,measured,reason,radius_px,snr,visible_snr,"
      "direction_md,range_z,direction_arcmin,range_percent,direction_sigma_arcmin,range_sigma_percent,rho_arcmin,streak,"
      "streak_resolved,streak_md,streak_along_z,streak_true_arcmin,streak_arcmin\n";
  char b[400];
  for (const GridCell& c : cells) {
    for (const GridFrame& f : c.frame_results) {
      std::snprintf(b, sizeof b, "%g,%g,%s,%s,%g,%g,%g,%.3f,%.2f,%d,%s,%.2f,%.2f,%.1f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%d,%d,%.3f,%.3f,%.3f,%.3f\n", c.light_level,
                    c.exposure.exposure_s, EyeMotionName(c.exposure.motion), ToString(c.camera).c_str(), c.color.x(), c.color.y(),
                    c.color.z(), f.distance_m, f.ecc_deg, f.measured ? 1 : 0, perception::ReasonName(f.reason), f.radius_px, f.snr, f.visible_snr,
                    f.direction_md, f.range_z, f.direction_arcmin, f.range_percent, f.direction_sigma_arcmin,
                    f.range_sigma_percent, f.rho_arcmin, f.streak ? 1 : 0, f.streak_resolved ? 1 : 0, f.streak_md,
                    f.streak_along_z, f.streak_true_arcmin, f.streak_arcmin);
      out += b;
    }
  }
  return out;
}

std::string GridMarkdown(const std::vector<GridCell>& cells) {
  std::string out =
      "| light | exposure | camera | ball | measured | inside 3 sigma (direction, range) | median error (direction, "
      "range) | not measured or inflated |\n|---|---|---|---|---|---|---|---|\n";
  char b[320];
  for (const GridCell& c : cells) {
    std::snprintf(b, sizeof b, "| %s | %s | %s | %.2f %.2f %.2f | %d of %d | %.0f%%, %.0f%% | %.2f arcmin, %.2f%% | %s |\n",
                  LightName(c.light_level).c_str(), ExposureName(c.exposure).c_str(), ToString(c.camera).c_str(), c.color.x(),
                  c.color.y(), c.color.z(), c.measured,
                  c.frames, 100 * Share(c.direction_inside, c.measured), 100 * Share(c.range_inside, c.measured),
                  c.median_direction_arcmin, c.median_range_percent, Reasons(c).c_str());
    out += b;
  }
  return out;
}

std::string GridSummary(const std::vector<GridCell>& cells) {
  std::string out =
      "| light | exposure | measured | inside 3 sigma (direction, range) | median error (direction, range) | "
      "clearly visible: measured |\n|---|---|---|---|---|---|\n";
  std::vector<bool> done(cells.size(), false);
  char b[256];
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (done[i]) continue;
    GridCell sum = cells[i];
    sum.frames = sum.measured = sum.direction_inside = sum.range_inside = sum.visible = sum.visible_measured = 0;
    sum.direction_errors_arcmin.clear(), sum.range_errors_percent.clear();
    for (std::size_t j = i; j < cells.size(); ++j) {
      const GridCell& c = cells[j];
      if (c.light_level != sum.light_level || c.exposure.exposure_s != sum.exposure.exposure_s ||
          c.exposure.motion != sum.exposure.motion) {
        continue;
      }
      done[j] = true;
      sum.frames += c.frames, sum.measured += c.measured;
      sum.direction_inside += c.direction_inside, sum.range_inside += c.range_inside;
      sum.visible += c.visible, sum.visible_measured += c.visible_measured;
      sum.direction_errors_arcmin.insert(sum.direction_errors_arcmin.end(), c.direction_errors_arcmin.begin(),
                                         c.direction_errors_arcmin.end());
      sum.range_errors_percent.insert(sum.range_errors_percent.end(), c.range_errors_percent.begin(),
                                      c.range_errors_percent.end());
    }
    std::snprintf(b, sizeof b, "| %s | %s | %d of %d (%.0f%%) | %.1f%%, %.1f%% | %.2f arcmin, %.2f%% | %d of %d (%.0f%%) |\n",
                  LightName(sum.light_level).c_str(), ExposureName(sum.exposure).c_str(), sum.measured, sum.frames,
                  100 * Share(sum.measured, sum.frames), 100 * Share(sum.direction_inside, sum.measured),
                  100 * Share(sum.range_inside, sum.measured), Median(sum.direction_errors_arcmin),
                  Median(sum.range_errors_percent), sum.visible_measured, sum.visible,
                  100 * Share(sum.visible_measured, sum.visible));
    out += b;
  }
  return out;
}

}  // namespace eyecatch::sim
