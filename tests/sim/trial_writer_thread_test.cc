// RunTrial with the writer thread (sim/output_queue.h) writes the very bytes of the single-threaded
// path: eye frames, a dataset's EXRs and labels, and the third-person video, which the writer renders
// on a renderer of its own while the single-threaded path uses the loop's.

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "scenes/scene_loader.h"
#include "sim/trial_runner.h"

namespace eyecatch::sim {
namespace {

namespace fs = std::filesystem;

std::map<std::string, std::string> Files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename() == "timing.json") continue;  // wall-clock seconds
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    files[fs::relative(e.path(), dir).string()] = s.str();
  }
  return files;
}

TEST(TrialWriterThread, SameBytesAsTheLoopsOwnThread) {
  const fs::path dir = fs::temp_directory_path() / ("eyecatch_writer_thread_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  scenes::Scene scene = scenes::DefaultScene();
  scene.output.plots = false;
  scene.third_person.width = 96;  // the video's bytes are compared, whatever its size
  scene.third_person.height = 64;
  std::map<std::string, std::string> runs[2];
  TrialResult results[2];
  for (int k = 0; k < 2; ++k) {
    RunOptions o;
    o.out_dir = (dir / std::to_string(k)).string();
    o.timing_in_trial_json = false;
    o.dataset = true;
    o.dataset_every = 3;
    o.writer_queue = k == 0 ? 0 : 2;  // a short queue: the loop also waits for the writer
    results[k] = RunTrial(scene, o);
    runs[k] = Files(o.out_dir);
  }
  fs::remove_all(dir);
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (const char* f : {"view.mp4", "labels.jsonl", "eye/000003.png", "eye/000003_depth.exr", "eye/000003_ids.exr"}) {
    EXPECT_TRUE(runs[0].count(f)) << f;
  }
  for (const auto& [name, bytes] : runs[0]) {
    ASSERT_TRUE(runs[1].count(name)) << name;
    EXPECT_TRUE(bytes == runs[1].at(name)) << name << " differs with the writer thread";
  }
  // The writer thread's work is counted by kind, in both paths.
  for (const TrialResult& r : results) {
    EXPECT_GT(r.timing.writer.png_s, 0.0);
    EXPECT_GT(r.timing.writer.exr_s, 0.0);
    EXPECT_GT(r.timing.writer.labels_s, 0.0);
    EXPECT_GT(r.timing.writer.third_person_s, 0.0);
    EXPECT_GT(r.timing.writer.video_s, 0.0);
  }
}

}  // namespace
}  // namespace eyecatch::sim
