// catch's outputs are the same bytes whatever the thread count: the eye frames and the video are made on
// the writer thread while the loop runs (sim/output_queue.h), so this also checks that nothing the
// writer does depends on how the loop's and the writer's work interleave.

#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/e2e/run_eyecatch.h"
#include "tests/sanitizer.h"

namespace {

namespace fs = std::filesystem;

// Every file under dir (relative path -> bytes).
std::map<std::string, std::string> Files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = eyecatch::testing::Slurp(e.path());
  }
  return files;
}

TEST(CatchOutputs, SameBytesWithOneAndTwoThreads) {
  EYECATCH_SKIP_UNDER_ASAN("two catches; under the sanitizers the writer thread runs in TrialWriterThread and Cli's catch");
  const fs::path dir = fs::temp_directory_path() / ("eyecatch_catch_outputs_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::map<std::string, std::string> runs[2];
  for (int threads : {1, 2}) {
    const fs::path out = dir / std::to_string(threads);
    const auto r = eyecatch::testing::RunEyecatch("--threads " + std::to_string(threads) +
                                                  " catch --quiet --set output.plots=false --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    runs[threads - 1] = Files(out);
  }
  fs::remove_all(dir);
  ASSERT_EQ(runs[0].size(), runs[1].size());
  EXPECT_TRUE(runs[0].count("view.mp4"));
  EXPECT_TRUE(runs[0].count("eye/000000.png"));
  int frames = 0, trial_frames = -1;
  for (const auto& [name, bytes] : runs[0]) {
    ASSERT_TRUE(runs[1].count(name)) << name;
    frames += name.rfind("eye/", 0) == 0;
    if (name == "trial.json") {
      // Equal but for the wall-clock fields.
      auto a = nlohmann::json::parse(bytes), b = nlohmann::json::parse(runs[1].at(name));
      for (auto* j : {&a, &b}) j->erase("wall_s"), j->erase("timing");
      EXPECT_EQ(a, b);
      trial_frames = a.at("frames").get<int>();
    } else {
      EXPECT_TRUE(bytes == runs[1].at(name)) << name << " differs between --threads 1 and 2";
    }
  }
  EXPECT_EQ(frames, trial_frames) << "an eye PNG per frame";
  EXPECT_GT(frames, 50);
}

}  // namespace
