#include "scenes/internal/scene_schema.h"

#include <set>
#include <string>

#include "core/check.h"

namespace eyecatch::scenes::internal {

const KeyEntry* FindKey(const std::string& path) {
  for (const auto& e : SceneKeys()) {
    if (e.path == path) return &e;
  }
  return nullptr;
}

bool IsSection(const std::string& path) {
  static const std::set<std::string> sections = [] {
    std::set<std::string> s;
    for (const auto& e : SceneKeys()) {
      for (std::size_t dot = e.path.find('.'); dot != std::string::npos; dot = e.path.find('.', dot + 1)) {
        s.insert(e.path.substr(0, dot));
      }
    }
    return s;
  }();
  return sections.count(path) > 0;
}

void ConfigureEmitter(YAML::Emitter& out) { out.SetNullFormat(YAML::LowerNull); }

std::string Show(const KeyEntry& entry, const Scene& scene) {
  YAML::Emitter out;
  ConfigureEmitter(out);
  entry.emit(out, scene);
  EYECATCH_CHECK(out.good(), "cannot write " + entry.path + " as YAML: " + out.GetLastError());
  return out.c_str();
}

std::string WhereOf(const YAML::Node& node, const Source& source) {
  if (source.is_override) return source.name;
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return source.name;
  return source.name + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

}  // namespace eyecatch::scenes::internal
