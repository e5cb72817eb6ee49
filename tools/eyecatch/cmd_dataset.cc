// eyecatch dataset SCENE --trials N --out DIR [--format coco] [--camera foveated|pinhole] [--every K]

#include <cstdio>
#include <thread>

#include "core/choices.h"
#include "sim/dataset.h"
#include "tools/eyecatch/choice_option.h"
#include "tools/eyecatch/commands.h"
#include "tools/eyecatch/progress.h"
#include "tools/eyecatch/scene_args.h"

namespace eyecatch::tools {
namespace {

// The labels a dataset writes: labels.jsonl, or also COCO's annotations.json.
enum class LabelFormat { kJsonl, kCoco };

}  // namespace
}  // namespace eyecatch::tools

namespace eyecatch {
template <>
struct ChoiceNames<tools::LabelFormat> {
  static constexpr std::array<std::string_view, 2> kNames{"jsonl", "coco"};
};
}  // namespace eyecatch

namespace eyecatch::tools {

void AddDatasetCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    SceneArgs scene;
    int trials = 0, jobs = 0, every = 1;
    std::string out, shard;
    LabelFormat format = LabelFormat::kJsonl;
    CameraKind camera = CameraKind::kFoveated;  // when given
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("dataset", "eye-view frames with depth, object ids and exact labels");
  a->scene.Register(*cmd, true);
  cmd->add_option("--trials", a->trials, "trials (throws)")->required()->check(CLI::Range(1, 10000000));
  cmd->add_option("--out", a->out, "output directory")->required();
  AddChoice(*cmd, "--format", &a->format, "labels.jsonl only, or also COCO annotations.json")->default_str("jsonl");
  AddChoice(*cmd, "--camera", &a->camera, "eye camera model (default: the scene's)",
            {CameraKind::kFoveated, CameraKind::kPinhole});
  cmd->add_option("--every", a->every, "keep every k-th frame")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--jobs", a->jobs, "trials run in parallel (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_option("--shard", a->shard, "run the I-th of K slices");
  cmd->add_flag("--quiet", a->quiet, "no progress");
  cmd->callback([a, cmd, &exit_code] {
    std::vector<scenes::Override> extra;
    if (cmd->count("--camera")) extra.push_back({"eye.camera", ToString(a->camera)});
    const scenes::Scene base = a->scene.Load(extra);
    sim::DatasetOptions o;
    o.batch.out_dir = a->out;
    o.batch.trials = a->trials;
    o.batch.jobs = a->jobs > 0 ? a->jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (!a->shard.empty()) o.batch.shard = sim::Shard::Parse(a->shard, "argument --shard");
    o.every = a->every;
    o.coco = a->format == LabelFormat::kCoco;
    Progress progress("dataset");
    if (!a->quiet) o.batch.progress = [&](int done, int total) { progress.Update(done, total, "trials"); };
    sim::RunDataset(base, o);
    progress.Finish();
    std::printf("dataset: %d trials -> %s (labels.jsonl%s)\n", a->trials, a->out.c_str(),
                o.coco ? ", annotations.json" : "");
    exit_code = 0;
  });
}

}  // namespace eyecatch::tools
