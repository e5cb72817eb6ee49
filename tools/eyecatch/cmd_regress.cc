// eyecatch regress [--golden DIR] [--update] [--report DIR] [--set k=v]...: image-based regression of
// eyecatch itself (sim/regression.h).
// eyecatch regress --images DIR [--labels FILE] [--golden FILE] [--update]: a user's perception
// regression on a fixed image set, without rendering: the detector's output on every PNG under DIR
// (tools/eyecatch/stored_frames.h) against the results stored by an earlier --update (default
// DIR/eyecatch_regress.json), with the same detection tolerances; with labels (default
// DIR/labels.jsonl when present) the 3-sigma score of both runs is shown beside.

#include <cstdio>
#include <filesystem>
#include <map>

#include "core/error.h"
#include "sim/atomic_file.h"
#include "sim/read_file.h"
#include "sim/regression.h"
#include "tools/eyecatch/commands.h"
#include "tools/eyecatch/data_dir.h"
#include "tools/eyecatch/scene_args.h"
#include "tools/eyecatch/stored_frames.h"

namespace eyecatch::tools {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

struct RegressArgs {
  SceneArgs scene;
  sim::RegressOptions options;
  bool golden_given = false;
  std::string images, labels;
  bool quiet = false;
};

std::string ScoreText(const ordered_json& doc) {
  if (!doc.contains("score") || doc["score"]["scored"].get<int>() == 0) return "not scored";
  char buf[120];
  std::snprintf(buf, sizeof buf, "%d scored, %.3f / %.3f inside 3 sigma (direction / range)",
                doc["score"]["scored"].get<int>(), doc["score"]["inside_3sigma_direction"].get<double>(),
                doc["score"]["inside_3sigma_range"].get<double>());
  return buf;
}

int RunImages(const RegressArgs& a) {
  const fs::path dir(a.images);
  const std::string reference = a.golden_given ? a.options.golden_dir : (dir / "eyecatch_regress.json").string();
  StoredFramesOptions o;
  o.images = FindImages(a.images, "argument --images");
  o.labels = a.labels;
  if (o.labels.empty() && fs::exists(dir / "labels.jsonl")) o.labels = (dir / "labels.jsonl").string();
  o.quiet = a.quiet;
  ordered_json ref;
  if (!a.options.update) {  // a missing reference is bad input before any work
    ref = sim::ReadJsonFile(reference, "no stored results here (run eyecatch regress --images DIR --update)");
    if (!ref.contains("detections") || !ref["detections"].is_array()) {
      throw InputError(reference, "detections", "not a file written by eyecatch regress --images --update");
    }
  }
  ordered_json now = DetectStoredFrames(a.scene.Load(), o).doc;
  // Images are keyed by their path under DIR, so the set can move.
  for (auto& f : now["detections"]) f["image"] = fs::path(f["image"].get<std::string>()).lexically_relative(dir).generic_string();
  if (a.options.update) {
    sim::WriteFileAtomic(reference, now.dump(2) + "\n");
    std::printf("results of %zu images stored in %s (%s)\n", o.images.size(), reference.c_str(), ScoreText(now).c_str());
    return 0;
  }
  std::map<std::string, const ordered_json*> by_image;
  for (const auto& f : ref["detections"]) by_image[f.value("image", "")] = &f;
  std::vector<std::string> failures;
  for (const auto& f : now["detections"]) {
    const std::string image = f["image"];
    const auto it = by_image.find(image);
    if (it == by_image.end()) {
      failures.push_back(image + ": not in the stored results (a new image? run with --update)");
      continue;
    }
    if (const std::string why = sim::CompareDetections(f, *it->second, a.options); !why.empty()) {
      failures.push_back(image + ": " + why);
    }
    by_image.erase(it);
  }
  for (const auto& [image, f] : by_image) failures.push_back(image + ": in the stored results but not under " + a.images);
  for (const auto& f : failures) std::printf("FAILED %s\n", f.c_str());
  std::printf("%s: %zu images, %zu failures; now %s, stored %s\n", failures.empty() ? "ok" : "FAILED", o.images.size(),
              failures.size(), ScoreText(now).c_str(), ScoreText(ref).c_str());
  if (!failures.empty() && !a.options.report_dir.empty()) {
    sim::EnsureDirectory(a.options.report_dir);
    const std::string path = (fs::path(a.options.report_dir) / "detections.json").string();
    sim::WriteFileAtomic(path, now.dump(2) + "\n");
    std::printf("the new results: %s\n", path.c_str());
  }
  return failures.empty() ? 0 : 1;
}

int RunReferences(const RegressArgs& a) {
  const sim::RegressResult r = sim::RunRegression(a.scene.Load(), a.options);
  if (a.options.update) {
    std::printf("references written to %s: %d frames, %d trials\n", a.options.golden_dir.c_str(), r.frames, r.trials);
    return 0;
  }
  for (const auto& f : r.failures) std::printf("FAILED %s\n", f.c_str());
  std::printf("%s: %d frames, %d trials, %zu failures%s\n", r.ok() ? "ok" : "FAILED", r.frames, r.trials,
              r.failures.size(), r.ok() ? "" : (" (see " + a.options.report_dir + "/index.html)").c_str());
  return r.ok() ? 0 : 1;
}

}  // namespace

void AddRegressCommand(CLI::App& app, ExitCode& exit_code) {
  auto a = std::make_shared<RegressArgs>();
  a->options.golden_dir = DefaultGoldenDir().string();
  a->options.report_dir = "out/regress";
  CLI::App* cmd = app.add_subcommand(
      "regress", "render reference frames and run reference trials, or detect on a user's image set; compare with stored references");
  a->scene.Register(*cmd, false);
  cmd->add_option("--golden", a->options.golden_dir,
                  "reference directory (with --images: the stored results file, default DIR/eyecatch_regress.json)")
      ->capture_default_str();
  cmd->add_option("--images", a->images, "a directory of eye frames (PNG with eyecatch metadata) to run the detector on");
  cmd->add_option("--labels", a->labels, "with --images: truth to score against (default DIR/labels.jsonl if present)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--report", a->options.report_dir, "where a failure's images and index.html go")->capture_default_str();
  cmd->add_flag("--update", a->options.update, "rewrite the references deliberately");
  cmd->add_flag("--report-always", a->options.write_report_always, "write the report even when everything passes");
  cmd->add_flag("--quiet", a->quiet, "no progress");
  cmd->add_option("--fail", a->options.image.fail, "per-channel failure threshold (0..1)")->capture_default_str();
  cmd->add_option("--fail-percent", a->options.image.fail_percent, "allowed failing pixels (%)")->capture_default_str();
  cmd->add_option("--hard-fail", a->options.image.hard_fail, "fail if any channel differs by more")->capture_default_str();
  cmd->add_option("--detection-px", a->options.detection_px, "allowed move of a detected centre (pixels)")
      ->capture_default_str();
  cmd->add_option("--detection-rel", a->options.detection_rel, "allowed relative change of blob area and range")
      ->capture_default_str();
  cmd->callback([a, cmd, &exit_code] {
    a->golden_given = cmd->count("--golden") > 0;
    if (!a->labels.empty() && a->images.empty()) throw InputError("argument --labels", "", "needs --images");
    exit_code = a->images.empty() ? RunReferences(*a) : RunImages(*a);
  });
}

}  // namespace eyecatch::tools
