// The eyecatch program as a user runs it: exit codes, messages, and the files a trial writes.

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/frame_metadata.h"
#include "render/image_io.h"
#include "render/internal/embree_isa.h"

#include "tests/e2e/run_eyecatch.h"
#include "tests/sanitizer.h"
#include "tests/render/video_probe.h"

namespace {

namespace fs = std::filesystem;

using eyecatch::testing::RunResult;
using eyecatch::testing::Slurp;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("eyecatch_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunResult Eyecatch(const std::string& args) { return eyecatch::testing::RunEyecatch(args); }
  fs::path Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(Cli, CatchWritesTheTrialOutputs) {
  const fs::path out = dir_ / "trial";
  // The third-person video small: its frames are checked by count and codec, not by content. Under the
  // sanitizers no plots: the palm's decomposition drawn in them is most of a minute of Ceres there
  // (motor_test fits decompositions under them; PlotsAreDrawn checks the plots here).
  const RunResult r = Eyecatch(std::string("catch --quiet --set third_person.image_size=[96,64]") +
                               (kUnderAsan ? " --set output.plots=false" : "") + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("caught at"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("saccades"), std::string::npos);
  const nlohmann::json trial = nlohmann::json::parse(Slurp(out / "trial.json"));
  EXPECT_EQ(trial.at("caught"), true);
  EXPECT_EQ(trial.at("outcome"), "caught");
  EXPECT_EQ(trial.at("outcome_reason"), "");
  for (const char* key : {"catch_time_s", "apex_time_s", "decision_time_s", "contact_time_s", "contact_distance_m",
                          "sim_time_s", "wall_s"}) {
    EXPECT_TRUE(trial.at(key).is_number()) << key;
  }
  EXPECT_LT(trial.at("apex_time_s").get<double>(), trial.at("catch_time_s").get<double>());
  EXPECT_GT(trial.at("frames").get<int>(), 50);
  ASSERT_FALSE(trial.at("saccades").empty());
  for (const nlohmann::json& s : trial.at("saccades")) {
    EXPECT_GE(s.at("onset_s").get<double>(), 0.0);
    EXPECT_GT(s.at("amplitude_deg").get<double>(), 0.0);
  }
  EXPECT_TRUE(trial.at("head_submovements").is_array());
  ASSERT_FALSE(trial.at("hand_submovements").empty());
  EXPECT_TRUE(trial.at("hand_submovements").at(0).at("b_m").is_array());
  EXPECT_LT(trial.at("estimator").at("position_rmse_m").get<double>(), 0.5);
  EXPECT_GT(trial.at("estimator").at("nees_mean").get<double>(), 0.0);
  for (const char* key : {"render_s", "perception_s", "estimator_s", "motor_s", "output_s"}) {
    EXPECT_GE(trial.at("timing").at(key).get<double>(), 0.0) << key;
  }
  const std::string isa = eyecatch::ToString(eyecatch::render::internal::ChosenIsa());
  EXPECT_EQ(trial.value("embree_isa", ""), isa);  // the ISA that rendered the trial
  const std::string csv = Slurp(out / "timeline.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  for (const char* col : {"t_s", "ball_x", "ball_y", "ball_z", "est_x", "est_y", "est_z", "est_sigma_m", "meas",
                          "meas_reason", "ball_ecc_deg", "blob_area_px", "gaze_az_deg", "gaze_el_deg", "hand_x",
                          "hand_y", "hand_z", "phase"}) {
    EXPECT_NE(("," + header + ",").find(std::string(",") + col + ","), std::string::npos) << col;
  }
  const auto rows = std::count(csv.begin(), csv.end(), '\n') - 1;
  const auto frames = std::distance(fs::directory_iterator(out / "eye"), fs::directory_iterator{});
  EXPECT_EQ(frames, rows);
  // view.mp4: H.264 that browsers play, one frame per 20 ms slot of the timeline (the first tick in it).
  std::set<long> slots;
  std::istringstream rows_in(csv.substr(csv.find('\n') + 1));
  for (std::string row; std::getline(rows_in, row);) slots.insert(std::lround(std::floor(std::stod(row) / 0.02 + 1e-6)));
  const eyecatch::testing::VideoProbe video = eyecatch::testing::ProbeVideo((out / "view.mp4").string());
  EXPECT_EQ(video.fourcc, "avc1");
  EXPECT_EQ(video.frames, static_cast<int>(slots.size()));
  EXPECT_GT(video.frames, 20);
  if (!video.ffprobe.empty()) {
    EXPECT_NE(video.ffprobe.find("codec_name=h264\n"), std::string::npos) << video.ffprobe;
    EXPECT_NE(video.ffprobe.find("pix_fmt=yuv420p\n"), std::string::npos) << video.ffprobe;
  }
  EXPECT_TRUE(fs::exists(out / "scene.yaml"));
  EXPECT_EQ(fs::exists(out / "hand_decomposition.json"), !kUnderAsan);  // the palm's fitted submovements, for the plot
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
  }
}

// The eye frames in DIR/eye (PNGs only: a user's other files there are not frames).
long EyeFrames(const fs::path& dir) {
  long n = 0;
  if (!fs::is_directory(dir / "eye")) return 0;
  for (const auto& e : fs::directory_iterator(dir / "eye")) n += e.path().extension() == ".png";
  return n;
}

long TimelineRows(const fs::path& dir) {
  const std::string csv = Slurp(dir / "timeline.csv");
  return static_cast<long>(std::count(csv.begin(), csv.end(), '\n')) - 1;
}

TEST_F(Cli, CatchReplacesItsOwnPreviousOutputsAndNothingElse) {
  EYECATCH_SKIP_UNDER_ASAN("a second full catch (two minutes under the sanitizers); CatchWritesTheTrialOutputs runs one there");
  const std::string scene = std::string(EYECATCH_SOURCE_DIR) + "/tests/data/small_batch.yaml";
  const fs::path out = dir_ / "trial";
  fs::create_directories(out / "eye");
  std::ofstream(out / "notes.txt") << "mine";
  std::ofstream(out / "eye" / "notes.txt") << "mine too";
  RunResult r = Eyecatch("catch " + scene + " --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const long first_frames = EyeFrames(out);
  ASSERT_EQ(first_frames, TimelineRows(out));
  ASSERT_TRUE(fs::exists(out / "view.mp4"));
  ASSERT_TRUE(fs::exists(out / "hand_decomposition.json"));
  ASSERT_TRUE(fs::exists(out / "motion.bvh"));
  std::ofstream(out / "report.html") << "the page eyecatch report made of the first run";

  // Fewer frames, no video, no plots: only this run's outputs are left.
  r = Eyecatch("catch " + scene + " --set duration_s=0.6 --set output.video=false --set output.plots=false --quiet --out " +
               out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(EyeFrames(out), first_frames);
  EXPECT_EQ(EyeFrames(out), TimelineRows(out));
  for (const char* gone : {"view.mp4", "hand_decomposition.json", "hand_decomposition.csv", "trial.png", "report.html"}) {
    EXPECT_FALSE(fs::exists(out / gone)) << gone;
  }

  // No eye frames at all: none of the earlier ones stay.
  r = Eyecatch("catch " + scene + " --set output.eye_frames=false --set output.video=false --set output.plots=false"
               " --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(EyeFrames(out), 0);
  EXPECT_EQ(Slurp(out / "notes.txt"), "mine");
  EXPECT_EQ(Slurp(out / "eye" / "notes.txt"), "mine too");
  EXPECT_TRUE(fs::exists(out / "trial.json"));
}

// Single-quoted for the shell that RunEyecatch goes through.
std::string ShellQuoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

TEST_F(Cli, PlotsAreDrawnIntoADirectoryWhateverItsName) {
  EYECATCH_SKIP_UNDER_ASAN("a second full catch (two minutes under the sanitizers); CatchWritesTheTrialOutputs runs one there");
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3 to draw plots";
  const std::string scene = std::string(EYECATCH_SOURCE_DIR) + "/tests/data/small_batch.yaml";
  // A name a shell would split, unquote or expand: the plot script must get it as it is.
  const fs::path out = dir_ / "it's \"$(touch pwned)\" `touch pwned` here";
  const RunResult r = Eyecatch("catch " + scene + " --set output.video=false --set output.eye_frames=false --quiet --out " +
                               ShellQuoted(out.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out / "trial.png"));
  EXPECT_FALSE(fs::exists("pwned"));
  EXPECT_FALSE(fs::exists(dir_ / "pwned"));
}

TEST_F(Cli, NonFiniteStateEndsTheTrialAsANumericalFailure) {
  for (const char* fault : {"gaze@0.4", "hand_target@0.3"}) {
    const fs::path out = dir_ / (std::string("nan_") + fault);
    const RunResult r = Eyecatch(std::string("catch --quiet --set output.video=false --set output.plots=false --out ") +
                                 out.string() + " --inject-fault " + fault);
    EXPECT_EQ(r.code, 1) << r.out << r.err;  // a failed run, not a crash
    EXPECT_NE(r.out.find("numerical failure"), std::string::npos) << r.out;
    const nlohmann::json trial = nlohmann::json::parse(Slurp(out / "trial.json"));
    EXPECT_EQ(trial.value("outcome", ""), "numerical_failure");
    EXPECT_NE(trial.value("outcome_reason", "").find("not finite at t = "), std::string::npos) << trial.dump();
    EXPECT_EQ(trial.value("caught", true), false);
  }
}

TEST_F(Cli, BadSceneExitsWithTwoNamingFileLineAndKey) {
  struct Case {
    std::string yaml, expect_where, expect_key;
  };
  const std::vector<Case> cases = {
      {"ball:\n  radius_m: 0.03\n  colour: [1, 0, 0]\n", ":3:3", "ball.colour"},
      {"ball:\n  radius_m: large\n", ":2:13", "ball.radius_m"},
      {"ball:\n  radius_m: -0.035\n", ":2:13", "ball.radius_m"},
      {"eye:\n  image_size: [256, 256, 3]\n", ":2:15", "eye.image_size"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path scene = Write("bad" + std::to_string(i) + ".yaml", cases[i].yaml);
    const fs::path out = dir_ / ("out" + std::to_string(i));
    const RunResult r = Eyecatch("catch " + scene.string() + " --quiet --out " + out.string());
    EXPECT_EQ(r.code, 2) << cases[i].yaml;
    EXPECT_NE(r.err.find(scene.string() + cases[i].expect_where), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("'" + cases[i].expect_key + "'"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "output written for a bad scene";
  }
}

TEST_F(Cli, BadArgumentsExitWithTwo) {
  RunResult r = Eyecatch("catch --set ball.radius_m --quiet --out " + (dir_ / "o").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--set"), std::string::npos) << r.err;
  r = Eyecatch("catch --set ball.radius_m=abc --quiet --out " + (dir_ / "o").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("ball.radius_m"), std::string::npos) << r.err;
  r = Eyecatch("catch " + (dir_ / "missing.yaml").string() + " --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.yaml"), std::string::npos) << r.err;
  r = Eyecatch("juggle");
  EXPECT_EQ(r.code, 2);
  r = Eyecatch("catch --threads -3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--threads"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "o"));
  EXPECT_EQ(Eyecatch("--help").code, 0);
  EXPECT_EQ(Eyecatch("catch --help").code, 0);
}

// A CSV of three known minimum-jerk bells (onsets 0.1, 0.35, 0.6 s) as any recording would give it.
std::string ThreeBells() {
  std::string csv = "time,speed,other\n";
  const double t0[3] = {0.10, 0.35, 0.60}, T[3] = {0.40, 0.30, 0.45}, a[3] = {0.30, 0.15, 0.25};
  for (int k = 0; k <= 120; ++k) {
    const double t = 0.01 * k;
    double v = 0;
    for (int i = 0; i < 3; ++i) {
      const double s = (t - t0[i]) / T[i];
      if (s > 0 && s < 1) v += a[i] * 30 * s * s * (1 - s) * (1 - s) / T[i];
    }
    csv += std::to_string(t) + "," + std::to_string(v) + ",x\n";
  }
  return csv;
}

TEST_F(Cli, DecomposeFitsAnyCsvWithATimeColumn) {
  const fs::path csv = Write("bells.csv", ThreeBells());
  const fs::path out = dir_ / "dec";
  const RunResult r = Eyecatch("decompose " + csv.string() + " --time time --signal speed --submovements 3 --no-plot --out " +
                               out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("residual"), std::string::npos) << r.out;
  const nlohmann::json json = nlohmann::json::parse(Slurp(out / "decomposition.json"));
  EXPECT_LT(json.at("residual").at("rms").get<double>(), 1e-3);
  // The onsets, in order (the JSON lists them by onset), with the bells' durations and amplitudes.
  std::vector<double> onsets;
  for (const nlohmann::json& s : json.at("submovements")) {
    onsets.push_back(s.at("onset_s").get<double>());
    EXPECT_GT(s.at("duration_s").get<double>(), 0.25) << s.dump();
    EXPECT_GT(s.at("amplitude").get<double>(), 0.1) << s.dump();
  }
  ASSERT_EQ(onsets.size(), 3u) << json.dump();
  EXPECT_NEAR(onsets[0], 0.10, 0.01);
  EXPECT_NEAR(onsets[1], 0.35, 0.01);
  EXPECT_NEAR(onsets[2], 0.60, 0.01);
  const std::string fit = Slurp(out / "decomposition.csv");
  EXPECT_EQ(fit.substr(0, fit.find('\n')), "time,speed,fit_speed,recorded_speed,fit_total_speed,sub_1_speed,sub_2_speed,sub_3_speed");
}

TEST_F(Cli, DecomposeBadCsvExitsWithTwoNamingFileLineAndColumn) {
  struct Case {
    std::string csv, args, expect;
  };
  const std::vector<Case> cases = {
      {"t_s,hand_speed\n0,0\n0.01,fast\n", "--signal hand_speed --submovements 1", ":3:6: key 'hand_speed'"},
      {"t_s,hand_speed\n0,0\n0.01,0.1\n", "--signal palm_speed --submovements 1", ":1:1: key 'palm_speed'"},
      {"t_s,hand_speed\n0,0\n0.01,0.1\n0.005,0.2\n", "--signal hand_speed --submovements 1", ":4:1: key 't_s'"},
      {"t_s,hand_speed\n0,0\n0.01\n", "--signal hand_speed --submovements 1", ":3:5: key 'hand_speed'"},
      {"", "--signal hand_speed --submovements 1", "empty"},
      {"t_s,hand_speed\n0,0\n0.01,0.1\n0.02,0.2\n", "--signal hand_speed --submovements 2", "--submovements"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path csv = Write("bad" + std::to_string(i) + ".csv", cases[i].csv);
    const fs::path out = dir_ / ("out" + std::to_string(i));
    const RunResult r = Eyecatch("decompose " + csv.string() + " " + cases[i].args + " --no-plot --out " + out.string());
    EXPECT_EQ(r.code, 2) << cases[i].csv;
    EXPECT_NE(r.err.find(cases[i].expect), std::string::npos) << r.err;
    if (cases[i].expect.front() == ':') {
      EXPECT_NE(r.err.find(csv.string() + cases[i].expect), std::string::npos) << r.err;
    }
    EXPECT_FALSE(fs::exists(out)) << "output written for bad input";
  }
  EXPECT_EQ(Eyecatch("decompose " + (dir_ / "missing.csv").string() + " --signal v --submovements 1").code, 2);
  EXPECT_EQ(Eyecatch("decompose --help").code, 0);
}

TEST_F(Cli, RenderWritesAFrameAndItsAovsWithMetadata) {
  const std::string scene = std::string(EYECATCH_SOURCE_DIR) + "/scenes/default.yaml";
  const fs::path png = dir_ / "frames" / "eye.png", third = dir_ / "frames" / "view.png";
  RunResult r = Eyecatch("--threads 2 render " + scene + " --time 0.4 --out " + png.string() + " --third-person " +
                         third.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ball at (127."), std::string::npos) << r.out;  // looking at the ball: the fovea
  for (const fs::path& p : {png, dir_ / "frames" / "eye.depth.exr", dir_ / "frames" / "eye.ids.exr", third}) {
    EXPECT_TRUE(fs::exists(p)) << p;
  }
  eyecatch::Attributes attributes;
  const eyecatch::ImageRgb8 image = eyecatch::render::ReadRgb8(png.string(), &attributes);
  const eyecatch::FrameMetadata md = eyecatch::FrameMetadata::FromAttributes(attributes, png.string());
  EXPECT_EQ(md.camera.model, eyecatch::CameraKind::kFoveated);
  EXPECT_EQ(md.embree_isa, eyecatch::ToString(eyecatch::render::internal::ChosenIsa()));  // the best this CPU runs, or the pinned one
  EXPECT_DOUBLE_EQ(md.t_s, 0.4);
  // The fovea sees the orange ball.
  const std::uint8_t* c = &image.at(image.width() / 2, image.height() / 2, 0);
  EXPECT_GT(c[0], c[1]);
  EXPECT_GT(c[1], c[2]);
  // The same frame again: the same bytes, with another thread count.
  const fs::path again = dir_ / "again.png";
  r = Eyecatch("--threads 1 render " + scene + " --time 0.4 --out " + again.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Slurp(again), Slurp(png));
  // A gaze by angles, and one by a point.
  EXPECT_EQ(Eyecatch("render " + scene + " --time 0.4 --gaze 10,5 --out " + (dir_ / "g1.png").string()).code, 0);
  EXPECT_EQ(Eyecatch("render " + scene + " --time 0.4 --gaze 8,0,1.5 --out " + (dir_ / "g2.png").string()).code, 0);
}

TEST_F(Cli, RenderRejectsBadArgumentsAndWritesNothing) {
  const std::string scene = std::string(EYECATCH_SOURCE_DIR) + "/scenes/default.yaml";
  const fs::path png = dir_ / "bad.png";
  for (const std::string args : {"--time 0.4 --gaze 1,2,3,4", "--time 0.4 --gaze up", "--time 99", "--time 0.4 --gaze 0,100",
                                  "--time 0.4 --saccade-from 1,2,3"}) {
    const RunResult r = Eyecatch("render " + scene + " " + args + " --out " + png.string());
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find("argument --"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(png)) << args;
  }
  EXPECT_EQ(Eyecatch("render " + scene + " --time 0.4 --out " + (dir_ / "x.jpg").string()).code, 2);
  EXPECT_EQ(Eyecatch("render --time 0.4 --out " + png.string()).code, 2);  // SCENE is required
}

}  // namespace
