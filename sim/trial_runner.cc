#include "sim/trial_runner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "render/image_io.h"
#include "render/video_writer.h"
#include "scenes/scene_loader.h"
#include "sim/atomic_file.h"
#include "sim/closed_loop.h"
#include "sim/trial_writer.h"

namespace eyecatch::sim {

TrialResult RunTrial(const scenes::Scene& scene, const RunOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const bool write = !options.out_dir.empty();
  const std::string dir = options.out_dir;
  if (write) {
    EnsureDirectory(dir);
    if (scene.output.eye_frames) EnsureDirectory(dir + "/eye");
  }

  ClosedLoop loop(scene);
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
    if (write && scene.output.eye_frames) {
      char name[32];
      std::snprintf(name, sizeof name, "/eye/%06llu.png", static_cast<unsigned long long>(md.frame));
      render::WritePng(dir + name, loop.eye_frame().rgb, md.ToAttributes());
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
  }
  output_s += std::chrono::duration<double>(Clock::now() - t0).count();
  result.timing.output_s = output_s;
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (write) WriteFileAtomic(dir + "/trial.json", TrialJson(result));
  return result;
}

}  // namespace eyecatch::sim
