#include "tools/eyecatch/scene_args.h"

#include "scenes/scene_loader.h"

namespace eyecatch::tools {

void SceneArgs::Register(CLI::App& command, bool scene_required) {
  auto* opt = command.add_option("scene", path, scene_required ? "scene file (YAML)" : "scene file (YAML); default: built in");
  if (scene_required) opt->required();
  command.add_option("--set", sets, "override a scene key: --set a.b.c=value (lists as [1,2,3])")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
}

scenes::Scene SceneArgs::Load(const std::vector<scenes::Override>& extra) const {
  std::vector<scenes::Override> overrides;
  for (const auto& s : sets) overrides.push_back(scenes::ParseOverride(s));
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return path.empty() ? scenes::DefaultScene(overrides) : scenes::LoadSceneFile(path, overrides);
}

}  // namespace eyecatch::tools
