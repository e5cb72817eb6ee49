// eyecatch keys [SCENE] [--set k=v]...: the scene keys, or the resolved scene.

#include <cstdio>

#include "scenes/scene_loader.h"
#include "tools/eyecatch/commands.h"
#include "tools/eyecatch/scene_args.h"

namespace eyecatch::tools {

void AddKeysCommand(CLI::App& app, ExitCode& exit_code) {
  auto args = std::make_shared<SceneArgs>();
  CLI::App* cmd = app.add_subcommand("keys", "list the scene keys; with a scene (or --set), print it resolved");
  args->Register(*cmd, false);
  cmd->callback([args, &exit_code] {
    if (args->path.empty() && args->sets.empty()) {
      std::fputs(scenes::DescribeKeys().c_str(), stdout);
    } else {
      std::fputs(scenes::ToYaml(args->Load()).c_str(), stdout);
    }
    exit_code = 0;
  });
}

}  // namespace eyecatch::tools
