#include "sim/frame_label.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/rotation.h"
#include "core/units.h"

namespace eyecatch::sim {

Eigen::Vector4d ConePixelBox(const CameraModel& camera, const Eigen::Vector3d& axis_E, double rho) {
  const Eigen::Vector3d d = axis_E.normalized();
  const double cos_rho = std::cos(rho);
  // Search the limb's projection grown by two pixels; the whole image when part of the limb is off it.
  int x0 = 0, y0 = 0, x1 = camera.width() - 1, y1 = camera.height() - 1;
  const Eigen::Vector3d a = (std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).cross(d).normalized();
  const Eigen::Vector3d b = d.cross(a);
  double u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY, v1 = -INFINITY;
  bool whole = true;
  for (int k = 0; k < 64 && whole; ++k) {
    const double phi = 2 * kPi * k / 64;
    const auto uv = camera.RayToPixel(cos_rho * d + std::sin(rho) * (std::cos(phi) * a + std::sin(phi) * b));
    if (!uv) whole = false;
    else u0 = std::min(u0, uv->x()), v0 = std::min(v0, uv->y()), u1 = std::max(u1, uv->x()), v1 = std::max(v1, uv->y());
  }
  if (whole && rho < kPi / 4) {
    x0 = std::max(x0, static_cast<int>(std::floor(u0)) - 2), y0 = std::max(y0, static_cast<int>(std::floor(v0)) - 2);
    x1 = std::min(x1, static_cast<int>(std::ceil(u1)) + 2), y1 = std::min(y1, static_cast<int>(std::ceil(v1)) + 2);
  }
  double bx0 = INFINITY, by0 = INFINITY, bx1 = -INFINITY, by1 = -INFINITY;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d uv(x, y);
      if (!camera.IsValidPixel(uv) || camera.PixelToRay(uv).dot(d) < cos_rho) continue;
      bx0 = std::min<double>(bx0, x), by0 = std::min<double>(by0, y), bx1 = std::max<double>(bx1, x), by1 = std::max<double>(by1, y);
    }
  }
  if (!std::isfinite(bx0)) return Eigen::Vector4d::Zero();
  return {bx0 - 0.5, by0 - 0.5, bx1 + 0.5, by1 + 0.5};
}

std::vector<std::uint32_t> MaskRle(const Image<std::uint32_t>& ids, std::uint32_t id) {
  std::vector<std::uint32_t> counts;
  bool inside = false;
  std::uint32_t run = 0;
  for (int x = 0; x < ids.width(); ++x) {
    for (int y = 0; y < ids.height(); ++y) {
      if ((ids.at(x, y) == id) != inside) {
        counts.push_back(run);
        inside = !inside, run = 0;
      }
      ++run;
    }
  }
  counts.push_back(run);
  return counts;
}

FrameLabel LabelFrame(const CameraModel& camera, const Eigen::Isometry3d& X_WE, const Eigen::Vector3d& p_WBall,
                      double radius_m, const Image<std::uint32_t>& ids, const ImageF& depth, std::uint32_t ball_id) {
  FrameLabel l;
  const Eigen::Vector3d p_E = X_WE.inverse() * p_WBall;
  l.depth_m = p_E.norm();
  const Eigen::Vector3d d = p_E / l.depth_m;
  l.eccentricity_deg = RadToDeg(AngleBetween(d, Eigen::Vector3d::UnitX()));
  const double rho = std::asin(std::min(1.0, radius_m / l.depth_m));
  if (const auto uv = camera.RayToPixel(d)) {
    l.in_image = true;
    l.centre_px = *uv;
  }
  // The limb: rays at angle rho around d.
  const Eigen::Vector3d a = (std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).cross(d).normalized();
  const Eigen::Vector3d b = d.cross(a);
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY, sum_r = 0;
  int n = 0;
  constexpr int kLimb = 64;
  for (int k = 0; k < kLimb; ++k) {
    const double phi = 2 * kPi * k / kLimb;
    const Eigen::Vector3d ray = std::cos(rho) * d + std::sin(rho) * (std::cos(phi) * a + std::sin(phi) * b);
    const auto uv = camera.RayToPixel(ray);
    if (!uv) continue;
    x0 = std::min(x0, uv->x()), y0 = std::min(y0, uv->y()), x1 = std::max(x1, uv->x()), y1 = std::max(y1, uv->y());
    if (l.in_image) sum_r += (*uv - l.centre_px).norm(), ++n;
  }
  if (n > 0) l.radius_px = sum_r / n;
  if (std::isfinite(x0)) l.amodal_box = {x0 - 0.5, y0 - 0.5, x1 + 0.5, y1 + 0.5};
  // Visible pixels: the id AOV over the amodal box (grown by a pixel), against the cone's pixels.
  if (std::isfinite(x0) && !ids.empty()) {
    const int ix0 = std::max(0, static_cast<int>(std::floor(x0)) - 1), iy0 = std::max(0, static_cast<int>(std::floor(y0)) - 1);
    const int ix1 = std::min(ids.width() - 1, static_cast<int>(std::ceil(x1)) + 1);
    const int iy1 = std::min(ids.height() - 1, static_cast<int>(std::ceil(y1)) + 1);
    int inside = 0;
    double vx0 = INFINITY, vy0 = INFINITY, vx1 = -INFINITY, vy1 = -INFINITY;
    const double cos_rho = std::cos(rho);
    for (int y = iy0; y <= iy1; ++y) {
      for (int x = ix0; x <= ix1; ++x) {
        if (!camera.IsValidPixel({double(x), double(y)})) continue;
        if (camera.PixelToRay({double(x), double(y)}).dot(d) >= cos_rho) ++inside;
        if (ids.at(x, y) == ball_id) {
          ++l.visible_px;
          vx0 = std::min<double>(vx0, x), vy0 = std::min<double>(vy0, y), vx1 = std::max<double>(vx1, x),
          vy1 = std::max<double>(vy1, y);
        }
      }
    }
    if (l.visible_px > 0) l.visible_box = {vx0 - 0.5, vy0 - 0.5, vx1 + 0.5, vy1 + 0.5};
    l.visible_fraction = inside > 0 ? std::min(1.0, static_cast<double>(l.visible_px) / inside) : 0.0;
  }
  if (!ids.empty()) l.mask_rle = MaskRle(ids, ball_id), l.mask_height = ids.height(), l.mask_width = ids.width();
  // The centre's pixel: the ball's, or beyond the ball's near side (a ball smaller than a pixel missed
  // by the pixel's centre ray) is visible; anything nearer hides it.
  if (l.in_image && !ids.empty()) {
    const int x = std::clamp(static_cast<int>(std::lround(l.centre_px.x())), 0, ids.width() - 1);
    const int y = std::clamp(static_cast<int>(std::lround(l.centre_px.y())), 0, ids.height() - 1);
    const bool nearer = depth.empty() || depth.at(x, y) < l.depth_m - radius_m;
    l.centre_visibility = ids.at(x, y) == ball_id || !nearer ? 2 : 1;
  } else if (l.in_image) {
    l.centre_visibility = 2;  // no AOV to tell
  }
  return l;
}

namespace {
nlohmann::ordered_json Vec(std::initializer_list<double> v) { return nlohmann::ordered_json(std::vector<double>(v)); }
}  // namespace

std::string LabelJsonLine(const FrameLabel& l, const FrameMetadata& m, const Eigen::Vector3d& p, const std::string& stem,
                          const std::string& eye) {
  nlohmann::ordered_json j;
  j["image"] = stem + ".png";
  j["depth"] = stem + "_depth.exr";
  j["ids"] = stem + "_ids.exr";
  j["frame"] = m.frame;
  j["t_s"] = m.t_s;
  j["ball"] = {{"in_image", l.in_image},
               {"centre_px", Vec({l.centre_px.x(), l.centre_px.y()})},
               {"radius_px", l.radius_px},
               {"bbox_amodal", Vec({l.amodal_box[0], l.amodal_box[1], l.amodal_box[2], l.amodal_box[3]})},
               {"bbox_visible", Vec({l.visible_box[0], l.visible_box[1], l.visible_box[2], l.visible_box[3]})},
               {"visible_px", l.visible_px},
               {"visible_fraction", l.visible_fraction},
               {"depth_m", l.depth_m},
               {"eccentricity_deg", l.eccentricity_deg},
               {"centre_visibility", l.centre_visibility},
               {"mask_rle", {{"counts", l.mask_rle}, {"size", {l.mask_height, l.mask_width}}}},
               {"p_W", Vec({p.x(), p.y(), p.z()})}};
  j["camera"] = m.camera.ToString();
  j["X_WE"] = PoseToString(m.X_WE);
  j["exposure_s"] = m.exposure_s;
  if (m.X_WE_open) j["X_WE_open"] = PoseToString(*m.X_WE_open);
  j["seed"] = m.seed;
  if (!eye.empty()) j["eye"] = eye;
  return j.dump() + "\n";
}

}  // namespace eyecatch::sim
