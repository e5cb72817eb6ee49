// Two eyes in the closed loop (eye.binocular): the person's default throw, caught, with the range
// perception gives several times better than from size alone on the same frames and still inside
// its sigma, the other eye rendered around its gate measuring what its whole frame does; no
// interocular distance is one eye exactly; the other eye's frames and the loop's output are the same
// with any thread count.

#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "core/median.h"
#include "scenes/scene_loader.h"
#include "scenes/trial_variation.h"
#include "sim/closed_loop.h"
#include "sim/trial_runner.h"
#include "sim/trial_writer.h"
#include "tests/sanitizer.h"

namespace eyecatch::sim {
namespace {

TrialResult RunWith(const std::vector<std::string>& sets) {
  std::vector<scenes::Override> overrides;
  for (const auto& s : sets) overrides.push_back(scenes::ParseOverride(s));
  return RunTrial(scenes::DefaultScene(overrides), RunOptions{});
}

TEST(Binocular, ThePersonCatchesWithDepthFromDisparity) {
  EYECATCH_SKIP_UNDER_ASAN("two full trials, one with two renders a tick; the release suite runs them");
  const TrialResult one = RunWith({}), two = RunWith({"eye.binocular=true"});
  std::printf("one eye: %s, range RMSE %.4f m; two eyes: %s, range RMSE %.4f m (size alone %.4f m), "
              "%d of %d frames stereo, range error %.2f sigma RMS\n",
              ToString(one.outcome).c_str(), one.range_rmse_m, ToString(two.outcome).c_str(), two.range_rmse_m,
              two.size_range_rmse_m, two.stereo_measurements, two.frames, two.range_error_sigmas_rms);
  EXPECT_TRUE(one.caught);
  EXPECT_TRUE(two.caught);
  // One eye: the range is the size cue's; two: fused, on the same kind of frames.
  EXPECT_EQ(one.stereo_measurements, 0);
  EXPECT_DOUBLE_EQ(one.range_rmse_m, one.size_range_rmse_m);
  EXPECT_GT(two.stereo_measurements, two.measurements);  // nearly every frame that measured
  EXPECT_LT(two.range_rmse_m, two.size_range_rmse_m / 2.5);
  // Honest: the measured range's error is about its sigma, not far below or above it.
  EXPECT_GT(two.range_error_sigmas_rms, 0.5);
  EXPECT_LT(two.range_error_sigmas_rms, 1.5);
  EXPECT_GT(one.range_error_sigmas_rms, 0.5);
  EXPECT_LT(one.range_error_sigmas_rms, 1.5);

  // The other eye rendered only around its gate's window (the default) measures what its whole frame
  // does, for a fraction of the rays.
  const TrialResult whole = RunWith({"eye.binocular=true", "eye.other_eye_whole_frame=true"});
  std::printf("other eye's whole frame: range RMSE %.4f m, %d frames stereo, %.0f primary rays a tick "
              "against %.0f (around the gate) and %.0f (one eye)\n",
              whole.range_rmse_m, whole.stereo_measurements, double(whole.rays.primary) / whole.frames,
              double(two.rays.primary) / two.frames, double(one.rays.primary) / one.frames);
  EXPECT_TRUE(whole.caught);
  EXPECT_NEAR(two.range_rmse_m, whole.range_rmse_m, 0.1 * whole.range_rmse_m);
  EXPECT_NEAR(two.stereo_measurements, whole.stereo_measurements, 3);
  EXPECT_LT(two.rays.primary - one.rays.primary, 0.6 * (whole.rays.primary - one.rays.primary));
}

TEST(Binocular, NoInterocularDistanceIsOneEye) {
  const TrialResult one = RunWith({"duration_s=0.6"});
  const TrialResult zero = RunWith({"duration_s=0.6", "eye.binocular=true", "eye.interocular_m=0"});
  EXPECT_EQ(zero.stereo_measurements, 0);
  EXPECT_EQ(TimelineCsv(zero), TimelineCsv(one));
}

std::uint64_t Fnv(const ImageRgb8& img) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 0; i < img.size(); ++i) h = (h ^ img.data()[i]) * 1099511628211ULL;
  return h;
}

TEST(Binocular, SameOutputWithAnyThreadCount) {
  auto run = [](int threads, std::vector<std::uint64_t>* hashes) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
    ClosedLoop loop(scenes::DefaultScene(std::vector<scenes::Override>{
        scenes::ParseOverride("duration_s=0.35"), scenes::ParseOverride("eye.binocular=true")}));
    while (loop.Step()) {
      hashes->push_back(Fnv(loop.eye_frame().rgb));
      hashes->push_back(Fnv(loop.other_eye_frame()->rgb));
    }
    return TimelineCsv(loop.Result()) + std::to_string(loop.Result().range_rmse_m);
  };
  std::vector<std::uint64_t> h1, h2;
  const std::string csv1 = run(1, &h1), csv2 = run(2, &h2);
  EXPECT_EQ(csv1, csv2);
  EXPECT_EQ(h1, h2);
  // The two eyes' frames differ (another place, another pixel stream).
  ASSERT_GE(h1.size(), 2u);
  EXPECT_NE(h1[0], h1[1]);
}

// The README's fast throws (0.6-0.9 s of flight), the same 30 with one eye's view twice and with two
// eyes: two eyes catch at least as many (the README: 26 and 29 of 30) and measure the range better.
TEST(Binocular, TwoEyesCatchTheFastThrowsAtLeastAsOften) {
  EYECATCH_SKIP_UNDER_ASAN("60 trials; the release suite runs them");
  int caught[2] = {0, 0};
  std::vector<double> range[2];
  for (int k = 0; k < 2; ++k) {
    const scenes::Scene base = scenes::DefaultScene(std::vector<scenes::Override>{
        scenes::ParseOverride("eye.binocular=true"), scenes::ParseOverride(k == 0 ? "eye.interocular_m=0" : "eye.interocular_m=0.063"),
        scenes::ParseOverride("vary.flight_time_s=[0.6,0.9]"), scenes::ParseOverride("vary.target_offset_m=[0.15,0.2,0.15]"),
        scenes::ParseOverride("vary.launch_offset_m=[0.3,0.5,0.1]")});
    for (int i = 0; i < 30; ++i) {
      const TrialResult r = RunTrial(scenes::VaryScene(base, static_cast<std::uint64_t>(i)), RunOptions{});
      caught[k] += r.caught;
      range[k].push_back(r.range_rmse_m);
    }
  }
  std::printf("fast throws: one eye %d/30 caught, range RMSE median %.3f m; two eyes %d/30, %.3f m\n", caught[0],
              Median(range[0]), caught[1], Median(range[1]));
  EXPECT_GE(caught[1], caught[0]);
  EXPECT_LT(Median(range[1]), Median(range[0]) / 2);
}

// A dataset labels both eyes' frames of a tick (the dominant eye's line first), each with its own
// files, pose and ball, the pair the baseline apart.
TEST(Binocular, ADatasetLabelsBothEyes) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("eyecatch_binocular_dataset_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  scenes::Scene scene = scenes::DefaultScene(std::vector<scenes::Override>{
      scenes::ParseOverride("duration_s=0.4"), scenes::ParseOverride("eye.binocular=true"),
      scenes::ParseOverride("output.video=false"), scenes::ParseOverride("output.plots=false")});
  RunOptions o;
  o.out_dir = dir.string();
  o.dataset = true;
  o.dataset_every = 10;
  RunTrial(scene, o);
  std::ifstream in(dir / "labels.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_GE(lines.size(), 4u);
  ASSERT_EQ(lines.size() % 2, 0u);
  for (std::size_t i = 0; i < lines.size(); i += 2) {
    const nlohmann::json &right = lines[i], &left = lines[i + 1];
    EXPECT_EQ(right["eye"], "right");
    EXPECT_EQ(left["eye"], "left");
    EXPECT_EQ(right["frame"], left["frame"]);
    const std::string stem = left["image"].get<std::string>().substr(0, left["image"].get<std::string>().size() - 4);
    EXPECT_EQ(stem.rfind("eye_left/", 0), 0u) << stem;
    for (const char* suffix : {".png", "_depth.exr", "_ids.exr"}) EXPECT_TRUE(fs::exists(dir / (stem + suffix))) << stem;
    EXPECT_NE(right["X_WE"], left["X_WE"]);
    EXPECT_EQ(right["ball"]["p_W"], left["ball"]["p_W"]);
    // Both eyes see the ball, its distances from them differ by at most the baseline.
    EXPECT_TRUE(right["ball"]["in_image"].get<bool>() && left["ball"]["in_image"].get<bool>());
    EXPECT_GT(left["ball"]["visible_px"].get<int>(), 0);
    EXPECT_LE(std::abs(right["ball"]["depth_m"].get<double>() - left["ball"]["depth_m"].get<double>()),
              scene.eye.interocular_m + 1e-9);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace eyecatch::sim
