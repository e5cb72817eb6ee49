#include "sim/batch.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "scenes/scene_loader.h"
#include "scenes/trial_variation.h"
#include "sim/atomic_file.h"
#include "sim/internal/batch_layout.h"
#include "sim/internal/batch_report.h"
#include "sim/build_info.h"
#include "sim/read_file.h"
#include "sim/sha256.h"
#include "sim/trial_runner.h"

namespace eyecatch::sim {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

Shard Shard::Parse(const std::string& text, const std::string& where) {
  Shard s;
  char slash = 0, extra = 0;
  std::istringstream in(text);
  if (!(in >> s.index >> slash >> s.count) || slash != '/' || (in >> extra) || s.count < 1 || s.index < 0 ||
      s.index >= s.count) {
    throw InputError(where, "", "expected I/K with 0 <= I < K (e.g. 2/8), got '" + text + "'");
  }
  return s;
}

namespace {

using internal::TrialName;

// What makes two runs the same batch: the scene, the trial count, the shard and what each trial writes
// (eye frames; a dataset's frames every K ticks), so a resume never mixes outputs of another kind.
ordered_json Identity(const scenes::Scene& base, const BatchOptions& o) {
  ordered_json j;
  j["scene"] = base.name;
  j["scene_sha256"] = Sha256Hex(scenes::ToYaml(base));
  j["trials"] = o.trials;
  j["shard"] = o.shard.ToString();
  j["eye_frames"] = o.eye_frames;
  if (o.dataset) j["dataset_every"] = o.dataset_every;
  return j;
}

// The base scene as the batch stores it: with the outputs a batch writes per trial.
scenes::Scene TrialScene(const scenes::Scene& base, int i, bool eye_frames) {
  scenes::Scene s = scenes::VaryScene(base, static_cast<std::uint64_t>(i));
  s.output.eye_frames = eye_frames;
  s.output.video = false;
  s.output.plots = false;
  return s;
}

// The batch's identity in dir/batch.json, written on a first run, checked on a resumed one; the
// leftovers of an interrupted run removed.
void OpenBatchDirectory(const fs::path& dir, const ordered_json& identity) {
  const fs::path trials_dir = dir / "trials";
  EnsureDirectory(trials_dir.string());
  const fs::path id_path = dir / "batch.json";
  if (fs::exists(id_path)) {
    if (ReadJsonFile(id_path) != identity) {
      throw InputError(dir.string(), "",
                       "holds a different batch (scene, trial count, shard or outputs differ): use another --out");
    }
  } else {
    WriteFileAtomic(id_path.string(), identity.dump(2) + "\n");
  }
  for (const auto& e : fs::directory_iterator(trials_dir)) {
    if (e.path().filename().string().find(".partial") != std::string::npos) fs::remove_all(e.path());
  }
}

// Trial i into trials/, written under a temporary name and renamed into place when whole.
void RunBatchTrial(const scenes::Scene& base, const BatchOptions& o, const fs::path& trials_dir, int i) {
  tbb::task_arena single(1);  // one thread per trial: parallelism is across trials
  const fs::path partial = trials_dir / ("." + TrialName(i) + ".partial");
  fs::remove_all(partial);
  RunOptions run;
  run.out_dir = partial.string();
  run.timing_in_trial_json = false;
  run.dataset = o.dataset;
  run.dataset_every = o.dataset_every;
  run.writer_queue = o.writer_queue;
  run.compression = o.compression;
  single.execute([&] { RunTrial(TrialScene(base, i, o.eye_frames), run); });
  fs::rename(partial, trials_dir / TrialName(i));
}

}  // namespace

BatchResult RunBatch(const scenes::Scene& base, const BatchOptions& o) {
  if (o.trials < 1) throw InputError("argument --trials", "", "must be at least 1");
  if (o.jobs < 1) throw InputError("argument --jobs", "", "must be at least 1");
  const int begin = o.shard.Begin(o.trials), end = o.shard.End(o.trials), total = end - begin;
  // Every trial's scene is checked before anything is written (a drawn throw may be impossible).
  for (int i = begin; i < end; ++i) TrialScene(base, i, o.eye_frames);
  const fs::path dir(o.out_dir), trials_dir = dir / "trials";
  OpenBatchDirectory(dir, Identity(base, o));
  std::vector<int> todo;
  BatchResult result;
  for (int i = begin; i < end; ++i) {
    if (fs::exists(trials_dir / TrialName(i) / "trial.json")) {
      ++result.skipped;
    } else {
      todo.push_back(i);
    }
  }
  std::atomic<int> next{0}, done{result.skipped};
  std::mutex mu;
  std::exception_ptr failure;
  if (o.progress) o.progress(done, total);
  auto worker = [&] {
    for (int k = next++; k < static_cast<int>(todo.size()); k = next++) {
      {
        std::lock_guard<std::mutex> lock(mu);
        if (failure) return;
      }
      try {
        RunBatchTrial(base, o, trials_dir, todo[k]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
        return;
      }
      const int d = ++done;
      std::lock_guard<std::mutex> lock(mu);
      if (o.progress) o.progress(d, total);
    }
  };
  std::vector<std::thread> pool;
  const int workers = std::min<int>(o.jobs, std::max<std::size_t>(1, todo.size()));
  for (int w = 0; w < workers; ++w) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  result.ran = static_cast<int>(todo.size());
  WriteBatchIndex(dir.string(), o.write_index);
  return result;
}

void WriteBatchIndex(const std::string& dir_text, const std::function<void(const std::string&)>& write_index) {
  const fs::path dir(dir_text), trials_dir = dir / "trials";
  const ordered_json identity = ReadJsonFile(dir / "batch.json");
  const int trials = identity.at("trials").get<int>();
  const Shard shard = Shard::Parse(identity.at("shard").get<std::string>(), (dir / "batch.json").string());
  const BuildInfo& build = GetBuildInfo();

  ordered_json manifest;
  manifest["eyecatch"] = {{"version", build.version}, {"build_type", build.build_type},
                          {"compiler", build.compiler}, {"flags", build.flags},
                          {"embree_isa", nullptr}, {"threads_per_trial", 1}};
  manifest["batch"] = identity;
  manifest["trials"] = ordered_json::array();
  std::vector<ordered_json> results;
  for (int i = shard.Begin(trials); i < shard.End(trials); ++i) {
    const fs::path t = trials_dir / TrialName(i);
    if (!fs::exists(t / "trial.json")) continue;
    const ordered_json trial = ReadJsonFile(t / "trial.json");
    if (manifest["eyecatch"]["embree_isa"].is_null()) manifest["eyecatch"]["embree_isa"] = trial.value("embree_isa", "");
    ordered_json files = ordered_json::object();
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(t)) {
      if (!e.is_regular_file()) continue;
      const std::string rel = fs::relative(e.path(), t).generic_string();
      if (!internal::IsUnhashedTrialFile(rel)) names.push_back(rel);
    }
    std::sort(names.begin(), names.end());
    for (const auto& n : names) files[n] = Sha256File((t / n).string());
    manifest["trials"].push_back({{"index", i}, {"seed", trial.at("seed")}, {"outcome", trial.at("outcome")},
                                  {"files", files}});
    results.push_back(BatchRow(trial, i));
  }
  const std::string summary = SummaryCsv(results);
  const std::string report = ReportMarkdown(identity, results);
  WriteFileAtomic((dir / "summary.csv").string(), summary);
  WriteFileAtomic((dir / "report.md").string(), report);
  if (write_index) write_index(dir.string());
  ordered_json files = ordered_json::object();
  for (const std::string_view name : internal::kIndexFiles) {
    const fs::path p = dir / name;
    if (fs::exists(p)) files[std::string(name)] = Sha256File(p.string());
  }
  manifest["files"] = files;
  WriteFileAtomic((dir / "manifest.json").string(), manifest.dump(2) + "\n");
}

void MergeBatches(const std::vector<std::string>& shard_dirs, const std::string& out_text) {
  if (shard_dirs.empty()) throw InputError("merge", "", "give at least one shard directory");
  ordered_json first;
  int trials = 0;
  std::vector<std::string> owner;  // shard directory of each trial
  for (const auto& d : shard_dirs) {
    const fs::path id = fs::path(d) / "batch.json";
    if (!fs::exists(id)) throw InputError(d, "", "not a batch directory (no batch.json)");
    ordered_json j = ReadJsonFile(id);
    const Shard shard = Shard::Parse(j.at("shard").get<std::string>(), id.string());
    j["shard"] = "0/1";  // in place: the merged identity keeps the key order of an unsharded run
    if (first.is_null()) {
      first = j;
      trials = j.at("trials").get<int>();
      owner.assign(trials, "");
    } else if (j != first) {
      throw InputError(d, "", "is a shard of another batch than " + shard_dirs.front() + " (scene, trial count or outputs differ)");
    }
    for (int i = shard.Begin(trials); i < shard.End(trials); ++i) {
      if (!fs::exists(fs::path(d) / "trials" / TrialName(i) / "trial.json")) continue;
      if (!owner[i].empty()) {
        throw InputError(d, "", "overlaps " + owner[i] + ": both hold trial " + std::to_string(i));
      }
      owner[i] = d;
    }
  }
  std::string gaps;
  for (int i = 0; i < trials; ++i) {
    if (owner[i].empty()) gaps += (gaps.empty() ? "" : ", ") + std::to_string(i);
  }
  if (!gaps.empty()) throw InputError("merge", "", "trials missing from every shard: " + gaps);

  const fs::path out(out_text);
  const ordered_json& identity = first;
  // Into an empty directory, or one holding (part of) this very merge: never over another batch.
  if (fs::exists(out / "batch.json") && ReadJsonFile(out / "batch.json") != identity) {
    throw InputError(out_text, "", "holds another batch: merge into a new --out");
  }
  if (!fs::exists(out / "batch.json") && fs::exists(out) && !fs::is_empty(out)) {
    throw InputError(out_text, "", "is not empty and holds no batch: merge into a new --out");
  }
  EnsureDirectory((out / "trials").string());
  WriteFileAtomic((out / "batch.json").string(), identity.dump(2) + "\n");
  for (int i = 0; i < trials; ++i) {
    const fs::path src = fs::path(owner[i]) / "trials" / TrialName(i), dst = out / "trials" / TrialName(i);
    if (fs::exists(dst / "trial.json")) continue;
    const fs::path partial = out / "trials" / ("." + TrialName(i) + ".partial");
    fs::remove_all(partial);
    fs::copy(src, partial, fs::copy_options::recursive);
    fs::rename(partial, dst);
  }
  WriteBatchIndex(out.string());
}

}  // namespace eyecatch::sim
