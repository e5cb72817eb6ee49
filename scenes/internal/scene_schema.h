#pragma once
// The table of scene keys: for each leaf key its type, range, documentation, how to bind a YAML node
// to the Scene field and how to write the field back. Private to scenes/ (it speaks yaml-cpp).

#include <functional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "scenes/scene.h"

namespace eyecatch::scenes::internal {

// Where nodes come from: a file (positions from the nodes' marks) or a --set argument.
struct Source {
  std::string name;          // file path, or the whole "--set key=value" argument
  bool is_override = false;
};

// "file:line:column" of a node (1-based), or the --set argument.
std::string WhereOf(const YAML::Node& node, const Source& source);

struct KeyEntry {
  std::string path;   // "ball.radius_m"
  std::string type;   // "number in (0, 1]" and the like, for docs and messages
  std::string doc;
  // Binds `node` to the field; throws InputError(WhereOf(node), path, ...) on a bad value.
  std::function<void(Scene&, const YAML::Node& node, const Source& source)> bind;
  // Writes the field's value (flow style for lists and maps; null for an unset optional).
  std::function<void(YAML::Emitter&, const Scene&)> emit;
};

// The emitter settings every scene writer uses (null as `null`).
void ConfigureEmitter(YAML::Emitter& out);
// The field as YAML flow text, e.g. "[5, 0.2, 1.4]", "\"default\"", "null".
std::string Show(const KeyEntry& entry, const Scene& scene);

const std::vector<KeyEntry>& SceneKeys();
const KeyEntry* FindKey(const std::string& path);
bool IsSection(const std::string& path);  // a proper prefix of some key ("ball", "ball.launch")

}  // namespace eyecatch::scenes::internal
