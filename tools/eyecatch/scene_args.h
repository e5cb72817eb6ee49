#pragma once
// The scene arguments shared by the commands: an optional scene file and --set overrides.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scenes/scene.h"
#include "scenes/scene_loader.h"

namespace eyecatch::tools {

struct SceneArgs {
  std::string path;                // empty: the built-in default scene
  std::vector<std::string> sets;   // "key=value"

  void Register(CLI::App& command, bool scene_required);
  // Throws InputError. `extra` overrides apply after the --set ones.
  scenes::Scene Load(const std::vector<scenes::Override>& extra = {}) const;
};

}  // namespace eyecatch::tools
