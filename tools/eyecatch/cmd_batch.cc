// eyecatch batch | verify | merge: randomized trials at scale, resumable, shardable.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "core/error.h"
#include "sim/batch.h"
#include "sim/read_file.h"
#include "tools/eyecatch/commands.h"
#include "tools/eyecatch/plots.h"
#include "tools/eyecatch/progress.h"
#include "tools/eyecatch/scene_args.h"

namespace eyecatch::tools {
namespace {

namespace fs = std::filesystem;

// --shard, else Slurm's array task variables, else the whole batch.
sim::Shard ShardFrom(const std::string& flag) {
  if (!flag.empty()) return sim::Shard::Parse(flag, "argument --shard");
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (id && count && *id && *count) {
    return sim::Shard::Parse(std::string(id) + "/" + count, "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT");
  }
  return {};
}

// --vary: a YAML file, or inline YAML, with keys of the scene's vary section.
scenes::Override VaryOverride(const std::string& spec) {
  std::string text = spec;
  if (fs::is_regular_file(spec)) {
    text = sim::ReadFileText(spec);
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(spec, "vary", "empty variation file");
  }
  return {"vary", text};
}

int DefaultJobs() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

}  // namespace

void AddBatchCommands(CLI::App& app, ExitCode& exit_code) {
  struct BatchArgs {
    SceneArgs scene;
    int trials = 0;
    int jobs = 0;
    std::string out, shard, vary;
    bool frames = false, quiet = false, no_plots = false;
  };
  auto b = std::make_shared<BatchArgs>();
  CLI::App* batch = app.add_subcommand("batch", "run N randomized trials (resumable; --shard for clusters)");
  b->scene.Register(*batch, true);
  batch->add_option("--trials", b->trials, "number of trials")->required()->check(CLI::Range(1, 10000000));
  batch->add_option("--out", b->out, "output directory")->required();
  batch->add_option("--jobs", b->jobs, "trials run in parallel, one thread each (default: all cores)")
      ->check(CLI::Range(1, 1024));
  batch->add_option("--shard", b->shard, "run the I-th of K slices (default: SLURM_ARRAY_TASK_ID/COUNT, else all)");
  batch->add_option("--vary", b->vary, "variation ranges: a YAML file or inline YAML of vary.* keys");
  batch->add_flag("--frames", b->frames, "also write every trial's eye frames");
  batch->add_flag("--no-plots", b->no_plots, "skip the report plots");
  batch->add_flag("--quiet", b->quiet, "no progress");
  batch->callback([b, &exit_code] {
    std::vector<scenes::Override> extra;
    if (!b->vary.empty()) extra.push_back(VaryOverride(b->vary));
    const scenes::Scene base = b->scene.Load(extra);
    sim::BatchOptions o;
    o.out_dir = b->out;
    o.trials = b->trials;
    o.jobs = b->jobs > 0 ? b->jobs : DefaultJobs();
    o.shard = ShardFrom(b->shard);
    o.eye_frames = b->frames;
    Progress progress("batch " + o.shard.ToString());
    if (!b->quiet) o.progress = [&](int done, int total) { progress.Update(done, total, "trials"); };
    const sim::BatchResult r = sim::RunBatch(base, o);
    progress.Finish();
    if (!b->no_plots) RunPlotScript("plot_batch.py", {b->out});
    std::printf("batch %s: %d trials run, %d already done -> %s (report.md, summary.csv, manifest.json)\n",
                o.shard.ToString().c_str(), r.ran, r.skipped, b->out.c_str());
    exit_code = 0;
  });

  auto verify_dir = std::make_shared<std::string>();
  CLI::App* verify = app.add_subcommand("verify", "re-hash a batch's files against its manifest");
  verify->add_option("dir", *verify_dir, "batch directory")->required();
  verify->callback([verify_dir, &exit_code] {
    std::vector<std::string> problems;
    int files = 0;
    const bool ok = sim::VerifyBatch(*verify_dir, &problems, &files);
    for (const auto& p : problems) std::printf("%s\n", p.c_str());
    std::printf("%s: %d files checked, %zu problems\n", ok ? "ok" : "FAILED", files, problems.size());
    exit_code = ok ? 0 : 1;
  });

  struct MergeArgs {
    std::vector<std::string> shards;
    std::string out;
  };
  auto m = std::make_shared<MergeArgs>();
  CLI::App* merge = app.add_subcommand("merge", "join shard directories into one batch");
  merge->add_option("shards", m->shards, "shard directories")->required();
  merge->add_option("--out", m->out, "merged batch directory")->required();
  merge->callback([m, &exit_code] {
    sim::MergeBatches(m->shards, m->out);
    std::printf("merged %zu shards -> %s\n", m->shards.size(), m->out.c_str());
    exit_code = 0;
  });
}

}  // namespace eyecatch::tools
