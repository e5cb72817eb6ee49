// eyecatch perception-grid [SCENE] [--set k=v]... [--frames N] [--size PX] [--seed S] [--light L,...] [--out DIR]: the
// perception test set (sim/perception_grid.h): light x exposure x camera x ball, each cell's measured
// share, share inside 3 sigma and median errors. Prints the summary by light and exposure (the
// README's table); with --out, DIR/grid.md holds the summary and every cell, DIR/grid.csv the cells and
// DIR/frames.csv every frame (its draw, the verdict and its errors in its own sigmas).

#include <cstdio>
#include <filesystem>

#include "sim/atomic_file.h"
#include "sim/perception_grid.h"
#include "tools/eyecatch/commands.h"
#include "tools/eyecatch/progress.h"
#include "tools/eyecatch/scene_args.h"

namespace eyecatch::tools {

void AddPerceptionGridCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    SceneArgs scene;
    int frames = 16, size = 128;
    std::uint64_t seed = 1;
    std::string out;
    std::vector<double> light;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("perception-grid", "the perception test set: light x exposure x camera");
  a->scene.Register(*cmd, false);
  cmd->add_option("--frames", a->frames, "frames per cell (16)")->check(CLI::Range(1, 100000));
  cmd->add_option("--size", a->size, "eye image size in pixels (128)")->check(CLI::Range(16, 4096));
  cmd->add_option("--seed", a->seed, "seed of the draws (1)");
  cmd->add_option("--light", a->light, "light levels, photo-electrons at white (0: no sensor noise; default 0,100,40,20)")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--out", a->out, "write grid.md, grid.csv and frames.csv here");
  cmd->add_flag("--quiet", a->quiet, "no progress");
  cmd->callback([a, &exit_code] {
    sim::PerceptionGridOptions o;
    o.frames_per_cell = a->frames;
    o.image_size = a->size;
    o.seed = a->seed;
    if (!a->light.empty()) o.light_levels = a->light;
    const scenes::Scene scene = a->scene.Load();
    o.colors[0] = scene.ball.color;
    Progress progress("perception-grid");
    if (!a->quiet) o.progress = [&](int done, int total) { progress.Update(done, total, "cells"); };
    const std::vector<sim::GridCell> cells = sim::RunPerceptionGrid(scene, o);
    progress.Finish();
    const std::string summary = sim::GridSummary(cells);
    if (!a->out.empty()) {
      sim::EnsureDirectory(a->out);
      sim::WriteFileAtomic((std::filesystem::path(a->out) / "grid.md").string(),
                           summary + "\n" + sim::GridMarkdown(cells));
      sim::WriteFileAtomic((std::filesystem::path(a->out) / "grid.csv").string(), sim::GridCsv(cells));
      sim::WriteFileAtomic((std::filesystem::path(a->out) / "frames.csv").string(), sim::GridFramesCsv(cells));
    }
    std::fputs(summary.c_str(), stdout);
    exit_code = 0;
  });
}

}  // namespace eyecatch::tools
