// eyecatch detect as a user runs it: on a trial's eye frames with its timeline as labels (still, and
// with an exposure, perceived as in the loop), and on bad input (exit 2 naming the file and the key,
// nothing written).

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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
  const nlohmann::json out = nlohmann::json::parse(Slurp(json));
  // Every frame of the trial was measured in the loop (the default trial, gated there); offline,
  // ungated, the same pixels give a measurement for each of them too, scored against the timeline.
  const auto frames = std::distance(fs::directory_iterator(trial_ / "eye"), fs::directory_iterator{});
  EXPECT_EQ(out.at("frames").get<long>(), frames);
  EXPECT_EQ(out.at("measured").get<long>(), frames);
  EXPECT_GE(out.at("score").at("scored").get<long>(), frames - 2);
  EXPECT_GE(out.at("score").at("inside_3sigma_direction").get<double>(), 0.9);
  ASSERT_EQ(out.at("detections").size(), static_cast<std::size_t>(frames));
  for (const nlohmann::json& d : out.at("detections")) {
    EXPECT_EQ(d.at("z").size(), 3u);
    EXPECT_EQ(d.at("R").size(), 3u);
    EXPECT_EQ(d.at("p_W").size(), 3u);
    if (d.contains("truth")) {
      EXPECT_GE(d.at("truth").at("direction_error_deg").get<double>(), 0.0);
    }
  }
  // Without --out: the JSON on stdout.
  const RunResult p = Run("detect " + (trial_ / "eye" / "000003.png").string() + " --quiet");
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_EQ(nlohmann::json::parse(p.out).at("detections").size(), 1u);
}

TEST_F(Detect, LabelsAsJsonLinesToo) {
  const fs::path labels = trial_ / "labels.jsonl";
  // A wrong truth (half a metre off) for one frame: it is scored, and outside 3 sigma.
  std::ofstream(labels) << "{\"image\": \"000003.png\", \"p_W\": [5.0, 0.7, 1.6]}\n";
  const RunResult r = Run("detect " + (trial_ / "eye" / "000003.png").string() + " --labels " + labels.string() +
                          " --quiet --require-inside 0.5");
  EXPECT_EQ(r.code, 1) << r.err;  // the check failed
  const nlohmann::json out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out.at("score").at("scored").get<int>(), 1) << r.out.substr(0, 400);
  EXPECT_EQ(out.at("detections").at(0).at("truth").at("inside_3sigma").get<bool>(), false);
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

TEST_F(Detect, CocoResultsTakeTheirImageIdsFromTheAnnotations) {
  // A hand-made annotations.json for two of the frames (the dataset's layout: paths relative to it).
  const fs::path ann = trial_ / "annotations.json";
  std::ofstream(ann) << R"({"images": [{"id": 7, "file_name": "eye/000003.png"}, {"id": 9, "file_name": "eye/000004.png"}],
                           "categories": [{"id": 4, "name": "ball"}]})";
  const std::string two = " " + (trial_ / "eye" / "000003.png").string() + " " + (trial_ / "eye" / "000004.png").string();
  RunResult r = Run("detect" + two + " --format coco --annotations " + ann.string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto results = nlohmann::json::parse(r.out);
  ASSERT_EQ(results.size(), 2u) << r.out;
  EXPECT_EQ(results[0]["image_id"], 7);
  EXPECT_EQ(results[1]["image_id"], 9);
  // The box holds the detection's centre (COCO's pixel corner at 0: ours + 0.5); the score is a share.
  const auto full = nlohmann::json::parse(Run("detect " + (trial_ / "eye" / "000003.png").string() + " --quiet").out);
  const auto& c = full["detections"][0]["centre_px"];
  const auto& b = results[0]["bbox"];
  EXPECT_EQ(results[0]["category_id"], 4);
  EXPECT_GT(c[0].get<double>() + 0.5, b[0].get<double>());
  EXPECT_LT(c[0].get<double>() + 0.5, b[0].get<double>() + b[2].get<double>());
  EXPECT_GT(c[1].get<double>() + 0.5, b[1].get<double>());
  EXPECT_LT(c[1].get<double>() + 0.5, b[1].get<double>() + b[3].get<double>());
  EXPECT_GT(results[0]["score"].get<double>(), 0.0);
  EXPECT_LE(results[0]["score"].get<double>(), 1.0);
  // Run inside the dataset's directory, with relative paths, as a user would.
  const RunResult here = eyecatch::testing::RunCommand("cd " + trial_.string() + " && " + EYECATCH_EXE +
                                                       " detect eye/000004.png --format coco --annotations annotations.json --quiet");
  ASSERT_EQ(here.code, 0) << here.err;
  EXPECT_EQ(nlohmann::json::parse(here.out)[0]["image_id"], 9);

  // Bad input: exit 2, naming what is wrong; nothing written.
  const fs::path out = trial_ / "never_coco.json";
  r = Run("detect" + two + " --format coco --quiet --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--annotations"), std::string::npos) << r.err;
  r = Run("detect" + two + " --annotations " + ann.string() + " --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--format coco"), std::string::npos) << r.err;
  r = Run("detect " + (trial_ / "eye" / "000005.png").string() + " --format coco --annotations " + ann.string() +
          " --quiet --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("eye/000005.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(ann.string()), std::string::npos) << r.err;
  const fs::path no_ball = trial_ / "no_ball.json";
  std::ofstream(no_ball) << R"({"images": [], "categories": [{"id": 1, "name": "cup"}]})";
  r = Run("detect" + two + " --format coco --annotations " + no_ball.string() + " --quiet --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("ball"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// A trial's timeline.csv as rows of named fields.
std::vector<std::map<std::string, std::string>> ReadTimeline(const fs::path& path) {
  std::ifstream in(path);
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string item; std::getline(ss, item, ',');) f.push_back(item);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    return f;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

TEST(DetectWithAnExposure, StoredFramesArePerceivedAsInTheLoopAndScoredAtMidExposure) {
  // A 10 ms exposure: the ball streaks, and the frames carry the eye's pose at shutter open. Offline
  // (ungated) every frame gives the loop's blob to the timeline's printed digits, a measurement stamped
  // at mid-exposure, scored against the ball there (between two of the timeline's rows). No visual
  // delay, so that each frame's measurement is on its own row.
  const fs::path trial = fs::temp_directory_path() / ("eyecatch_detect_exposure_" + std::to_string(::getpid()));
  fs::remove_all(trial);
  RunResult r = eyecatch::testing::RunEyecatch(
      "catch --quiet --set duration_s=0.2 --set eye.exposure_s=0.01 --set perception.latency_s=0 --set output.video=false "
      "--set output.plots=false --out " + trial.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path json = trial / "detect.json";
  r = eyecatch::testing::RunEyecatch("detect " + (trial / "eye").string() + "/*.png --labels " +
                                     (trial / "timeline.csv").string() + " --quiet --out " + json.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto doc = nlohmann::json::parse(Slurp(json));
  std::map<std::string, std::map<std::string, std::string>> by_time;
  for (const auto& row : ReadTimeline(trial / "timeline.csv")) by_time[row.at("t_s")] = row;
  ASSERT_GE(doc["detections"].size(), 15u);
  int smeared = 0;
  for (const auto& d : doc["detections"]) {
    char t[32];
    std::snprintf(t, sizeof t, "%.6f", d["t_s"].get<double>());
    ASSERT_TRUE(by_time.count(t)) << t;
    const auto& row = by_time[t];
    SCOPED_TRACE(std::string("frame at ") + t);
    ASSERT_TRUE(d["measured"].get<bool>());
    EXPECT_NEAR(d["area_px"].get<double>(), std::stod(row.at("blob_area_px")), 1e-7 * d["area_px"].get<double>());
    EXPECT_NEAR(d["centre_px"][0].get<double>(), std::stod(row.at("blob_u")), 1e-6);
    EXPECT_NEAR(d["centre_px"][1].get<double>(), std::stod(row.at("blob_v")), 1e-6);
    EXPECT_NEAR(d["t_measured_s"].get<double>(), d["t_s"].get<double>() - 0.005, 1e-12);
    EXPECT_NEAR(d["t_measured_s"].get<double>(), std::stod(row.at("meas_t_s")), 1e-6);
    smeared += d["reason"] == "smeared";
    if (d.contains("truth")) {
      EXPECT_NEAR(d["truth"]["t_s"].get<double>(), d["t_measured_s"].get<double>(), 1e-12);
    }
  }
  EXPECT_GT(smeared, 0);  // the launch's streaks: the exposure was used
  // All but the first frame (its mid-exposure lies before the timeline's first row) are scored.
  EXPECT_EQ(doc["score"]["scored"].get<int>(), static_cast<int>(doc["detections"].size()) - 1);
  EXPECT_GE(doc["score"]["inside_3sigma_direction"].get<double>(), 0.9);
  EXPECT_GE(doc["score"]["inside_3sigma_range"].get<double>(), 0.9);
  // The streak is the swept cap's fit only: with perception.retinal_motion (which fits it), each frame's
  // retinal motion, scored against the ball's path from shutter open to close in the timeline.
  EXPECT_FALSE(doc.contains("streak_score"));
  for (const auto& d : doc["detections"]) EXPECT_FALSE(d.contains("streak"));
  r = eyecatch::testing::RunEyecatch("detect " + (trial / "eye").string() + "/*.png --labels " +
                                     (trial / "timeline.csv").string() + " --set perception.retinal_motion=true --quiet --out " +
                                     json.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto fitted = nlohmann::json::parse(Slurp(json));
  int streaks = 0, scored = 0, inside = 0;
  for (const auto& d : fitted["detections"]) {
    if (!d.contains("streak")) continue;
    const auto& s = d["streak"];
    ++streaks;
    EXPECT_NEAR(s["rate_rad_s"][0].get<double>(), s["d_azel_rad"][0].get<double>() / 0.01, 1e-9);
    if (!s.contains("truth")) continue;
    ++scored;
    inside += s["truth"]["inside_3sigma"].get<bool>();
    // The ball rises through the still eye's view at the launch: mostly in elevation.
    const auto& t = s["truth"]["d_azel_rad"];
    EXPECT_GT(std::abs(t[1].get<double>()), std::abs(t[0].get<double>()));
  }
  std::printf("streaks %d, scored %d, inside 3 sigma %d\n", streaks, scored, inside);
  EXPECT_GE(streaks, static_cast<int>(fitted["detections"].size()) / 2);
  EXPECT_EQ(fitted["streak_score"]["scored"].get<int>(), scored);
  EXPECT_GE(scored, streaks - 1);  // all but a streak from before the timeline's first row
  EXPECT_GE(fitted["streak_score"]["inside_3sigma"].get<double>(), 0.9);
  fs::remove_all(trial);
}

// A dim trial's frames carry their sensor's noise (eyecatch:light_level, eyecatch:read_noise_e): the
// observer knows its own retina, so `detect` perceives them as the loop did without being told, the
// same as with the scene's keys given (without them it would take the clean path, confidently wrong).
TEST(DetectInDimLight, TheFramesSensorIsTheObserversOwn) {
  const fs::path dir = fs::temp_directory_path() / ("eyecatch_detect_dim_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string dim = " --set eye.light_level=40 --set eye.read_noise_e=3";
  RunResult r = eyecatch::testing::RunEyecatch("catch --quiet --set duration_s=0.2 --set output.video=false --set "
                                               "output.plots=false" + dim + " --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::string frames;
  for (const auto& e : fs::directory_iterator(dir / "eye")) frames += " " + e.path().string();
  const RunResult own = eyecatch::testing::RunEyecatch("detect" + frames + " --quiet");
  const RunResult told = eyecatch::testing::RunEyecatch("detect" + frames + " --quiet" + dim);
  const RunResult clean = eyecatch::testing::RunEyecatch("detect" + frames + " --quiet --set eye.light_level=0");
  ASSERT_EQ(own.code, 0) << own.err;
  ASSERT_EQ(told.code, 0) << told.err;
  EXPECT_EQ(own.out, told.out);
  EXPECT_EQ(clean.out, own.out);  // light_level 0 gives no sensor: the frame's stands
  EXPECT_NE(Slurp(dir / "eye" / "000000.png").find("eyecatch:light_level"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace

// Two eyes offline: the other eye's frames of the same names give each measurement a range from
// disparity, fused with size's as in the loop; on the default throw (README, Two eyes) every frame is
// triangulated, inside 3 sigma, with the range error a tenth of size's.
TEST(DetectWithTwoEyes, TheOtherEyesFramesGiveTheRangeFromDisparity) {
  const fs::path trial = fs::temp_directory_path() / ("eyecatch_detect_two_eyes_" + std::to_string(::getpid()));
  fs::remove_all(trial);
  RunResult r = eyecatch::testing::RunEyecatch(
      "catch --quiet --set eye.binocular=true --set output.video=false --set output.plots=false --out " + trial.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string frames = (trial / "eye").string() + "/*.png --labels " + (trial / "timeline.csv").string();
  const fs::path one = trial / "one.json", two = trial / "two.json";
  r = eyecatch::testing::RunEyecatch("detect " + frames + " --quiet --out " + one.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = eyecatch::testing::RunEyecatch("detect " + frames + " --other-eye " + (trial / "eye_left").string() +
                                     " --quiet --out " + two.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto a = nlohmann::json::parse(Slurp(one)), b = nlohmann::json::parse(Slurp(two));
  const int n = b["frames"].get<int>();
  EXPECT_EQ(n, 77);
  EXPECT_EQ(b["measured"].get<int>(), n);
  int triangulated = 0;
  for (const auto& d : b["detections"]) {
    ASSERT_TRUE(d.contains("stereo")) << d["image"];
    if (!d["stereo"].contains("range_m")) continue;
    ++triangulated;
    // The fused range's sigma is below either cue's.
    EXPECT_LT(d["sigma_range_m"].get<double>(), d["stereo"]["sigma_m"].get<double>() + 1e-12);
  }
  EXPECT_EQ(triangulated, n);
  EXPECT_EQ(b["score"]["inside_3sigma_range"].get<double>(), 1.0);
  EXPECT_EQ(b["score"]["inside_3sigma_direction"].get<double>(), 1.0);
  const double size_only = a["score"]["median_range_error_rel"].get<double>();
  const double stereo = b["score"]["median_range_error_rel"].get<double>();
  std::printf("median range error: %.4f from size, %.4f with the other eye\n", size_only, stereo);
  EXPECT_NEAR(size_only, 0.041, 0.005);  // the README's 4.1% and 0.48%
  EXPECT_NEAR(stereo, 0.0048, 0.0008);
  // Bad input: no such directory, or a frame without its partner, names the argument and the file.
  r = eyecatch::testing::RunEyecatch("detect " + frames + " --other-eye " + (trial / "nowhere").string() + " --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--other-eye"), std::string::npos) << r.err;
  fs::remove(trial / "eye_left" / "000010.png");
  r = eyecatch::testing::RunEyecatch("detect " + frames + " --other-eye " + (trial / "eye_left").string() +
                                     " --quiet --out " + (trial / "partial.json").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("000010.png"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(trial / "partial.json"));
  fs::remove_all(trial);
}
