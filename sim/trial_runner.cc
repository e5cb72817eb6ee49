#include "sim/trial_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string_view>

#include "core/error.h"
#include "core/parse_number.h"
#include "render/image_io.h"
#include "render/video_writer.h"
#include "scenes/scene_loader.h"
#include "sim/atomic_file.h"
#include "sim/bvh_writer.h"
#include "sim/closed_loop.h"
#include "sim/frame_label.h"
#include "sim/trial_writer.h"

namespace eyecatch::sim {

TrialResult RunTrial(const scenes::Scene& scene, const RunOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const bool write = !options.out_dir.empty();
  const std::string dir = options.out_dir;
  ClosedLoop loop(scene);
  loop.set_eye_aovs(options.dataset);
  if (!options.inject_fault.empty()) {
    const auto at = options.inject_fault.find('@');
    const std::optional<double> t =
        at == std::string::npos ? std::nullopt : ParseDouble(std::string_view(options.inject_fault).substr(at + 1));
    if (!t || !std::isfinite(*t)) throw InputError("argument --inject-fault", "", "expected STAGE@T, e.g. gaze@0.5");
    const std::string name = options.inject_fault.substr(0, at);
    const std::optional<FaultStage> stage = Parse<FaultStage>(name);
    if (!stage) {
      throw InputError("argument --inject-fault", "", "unknown stage '" + name + "' (" + ChoiceList<FaultStage>() + ")");
    }
    loop.InjectFault(*stage, *t);
  }
  if (write) {
    EnsureDirectory(dir);
    if (scene.output.eye_frames) EnsureDirectory(dir + "/eye");
  }

  std::unique_ptr<CameraModel> camera;
  std::string labels;
  if (write && options.dataset) EnsureDirectory(dir + "/eye");
  std::unique_ptr<render::VideoWriter> video;
  constexpr double kVideoPeriod = 0.02;
  if (write && scene.output.video) {
    video = std::make_unique<render::VideoWriter>(dir + "/view.mp4", scene.third_person.width,
                                                  scene.third_person.height, 1.0 / kVideoPeriod);
  }
  double output_s = 0.0;
  long last_video_slot = -1;
  bool running = true;
  while (running) {
    running = loop.Step();
    const auto t0 = Clock::now();
    const FrameMetadata md = loop.eye_metadata();
    char stem[32];
    std::snprintf(stem, sizeof stem, "eye/%06llu", static_cast<unsigned long long>(md.frame));
    const bool dataset_frame = write && options.dataset && md.frame % static_cast<std::uint64_t>(options.dataset_every) == 0;
    if (write && (scene.output.eye_frames || dataset_frame)) {
      render::WritePng(dir + "/" + stem + ".png", loop.eye_frame().rgb, md.ToAttributes());
    }
    if (dataset_frame) {
      const render::Frame& f = loop.eye_frame();
      render::WriteDepthExr(dir + "/" + stem + "_depth.exr", f.depth, md.ToAttributes());
      render::WriteIdExr(dir + "/" + stem + "_ids.exr", f.ids, md.ToAttributes());
      if (!camera) camera = MakeCamera(md.camera);
      const Eigen::Vector3d p_ball = loop.last_tick().ball_W;
      const FrameLabel label = LabelFrame(*camera, md.X_WE, p_ball, scene.ball.radius_m, f.ids, f.depth,
                                          static_cast<std::uint32_t>(render::ObjectId::kBall));
      labels += LabelJsonLine(label, md, p_ball, "", stem);
    }
    // One video frame per 20 ms slot, from the first tick in it.
    const long slot = std::lround(std::floor(md.t_s / kVideoPeriod + 1e-6));
    if (video && slot != last_video_slot) {
      video->Add(loop.RenderThirdPerson().rgb);
      last_video_slot = slot;
    }
    output_s += std::chrono::duration<double>(Clock::now() - t0).count();
    if (options.progress) options.progress(md.t_s, scene.duration_s);
  }
  TrialResult result = loop.Result();
  const auto t0 = Clock::now();
  if (write) {
    if (video) video->Finish();
    WriteFileAtomic(dir + "/scene.yaml", scenes::ToYaml(scene));
    WriteFileAtomic(dir + "/timeline.csv", TimelineCsv(result));
    // A BVH frame at every tick of the finer step (ticks of the coarser one fall on every other frame).
    const double frame_time_s = std::min(scene.sim.dt_before_pursuit_s, scene.sim.dt_pursuit_s);
    WriteFileAtomic(dir + "/motion.bvh", MotionBvh(result, scenes::Humanoid(scene.character), frame_time_s));
    if (options.dataset) WriteFileAtomic(dir + "/labels.jsonl", labels);
  }
  output_s += std::chrono::duration<double>(Clock::now() - t0).count();
  result.timing.output_s = output_s;
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (write) {
    if (!options.timing_in_trial_json) WriteFileAtomic(dir + "/timing.json", TimingJson(result));
    WriteFileAtomic(dir + "/trial.json", TrialJson(result, options.timing_in_trial_json));
  }
  return result;
}

}  // namespace eyecatch::sim
