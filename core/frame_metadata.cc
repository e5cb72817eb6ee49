#include "core/frame_metadata.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/parse_number.h"

namespace eyecatch {
namespace {
std::string Num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}
const std::string* Find(const Attributes& a, const std::string& name) {
  for (const auto& [k, v] : a) {
    if (k == name) return &v;
  }
  return nullptr;
}
double ParseNumber(const std::string& text, const std::string& where, const std::string& key) {
  const std::optional<double> x = ParseDouble(text);
  if (!x || !std::isfinite(*x)) throw InputError(where, key, "not a finite number: '" + text + "'");
  return *x;
}
}  // namespace

std::string PoseToString(const Eigen::Isometry3d& X) {
  std::string s;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) s += (s.empty() ? "" : " ") + Num(X.matrix()(r, c));
  }
  return s;
}

Eigen::Isometry3d PoseFromString(const std::string& text, const std::string& where, const std::string& key) {
  std::istringstream in(text);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      std::string item;
      if (!(in >> item)) throw InputError(where, key, "expected 12 numbers (a 3x4 pose)");
      X.matrix()(r, c) = ParseNumber(item, where, key);
    }
  }
  std::string extra;
  if (in >> extra) throw InputError(where, key, "expected 12 numbers (a 3x4 pose)");
  const Eigen::Matrix3d R = X.linear();
  if (!((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0)) {
    throw InputError(where, key, "the 3x3 part is not a rotation");
  }
  return X;
}

Attributes FrameMetadata::ToAttributes() const {
  Attributes a = {{"eyecatch:camera", camera.ToString()},
                  {"eyecatch:X_WE", PoseToString(X_WE)},
                  {"eyecatch:t_s", Num(t_s)},
                  {"eyecatch:exposure_s", Num(exposure_s)}};
  if (X_WE_open) a.push_back({"eyecatch:X_WE_open", PoseToString(*X_WE_open)});
  a.insert(a.end(), {{"eyecatch:seed", std::to_string(seed)},
                     {"eyecatch:frame", std::to_string(frame)},
                     {"eyecatch:embree_isa", embree_isa}});
  if (light_level > 0) {
    a.insert(a.end(), {{"eyecatch:light_level", Num(light_level)}, {"eyecatch:read_noise_e", Num(read_noise_e)}});
  }
  return a;
}

FrameMetadata FrameMetadata::FromAttributes(const Attributes& a, const std::string& where) {
  FrameMetadata m;
  const std::string* camera = Find(a, "eyecatch:camera");
  if (!camera) throw InputError(where, "eyecatch:camera", "the image carries no camera model (pass one as a flag)");
  try {
    m.camera = CameraDescription::Parse(*camera);
  } catch (const InputError& e) {
    throw InputError(where, "eyecatch:camera", e.what());
  }
  const std::string* pose = Find(a, "eyecatch:X_WE");
  if (!pose) throw InputError(where, "eyecatch:X_WE", "the image carries no eye pose");
  m.X_WE = PoseFromString(*pose, where, "eyecatch:X_WE");
  if (const auto* t = Find(a, "eyecatch:t_s")) m.t_s = ParseNumber(*t, where, "eyecatch:t_s");
  if (const auto* t = Find(a, "eyecatch:exposure_s")) m.exposure_s = ParseNumber(*t, where, "eyecatch:exposure_s");
  if (m.exposure_s < 0) throw InputError(where, "eyecatch:exposure_s", "must be >= 0");
  if (const auto* t = Find(a, "eyecatch:X_WE_open")) m.X_WE_open = PoseFromString(*t, where, "eyecatch:X_WE_open");
  if (const auto* t = Find(a, "eyecatch:seed")) m.seed = std::strtoull(t->c_str(), nullptr, 10);
  if (const auto* t = Find(a, "eyecatch:frame")) m.frame = std::strtoull(t->c_str(), nullptr, 10);
  if (const auto* t = Find(a, "eyecatch:embree_isa")) m.embree_isa = *t;
  if (const auto* t = Find(a, "eyecatch:light_level")) m.light_level = ParseNumber(*t, where, "eyecatch:light_level");
  if (m.light_level < 0) throw InputError(where, "eyecatch:light_level", "must be >= 0");
  if (const auto* t = Find(a, "eyecatch:read_noise_e")) m.read_noise_e = ParseNumber(*t, where, "eyecatch:read_noise_e");
  if (m.read_noise_e < 0) throw InputError(where, "eyecatch:read_noise_e", "must be >= 0");
  return m;
}

}  // namespace eyecatch
