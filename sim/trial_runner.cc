#include "sim/trial_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "core/error.h"
#include "render/image_io.h"
#include "render/video_writer.h"
#include "scenes/scene_loader.h"
#include "sim/atomic_file.h"
#include "sim/bvh_writer.h"
#include "sim/closed_loop.h"
#include "sim/frame_label.h"
#include "sim/output_queue.h"
#include "sim/trial_writer.h"

namespace eyecatch::sim {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Adds the seconds `f` takes to `*total`.
template <typename F>
void Timed(double* total, F&& f) {
  const auto t0 = Clock::now();
  f();
  *total += Since(t0);
}

// Two eyes: the directory of the other eye's frames, named by its side.
std::string OtherEyeDir(const scenes::Scene& scene) {
  return scene.eye.dominant == scenes::Side::kRight ? "eye_left" : "eye_right";
}

// An eye frame on its way to the files: copies, since the loop renders the next one meanwhile.
struct EyeFrameJob {
  std::string stem;  // "eye/NNNNNN" (two eyes' other one: "eye_left/NNNNNN" or "eye_right/NNNNNN")
  std::string eye;   // two eyes: "right" or "left"
  Attributes attributes;
  render::Frame frame;        // rgb always; depth and ids for a dataset frame
  bool dataset = false;
  FrameMetadata metadata;     // for the label
  Eigen::Vector3d p_ball = Eigen::Vector3d::Zero();
};

// What a trial writes tick by tick: eye frames (PNG), a dataset's AOVs (EXR) and labels, and the
// third-person video. Each tick's outputs are one task of the output queue, so they reach the disk in
// the same order as when written on the loop's thread, and the first failure is the same file.
class TickOutputs {
 public:
  TickOutputs(const scenes::Scene& scene, const RunOptions& options)
      : scene_(scene), options_(options), dir_(options.out_dir), queue_(options.writer_queue) {
    if (scene.output.video) {
      constexpr double kVideoFps = 1.0 / kVideoPeriod;
      video_ = std::make_unique<render::VideoWriter>(dir_ + "/view.mp4", scene.third_person.width,
                                                     scene.third_person.height, kVideoFps);
      // The writer thread renders the video on a renderer of its own: the loop's is busy with the eye.
      if (options.writer_queue > 0) {
        queue_.Push([this] {
          Timed(&timing_.third_person_s,
                [&] { third_person_ = std::make_unique<render::Renderer>(scene_, scenes::Humanoid(scene_.character)); });
        });
      }
    }
  }

  // After each Step(): hands the tick's outputs to the queue.
  void Add(ClosedLoop& loop) {
    const FrameMetadata md = loop.eye_metadata();
    const bool dataset_frame = options_.dataset && md.frame % static_cast<std::uint64_t>(options_.dataset_every) == 0;
    if (scene_.output.eye_frames || dataset_frame) {
      AddEyeFrame(loop, md, dataset_frame, loop.eye_frame(), "eye", Dominant());
      if (loop.other_eye_frame()) {
        AddEyeFrame(loop, loop.other_eye_metadata(), dataset_frame, *loop.other_eye_frame(), OtherEyeDir(scene_), Other());
      }
    }
    // One video frame per 20 ms slot, from the first tick in it.
    const long slot = std::lround(std::floor(md.t_s / kVideoPeriod + 1e-6));
    if (video_ && slot != last_video_slot_) {
      last_video_slot_ = slot;
      if (options_.writer_queue == 0) {
        render::Frame f;
        Timed(&timing_.third_person_s, [&] { f = loop.RenderThirdPerson(); });
        Timed(&timing_.video_s, [&] { video_->Add(f.rgb); });
      } else {
        queue_.Push([this, shot = loop.third_person_shot()] {
          render::Frame f;
          Timed(&timing_.third_person_s, [&] { f = RenderThirdPerson(*third_person_, scene_.third_person, shot); });
          Timed(&timing_.video_s, [&] { video_->Add(f.rgb); });
        });
      }
    }
  }

  int queued() const { return queue_.queued(); }

  // Waits for what is queued and closes the video; then labels() is complete.
  void Finish() {
    if (video_) queue_.Push([this] { Timed(&timing_.video_s, [&] { video_->Finish(); }); });
    queue_.Finish();
  }
  const std::string& labels() const { return labels_; }
  // Valid after Finish().
  const WriterTiming& timing() const { return timing_; }

 private:
  static constexpr double kVideoPeriod = 0.02;

  // The eye that saw a frame, for a binocular dataset's labels ("" with one eye).
  std::string Dominant() const { return scene_.eye.binocular ? ToString(scene_.eye.dominant) : ""; }
  std::string Other() const {
    const scenes::Side other = scene_.eye.dominant == scenes::Side::kRight ? scenes::Side::kLeft : scenes::Side::kRight;
    return scene_.eye.binocular ? ToString(other) : "";
  }

  // One eye's frame of the tick as DIR/<directory>/NNNNNN.png (with a dataset frame's AOVs and label).
  void AddEyeFrame(const ClosedLoop& loop, const FrameMetadata& md, bool dataset_frame, const render::Frame& f,
                   const std::string& directory, const std::string& eye) {
    auto job = std::make_shared<EyeFrameJob>();
    char number[24];
    std::snprintf(number, sizeof number, "/%06llu", static_cast<unsigned long long>(md.frame));
    job->stem = directory + number;
    job->eye = eye;
    job->attributes = md.ToAttributes();
    job->dataset = dataset_frame;
    job->frame.rgb = f.rgb;
    if (dataset_frame) {
      job->frame.depth = f.depth;
      job->frame.ids = f.ids;
      job->metadata = md;
      job->p_ball = loop.last_tick().ball_W;
    }
    queue_.Push([this, job] { WriteEyeFrame(*job); });
  }

  void WriteEyeFrame(const EyeFrameJob& job) {
    const std::string path = dir_ + "/" + job.stem;
    const render::Compression c = options_.compression;
    Timed(&timing_.png_s, [&] { render::WritePng(path + ".png", job.frame.rgb, job.attributes, c); });
    if (!job.dataset) return;
    Timed(&timing_.exr_s, [&] {
      render::WriteDepthExr(path + "_depth.exr", job.frame.depth, job.attributes, c);
      render::WriteIdExr(path + "_ids.exr", job.frame.ids, job.attributes, c);
    });
    Timed(&timing_.labels_s, [&] {
      if (!camera_) camera_ = MakeCamera(job.metadata.camera);
      const FrameLabel label = LabelFrame(*camera_, job.metadata.X_WE, job.p_ball, scene_.ball.radius_m, job.frame.ids,
                                          job.frame.depth, static_cast<std::uint32_t>(render::ObjectId::kBall));
      labels_ += LabelJsonLine(label, job.metadata, job.p_ball, job.stem, job.eye);
    });
  }

  const scenes::Scene& scene_;
  const RunOptions& options_;
  const std::string dir_;
  // Used by the tasks only (on the writer thread, or the loop's without one).
  std::unique_ptr<render::VideoWriter> video_;
  std::unique_ptr<render::Renderer> third_person_;
  std::unique_ptr<CameraModel> camera_;
  std::string labels_;
  WriterTiming timing_;
  long last_video_slot_ = -1;
  OutputQueue queue_;  // last: destroyed (its thread joined) before what its tasks use
};

}  // namespace

TrialResult RunTrial(const scenes::Scene& scene, const RunOptions& options) {
  const auto start = Clock::now();
  const bool write = !options.out_dir.empty();
  const std::string dir = options.out_dir;
  ClosedLoop loop(scene);
  loop.set_eye_aovs(options.dataset);
  if (options.inject_fault) loop.InjectFault(options.inject_fault->stage, options.inject_fault->t_s);
  if (write) {
    EnsureDirectory(dir);
    if (scene.output.eye_frames || options.dataset) EnsureDirectory(dir + "/eye");
    if ((scene.output.eye_frames || options.dataset) && scene.eye.binocular) EnsureDirectory(dir + "/" + OtherEyeDir(scene));
  }
  std::optional<TickOutputs> outputs;
  if (write) outputs.emplace(scene, options);
  double output_s = 0.0;
  bool running = true;
  while (running) {
    running = loop.Step();
    if (outputs) Timed(&output_s, [&] { outputs->Add(loop); });
    if (options.progress) options.progress(loop.eye_metadata().t_s, scene.duration_s);
  }
  TrialResult result = loop.Result();
  const auto t0 = Clock::now();
  if (write) {
    if (options.finishing) options.finishing(result, outputs->queued());
    outputs->Finish();
    result.timing.writer = outputs->timing();
    WriteFileAtomic(dir + "/scene.yaml", scenes::ToYaml(scene));
    WriteFileAtomic(dir + "/timeline.csv", TimelineCsv(result));
    // A BVH frame at every tick of the finer step (ticks of the coarser one fall on every other frame).
    const double frame_time_s = std::min(scene.sim.dt_before_pursuit_s, scene.sim.dt_pursuit_s);
    WriteFileAtomic(dir + "/motion.bvh", MotionBvh(result, scenes::Humanoid(scene.character), frame_time_s));
    if (options.dataset) WriteFileAtomic(dir + "/labels.jsonl", outputs->labels());
  }
  output_s += Since(t0);
  result.timing.output_s = output_s;
  result.wall_s = Since(start);
  if (write) {
    if (!options.timing_in_trial_json) WriteFileAtomic(dir + "/timing.json", TimingJson(result));
    WriteFileAtomic(dir + "/trial.json", TrialJson(result, options.timing_in_trial_json));
  }
  return result;
}

}  // namespace eyecatch::sim
