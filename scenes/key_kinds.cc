#include "scenes/internal/key_kinds.h"

#include <charconv>

#include "core/parse_number.h"

namespace eyecatch::scenes::internal {

// The shortest text that reads back as the same double.
std::string Num(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing (null)";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  return "'" + node.Scalar() + "'";
}

double ParseNumber(const YAML::Node& node, Src src, const std::string& key) {
  const std::string where = WhereOf(node, src);
  if (!node.IsScalar()) throw InputError(where, key, "expected a number, got " + Describe(node));
  const std::string& s = node.Scalar();
  for (const char* special : {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF", "-.inf", "-.Inf", "-.INF", "+.inf"}) {
    if (s == special) throw InputError(where, key, "must be finite, got " + Describe(node));
  }
  const std::optional<double> x = ParseDouble(s);
  if (!x) throw InputError(where, key, "expected a number, got " + Describe(node));
  if (!std::isfinite(*x)) throw InputError(where, key, "must be finite, got " + Describe(node));
  return *x;
}

Eigen::Vector3d ParseVec3(const YAML::Node& n, Src src, const std::string& path, const Range& range) {
  const std::string w = WhereOf(n, src);
  if (!n.IsSequence() || n.size() != 3) throw InputError(w, path, "expected a list of 3 numbers, got " + Describe(n));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    v[i] = ParseNumber(n[i], src, path);
    range.Check(v[i], WhereOf(n[i], src), path);
  }
  return v;
}

void EmitVec3(YAML::Emitter& out, const Eigen::Vector3d& v) {
  out << YAML::Flow << YAML::BeginSeq << Num(v.x()) << Num(v.y()) << Num(v.z()) << YAML::EndSeq;
}

}  // namespace eyecatch::scenes::internal
