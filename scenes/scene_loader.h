#pragma once
// Reading scenes. A scene is a YAML file in which every key is optional (the default is the one in
// scene.h), unknown keys are errors, values are type- and range-checked, and overrides from the command
// line (`--set a.b.c=value`, the value in YAML flow syntax such as [1,2,3]) are applied on top. All
// problems throw InputError naming file:line:column (or the --set argument) and the key.

#include <span>
#include <string>
#include <vector>

#include "scenes/scene.h"

namespace eyecatch::scenes {

struct Override {
  std::string key;    // dotted path, e.g. "perception.occlusions"
  std::string value;  // YAML text, e.g. "[[0.3, 0.6]]"
};

// Parses "key=value"; throws InputError("--set", ...) on bad syntax.
Override ParseOverride(const std::string& argument);

Scene LoadSceneFile(const std::string& path, std::span<const Override> overrides = {});
Scene LoadSceneText(const std::string& yaml, const std::string& source, std::span<const Override> overrides = {});
// The built-in default scene: the text of scenes/default.yaml compiled into the program.
Scene DefaultScene(std::span<const Override> overrides = {});
const std::string& DefaultSceneText();

// One line per key: path, type and range, default, documentation.
std::string DescribeKeys();
// The fully resolved scene as YAML (yaml-cpp's emitter, so any text reads back as it was): every key,
// with derived values written as comments, so that it loads back to the same scene. It is what a
// trial ran.
std::string ToYaml(const Scene& scene);

}  // namespace eyecatch::scenes
