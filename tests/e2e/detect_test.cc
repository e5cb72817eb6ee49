// eyecatch detect as a user runs it: on a trial's eye frames with its timeline as labels, and on bad
// input (exit 2 naming the file and the key, nothing written).

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/e2e/run_eyecatch.h"

namespace {

namespace fs = std::filesystem;
using eyecatch::testing::RunResult;
using eyecatch::testing::Slurp;

class Detect : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One short trial's frames serve every test: 0.3 s, about 20 frames.
    trial_ = fs::temp_directory_path() / ("eyecatch_detect_" + std::to_string(::getpid()));
    fs::remove_all(trial_);
    const RunResult r = Run("catch --quiet --set duration_s=0.3 --set output.video=false --set output.plots=false --out " +
                            trial_.string());
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(trial_); }

  static RunResult Run(const std::string& args) { return eyecatch::testing::RunEyecatch(args); }
  static std::string Frames() {
    std::string s;
    for (const auto& e : fs::directory_iterator(trial_ / "eye")) s += " " + e.path().string();
    return s;
  }
  static fs::path trial_;
};
fs::path Detect::trial_;

TEST_F(Detect, ScoresATrialsFramesAgainstItsTimeline) {
  const fs::path json = trial_ / "detect.json";
  const RunResult r = Run("detect" + Frames() + " --labels " + (trial_ / "timeline.csv").string() + " --out " +
                          json.string() + " --quiet --require-inside 0.9");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("inside 3 sigma"), std::string::npos) << r.out;
  const std::string text = Slurp(json);
  for (const char* key : {"\"frames\"", "\"measured\"", "\"score\"", "\"scored\"", "\"inside_3sigma_direction\"",
                          "\"detections\"", "\"z\"", "\"R\"", "\"p_W\"", "\"truth\"", "\"direction_error_deg\""}) {
    EXPECT_NE(text.find(key), std::string::npos) << key;
  }
  // Every frame of the trial was measured in the loop (the default trial, gated there); offline,
  // ungated, the same pixels give a measurement for each of them too.
  const auto frames = std::distance(fs::directory_iterator(trial_ / "eye"), fs::directory_iterator{});
  EXPECT_NE(text.find("\"frames\": " + std::to_string(frames)), std::string::npos);
  EXPECT_NE(text.find("\"measured\": " + std::to_string(frames)), std::string::npos) << text.substr(0, 300);
  // Without --out: the JSON on stdout.
  const RunResult p = Run("detect " + (trial_ / "eye" / "000003.png").string() + " --quiet");
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_EQ(p.out.front(), '{');
  EXPECT_NE(p.out.find("\"detections\""), std::string::npos);
}

TEST_F(Detect, LabelsAsJsonLinesToo) {
  const fs::path labels = trial_ / "labels.jsonl";
  // A wrong truth (half a metre off) for one frame: it is scored, and outside 3 sigma.
  std::ofstream(labels) << "{\"image\": \"000003.png\", \"p_W\": [5.0, 0.7, 1.6]}\n";
  const RunResult r = Run("detect " + (trial_ / "eye" / "000003.png").string() + " --labels " + labels.string() +
                          " --quiet --require-inside 0.5");
  EXPECT_EQ(r.code, 1) << r.err;  // the check failed
  EXPECT_NE(r.out.find("\"scored\": 1"), std::string::npos) << r.out.substr(0, 400);
  EXPECT_NE(r.out.find("\"inside_3sigma\": false"), std::string::npos);
}

TEST_F(Detect, BadInputExitsWithTwoNamingTheFileAndKey) {
  // An image without metadata: the camera model is missing.
  const fs::path bare = trial_ / "bare.ppm";
  {
    std::ofstream f(bare, std::ios::binary);
    f << "P6\n4 4\n255\n" << std::string(48, '\x40');
  }
  RunResult r = Run("detect " + bare.string() + " --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(bare.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("eyecatch:camera"), std::string::npos) << r.err;
  // ... given as a flag, the pose is then missing.
  r = Run("detect " + bare.string() + " --camera 'pinhole width=4 height=4 fx=4 fy=4 cx=1.5 cy=1.5' --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("eyecatch:X_WE"), std::string::npos) << r.err;
  // A camera flag that does not parse, a pose that is not a rotation, a missing file.
  r = Run("detect " + bare.string() + " --camera 'fisheye width=4' --quiet");
  EXPECT_EQ(r.code, 2);
  r = Run("detect " + bare.string() + " --camera 'pinhole width=4 height=4 fx=4 fy=4 cx=1.5 cy=1.5' --pose '1 0 0 0 0 2 0 0 0 0 1 0' --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--pose"), std::string::npos) << r.err;
  r = Run("detect " + (trial_ / "missing.png").string() + " --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.png"), std::string::npos) << r.err;
  // Labels that do not parse: the file and line; nothing written.
  const fs::path labels = trial_ / "bad.jsonl";
  std::ofstream(labels) << "{\"image\": \"000001.png\", \"p_W\": [1, 2, 3]}\n{\"image\": 3}\n";
  const fs::path out = trial_ / "never.json";
  r = Run("detect " + (trial_ / "eye" / "000001.png").string() + " --labels " + labels.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(labels.string() + ":2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
