#include "core/camera_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "core/check.h"
#include "core/error.h"
#include "core/fisheye_camera.h"
#include "core/foveated_camera.h"
#include "core/parse_number.h"
#include "core/pinhole_camera.h"

namespace eyecatch {

double CameraDescription::Get(const std::string& name) const {
  for (const auto& [key, value] : params) {
    if (key == name) return value;
  }
  throw InputError("camera description", name, "missing parameter of a '" + eyecatch::ToString(model) + "' camera");
}

std::string CameraDescription::ToString() const {
  std::string s = eyecatch::ToString(model);
  char buf[64];
  for (const auto& [key, value] : params) {
    std::snprintf(buf, sizeof buf, "%.17g", value);  // round-trips doubles exactly
    s += " " + key + "=" + buf;
  }
  return s;
}

CameraDescription CameraDescription::Parse(const std::string& text) {
  CameraDescription d;
  std::istringstream in(text);
  std::string model;
  if (!(in >> model)) throw InputError("camera description", "", "is empty");
  const std::optional<CameraKind> kind = eyecatch::Parse<CameraKind>(model);
  if (!kind) {
    throw InputError("camera description", "model",
                     "unknown camera model '" + model + "' (" + ChoiceList<CameraKind>() + ")");
  }
  d.model = *kind;
  std::string item;
  while (in >> item) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("camera description", item, "expected name=value");
    }
    const std::string value = item.substr(eq + 1);
    const std::optional<double> x = ParseDouble(value);
    if (!x || !std::isfinite(*x)) {
      throw InputError("camera description", item.substr(0, eq), "not a finite number: '" + value + "'");
    }
    d.params.emplace_back(item.substr(0, eq), *x);
  }
  return d;
}

void CameraModel::PixelsToRays(std::span<const Eigen::Vector2d> uv, std::span<Eigen::Vector3d> dir_E) const {
  for (std::size_t i = 0; i < uv.size(); ++i) dir_E[i] = PixelToRay(uv[i]);
}

void CameraModel::PixelsToRaysSoA(std::span<const float> u, std::span<const float> v, std::span<float> x_E,
                                  std::span<float> y_E, std::span<float> z_E) const {
  for (std::size_t i = 0; i < u.size(); ++i) {
    const Eigen::Vector3d d = PixelToRay({u[i], v[i]});
    x_E[i] = static_cast<float>(d.x()), y_E[i] = static_cast<float>(d.y()), z_E[i] = static_cast<float>(d.z());
  }
}

void CameraModel::PixelSamplesToRaysSoA(int n, int samples, const float* cu, const float* cv, const float* ju,
                                        const float* jv, float* x_E, float* y_E, float* z_E) const {
  constexpr int kChunk = 256;
  float u[kChunk], v[kChunk];
  for (int j = 0; j < samples; ++j) {
    for (int i0 = 0; i0 < n; i0 += kChunk) {
      const int m = std::min(kChunk, n - i0), k0 = j * n + i0;
      for (int i = 0; i < m; ++i) {
        u[i] = cu[i0 + i] - 0.5f + ju[k0 + i];
        v[i] = cv[i0 + i] - 0.5f + jv[k0 + i];
      }
      const auto len = static_cast<std::size_t>(m);
      PixelsToRaysSoA({u, len}, {v, len}, {x_E + k0, len}, {y_E + k0, len}, {z_E + k0, len});
    }
  }
}

namespace {
int AsSize(const CameraDescription& d, const char* name) {
  const double x = d.Get(name);
  if (!(x >= 1 && x <= 16384 && x == std::floor(x))) {
    throw InputError("camera description", name, "must be an integer in [1, 16384]");
  }
  return static_cast<int>(x);
}
double AsPositive(const CameraDescription& d, const char* name) {
  const double x = d.Get(name);
  if (!(x > 0)) throw InputError("camera description", name, "must be > 0");
  return x;
}
}  // namespace

std::unique_ptr<CameraModel> MakeCamera(const CameraDescription& d) {
  switch (d.model) {
    case CameraKind::kFoveated:
      return std::make_unique<FoveatedCamera>(AsSize(d, "width"), AsSize(d, "height"), AsPositive(d, "mar0_rad"),
                                              AsPositive(d, "e2_rad"));
    case CameraKind::kPinhole:
      return std::make_unique<PinholeCamera>(AsSize(d, "width"), AsSize(d, "height"), AsPositive(d, "fx"),
                                             AsPositive(d, "fy"), d.Get("cx"), d.Get("cy"));
    case CameraKind::kFisheye:
      return std::make_unique<FisheyeCamera>(AsSize(d, "width"), AsSize(d, "height"), AsPositive(d, "fx"),
                                             AsPositive(d, "fy"), d.Get("cx"), d.Get("cy"));
  }
  EYECATCH_CHECK(false, "unknown camera kind");
  return nullptr;
}

}  // namespace eyecatch
