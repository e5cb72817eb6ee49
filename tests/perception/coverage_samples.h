#pragma once
// The coverage fits' tests (cap_fit_test.cc, swept_cap_fit_test.cc): a camera's pixel as a
// CoverageSample, and the samples of the pixels around a centre that a test keeps, with the exact
// coverage it gives them.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/camera_model.h"
#include "core/foveated_camera.h"
#include "core/pinhole_camera.h"
#include "core/rotation.h"
#include "core/units.h"
#include "perception/cap_fit.h"

namespace eyecatch::perception::testing {

// Pixel (x, y) with coverage alpha, measured (edge).
inline CoverageSample SampleAt(const CameraModel& camera, int x, int y, float alpha) {
  const Eigen::Vector2d uv(x, y);
  const Eigen::Vector3d du = camera.PixelToRay(uv + Eigen::Vector2d(0.5, 0)) - camera.PixelToRay(uv - Eigen::Vector2d(0.5, 0));
  const Eigen::Vector3d dv = camera.PixelToRay(uv + Eigen::Vector2d(0, 0.5)) - camera.PixelToRay(uv - Eigen::Vector2d(0, 0.5));
  CoverageSample s;
  s.ray = camera.PixelToRay(uv).cast<float>();
  s.d_du = du.cast<float>();
  s.d_dv = dv.cast<float>();
  s.solid_angle = static_cast<float>(du.cross(dv).norm());
  s.alpha = alpha;
  s.edge = true;
  s.reach = static_cast<float>(du.norm() + dv.norm());
  return s;
}

struct Samples {
  std::vector<CoverageSample> samples;
  std::vector<double> exact;
};

// Every pixel of the image within `reach` pixels (a square) of `centre` whose centre ray `keep`s
// (keep(x, y, ray)), with the coverage exact(x, y).
template <class Keep, class Exact>
Samples Collect(const CameraModel& camera, const Eigen::Vector2d& centre, int reach, Keep keep, Exact exact) {
  Samples s;
  for (int y = static_cast<int>(centre.y()) - reach; y <= static_cast<int>(centre.y()) + reach; ++y) {
    for (int x = static_cast<int>(centre.x()) - reach; x <= static_cast<int>(centre.x()) + reach; ++x) {
      if (x < 0 || y < 0 || x >= camera.width() || y >= camera.height()) continue;
      if (!keep(x, y, camera.PixelToRay({double(x), double(y)}))) continue;
      const double a = exact(x, y);
      s.samples.push_back(SampleAt(camera, x, y, static_cast<float>(a)));
      s.exact.push_back(a);
    }
  }
  return s;
}

// The cameras of the tests: a pinhole, and the foveated retina looked at 30 degrees out (pixels 3x
// longer radially than across).
struct Case {
  std::string name;
  std::shared_ptr<CameraModel> camera;
  Eigen::Vector3d axis;
};
inline std::vector<Case> Cases() {
  auto pin = std::make_shared<PinholeCamera>(PinholeCamera::FromFieldOfView(96, 96, DegToRad(40)));
  auto fov = std::make_shared<FoveatedCamera>(FoveatedCamera::FromFieldOfView(128, 128, DegToRad(90), DegToRad(2.5)));
  return {{"pinhole", pin, DirectionFromAzEl(DegToRad(2.1), DegToRad(-3.3))},
          {"foveated_30deg", fov, DirectionFromAzEl(DegToRad(21.3), DegToRad(21.7))}};
}

}  // namespace eyecatch::perception::testing
