// eyecatch detect IMG... [--scene FILE] [--set k=v]... [--camera DESC] [--pose X_WE] [--labels FILE]
//                        [--other-eye DIR] [--out FILE.json] [--require-inside F] [--format json|coco --annotations FILE]
// Perception on stored eye frames: each image's camera model and eye pose come from its metadata
// (core/frame_metadata.h) unless given as flags; what the observer knows (the ball's colour and size,
// perception.*) from the scene. Prints JSON (or writes it atomically with --out). With labels (a
// trial's timeline.csv, matched by the frame's time, or a labels.jsonl with "image" and "p_W" or
// "p_E" per line, matched by file name) each measurement is scored against the truth, and
// --require-inside F exits 1 when fewer than F of the measured frames are inside 3 sigma. With
// --format coco --annotations FILE (a dataset's annotations.json) the output is COCO results instead
// (tools/eyecatch/coco_results.h). With --other-eye DIR (a binocular trial's other eye's frames, matched
// by name) the range of each measurement is fused with the range from disparity, as in the loop.
// The work is tools/eyecatch/stored_frames.h (shared with `eyecatch regress --images`).

#include <cstdio>
#include <memory>

#include "core/error.h"
#include "core/frame_metadata.h"
#include "sim/atomic_file.h"
#include "tools/eyecatch/coco_results.h"
#include "tools/eyecatch/choice_option.h"
#include "tools/eyecatch/commands.h"
#include "tools/eyecatch/scene_args.h"
#include "tools/eyecatch/stored_frames.h"

namespace eyecatch::tools {
namespace {

// What `detect` writes: everything as JSON, or COCO results for a dataset's annotations.
enum class DetectFormat { kJson, kCoco };

}  // namespace
}  // namespace eyecatch::tools

namespace eyecatch {
template <>
struct ChoiceNames<tools::DetectFormat> {
  static constexpr std::array<std::string_view, 2> kNames{"json", "coco"};
};
}  // namespace eyecatch

namespace eyecatch::tools {
namespace {

struct DetectArgs {
  std::vector<std::string> images;
  std::string scene;
  std::vector<std::string> sets;
  std::string camera, pose, labels, out, annotations, other_eye;
  DetectFormat format = DetectFormat::kJson;
  double require_inside = -1.0;
  bool quiet = false;
};

int Run(const DetectArgs& a) {
  if (a.require_inside >= 0 && a.labels.empty()) {
    throw InputError("argument --require-inside", "", "needs --labels to score against");
  }
  if (a.format == DetectFormat::kCoco && a.annotations.empty()) {
    throw InputError("argument --format", "", "coco needs --annotations FILE (the dataset's annotations.json: the image ids)");
  }
  if (a.format != DetectFormat::kCoco && !a.annotations.empty()) throw InputError("argument --annotations", "", "only with --format coco");
  std::vector<scenes::Override> overrides;
  for (const auto& s : a.sets) overrides.push_back(scenes::ParseOverride(s));
  const scenes::Scene scene = a.scene.empty() ? scenes::DefaultScene(overrides) : scenes::LoadSceneFile(a.scene, overrides);
  StoredFramesOptions o;
  o.images = a.images;
  if (!a.camera.empty()) o.camera = CameraDescription::Parse(a.camera);
  if (!a.pose.empty()) o.pose = PoseFromString(a.pose, "argument --pose", "--pose");
  o.labels = a.labels;
  if (!a.other_eye.empty()) o.other_eye_dir = a.other_eye;
  o.quiet = a.quiet;
  const StoredFramesResult r = DetectStoredFrames(scene, o);
  const std::string text =
      (a.format == DetectFormat::kCoco ? CocoResults(r.doc["detections"], a.annotations).dump(1) : r.doc.dump(2)) + "\n";
  if (a.out.empty()) {
    std::fputs(text.c_str(), stdout);
  } else {
    sim::WriteFileAtomic(a.out, text);
    std::printf("%zu frames, %d measured", a.images.size(), r.measured);
    if (!a.labels.empty()) {
      std::printf(", %d scored: %.3f inside 3 sigma in direction, %.3f in range", r.scored, r.inside_direction,
                  r.inside_range);
    }
    std::printf(" -> %s\n", a.out.c_str());
  }
  if (a.require_inside >= 0 && (r.scored == 0 || r.inside_direction < a.require_inside || r.inside_range < a.require_inside)) {
    return 1;
  }
  return 0;
}

}  // namespace

void AddDetectCommand(CLI::App& app, ExitCode& exit_code) {
  auto args = std::make_shared<DetectArgs>();
  CLI::App* cmd = app.add_subcommand("detect", "run perception on stored eye frames and print (or write) JSON");
  cmd->add_option("images", args->images, "eye frames (PNG with eyecatch metadata)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--scene", args->scene, "scene file: what the observer knows (ball colour, size, perception.*)");
  cmd->add_option("--set", args->sets, "override a scene key: --set a.b.c=value")->type_name("KEY=VALUE")->allow_extra_args(false);
  cmd->add_option("--camera", args->camera, "camera model, as in eyecatch:camera (\"foveated width=256 ...\")");
  cmd->add_option("--pose", args->pose, "eye pose X_WE, as in eyecatch:X_WE (12 numbers: the top 3x4, row-major)");
  cmd->add_option("--labels", args->labels, "truth to score against: a trial's timeline.csv or a labels.jsonl")
      ->check(CLI::ExistingFile);
  cmd->add_option("--other-eye", args->other_eye,
                  "two eyes: the other eye's frames (a trial's eye_left/ or eye_right/), matched by name; "
                  "ranges fused with the range from disparity");
  cmd->add_option("--out", args->out, "write the JSON here (atomically) instead of printing it");
  AddChoice(*cmd, "--format", &args->format, "json (everything) or coco (COCO results: image_id, bbox, score)")
      ->default_str("json");
  cmd->add_option("--annotations", args->annotations, "with --format coco: the dataset's annotations.json (image ids)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--require-inside", args->require_inside,
                  "exit 1 unless at least this fraction of the scored frames is inside 3 sigma")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--quiet", args->quiet, "no progress");
  cmd->callback([args, &exit_code] { exit_code = Run(*args); });
}

}  // namespace eyecatch::tools
