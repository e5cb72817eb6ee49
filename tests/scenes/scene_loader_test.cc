#include <filesystem>
#include <fstream>
#include <locale>
#include <span>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/error.h"
#include "scenes/scene_loader.h"

namespace eyecatch::scenes {
namespace {

// The InputError of loading `yaml` (with overrides), or a failure when it loads.
InputError LoadError(const std::string& yaml, std::vector<Override> overrides = {}) {
  try {
    LoadSceneText(yaml, "bad.yaml", overrides);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "loaded without error: " << yaml;
  return InputError("", "", "");
}

TEST(SceneLoader, DefaultSceneHasTheDesignKeys) {
  const Scene s = DefaultScene();
  EXPECT_EQ(s.name, "underhand-toss");
  EXPECT_EQ(s.ball.radius_m, 0.035);
  EXPECT_EQ(s.eye.camera, CameraKind::kFoveated);
  EXPECT_EQ(s.eye.width, 256);
  ASSERT_TRUE(s.ball.launch.velocity.has_value());
  EXPECT_TRUE(s.ball.launch.target.has_value());    // the velocity is derived from it
  EXPECT_GT(s.eye.mar0_arcmin, 0.0);                // derived from size and field of view
  EXPECT_TRUE(s.motor.saccades && s.motor.pursuit && s.motor.head);
}

TEST(SceneLoader, EveryKeyHasADefault) {
  const Scene s = LoadSceneText("name: minimal\n", "min.yaml");
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_TRUE(s.ball.launch.velocity.has_value());
}

TEST(SceneLoader, UnknownKeyNamesFileLineColumnAndKey) {
  const InputError e = LoadError("ball:\n  radius_m: 0.03\n  radus: 4\n");
  EXPECT_EQ(e.where(), "bad.yaml:3:3");
  EXPECT_EQ(e.key(), "ball.radus");
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
}

TEST(SceneLoader, WrongTypeAndRange) {
  InputError e = LoadError("ball:\n  radius_m: big\n");
  EXPECT_EQ(e.where(), "bad.yaml:2:13");
  EXPECT_EQ(e.key(), "ball.radius_m");
  e = LoadError("ball:\n  radius_m: -0.1\n");
  EXPECT_EQ(e.key(), "ball.radius_m");
  EXPECT_NE(std::string(e.what()).find("must be in"), std::string::npos);
  e = LoadError("eye:\n  image_size: [256]\n");
  EXPECT_EQ(e.key(), "eye.image_size");
  e = LoadError("ball:\n  radius_m: .nan\n");
  EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos);
  e = LoadError("motor:\n  saccades: maybe\n");
  EXPECT_EQ(e.key(), "motor.saccades");
  e = LoadError("eye:\n  camera: orthographic\n");  // fisheye is a camera now
  EXPECT_EQ(e.key(), "eye.camera");
  e = LoadError("ball: 3\n");
  EXPECT_EQ(e.key(), "ball");
}

TEST(SceneLoader, MalformedAndEmpty) {
  EXPECT_EQ(LoadError("ball: [1, 2\n").where().rfind("bad.yaml", 0), 0u);
  EXPECT_EQ(LoadError("").where(), "bad.yaml");
  EXPECT_NE(std::string(LoadError("a: " + std::string(100, '[')).what()).find("nesting"), std::string::npos);
  EXPECT_EQ(LoadError("seed: 1\nseed: 2\n").key(), "seed");  // duplicate
}

TEST(SceneLoader, CrossKeyRules) {
  EXPECT_EQ(LoadError("ball:\n  launch:\n    velocity: [1, 0, 1]\n    target: [0, 0, 1]\n").key(), "ball.launch");
  EXPECT_EQ(LoadError("ball:\n  launch:\n    position: [5, 0, -1]\n").key(), "ball.launch.position");
  EXPECT_EQ(LoadError("eye:\n  mar0_arcmin: 2\n  image_size: [128, 128]\n  fov_deg: 60\n").key(), "eye.mar0_arcmin");
}

TEST(SceneLoader, Mar0AndFieldOfViewFixTheImageSize) {
  const Scene s = LoadSceneText("eye:\n  mar0_arcmin: 4\n  fov_deg: 60\n", "x.yaml");
  EXPECT_EQ(s.eye.mar0_arcmin, 4.0);
  EXPECT_GT(s.eye.width, 100);
  EXPECT_EQ(s.eye.width, s.eye.height);
  // The size is rounded up to whole pixels; the field of view follows from it.
  EXPECT_GE(s.eye.fov_deg, 60.0);
  EXPECT_LT(s.eye.fov_deg, 62.0);
}

TEST(SceneLoader, OverridesApplyOnTopAndNameTheArgument) {
  const Override o1 = ParseOverride("perception.occlusions=[[0.3, 0.6]]");
  const Override o2 = ParseOverride("motor.saccades=false");
  const Scene s = DefaultScene(std::vector<Override>{o1, o2});
  ASSERT_EQ(s.perception.occlusions.size(), 1u);
  EXPECT_EQ(s.perception.occlusions[0].from_s, 0.3);
  EXPECT_FALSE(s.motor.saccades);
  const InputError e = LoadError("name: x\n", {ParseOverride("ball.radius_m=-2")});
  EXPECT_EQ(e.where(), "--set ball.radius_m=-2");
  EXPECT_EQ(e.key(), "ball.radius_m");
  EXPECT_EQ(LoadError("name: x\n", {ParseOverride("bal.radius_m=2")}).key(), "bal.radius_m");
  EXPECT_THROW(ParseOverride("ball.radius_m"), InputError);
  EXPECT_THROW(ParseOverride("=3"), InputError);
}

TEST(SceneLoader, Distractors) {
  const Scene s = LoadSceneText("world:\n  distractors:\n    - {position: [3, 1, 1.5], radius_m: 0.05}\n", "d.yaml");
  ASSERT_EQ(s.world.distractors.size(), 1u);
  EXPECT_EQ(s.world.distractors[0].radius_m, 0.05);
  EXPECT_EQ(s.world.distractors[0].color, BallOptions{}.color);
  const InputError e = LoadError("world:\n  distractors:\n    - {position: [3, 1, 1.5], size: 2}\n");
  EXPECT_EQ(e.key(), "world.distractors[0].size");
  EXPECT_EQ(e.where(), "bad.yaml:3:31");
  EXPECT_EQ(LoadError("world:\n  distractors:\n    - {radius_m: 0.05}\n").key(), "world.distractors[0].position");
}

TEST(SceneLoader, WorldAppearance) {
  const Scene d = DefaultScene();  // the textures as they are
  EXPECT_EQ(d.world.ground_color, Eigen::Vector3d::Ones());
  EXPECT_EQ(d.world.wall_color, Eigen::Vector3d::Ones());
  EXPECT_EQ(d.world.texture_scale, 1.0);
  const Scene s = LoadSceneText(
      "world:\n  ground_color: [0.5, 1, 2]\n  wall_color: [0, 0.3, 1.5]\n  texture_scale: 2.5\n"
      "vary:\n  ground_color_jitter: 0.2\n  wall_color_jitter: 0.1\n  texture_scale: [0.5, 2]\n",
      "w.yaml");
  EXPECT_EQ(s.world.ground_color, Eigen::Vector3d(0.5, 1, 2));
  EXPECT_EQ(s.world.wall_color, Eigen::Vector3d(0, 0.3, 1.5));
  EXPECT_EQ(s.world.texture_scale, 2.5);
  EXPECT_EQ(s.vary.ground_color_jitter, 0.2);
  EXPECT_EQ(s.vary.wall_color_jitter, 0.1);
  EXPECT_EQ(s.vary.texture_scale, (std::vector<double>{0.5, 2}));
  EXPECT_EQ(ToYaml(LoadSceneText(ToYaml(s), "echo.yaml")), ToYaml(s));
  InputError e = LoadError("world:\n  wall_color: [1, 3, 1]\n");
  EXPECT_EQ(e.key(), "world.wall_color");
  EXPECT_EQ(e.where(), "bad.yaml:2:19");
  EXPECT_EQ(LoadError("world:\n  ground_color: [1, -0.1, 1]\n").key(), "world.ground_color");
  EXPECT_EQ(LoadError("world:\n  texture_scale: 0\n").key(), "world.texture_scale");
  EXPECT_EQ(LoadError("vary:\n  ground_color_jitter: 1.5\n").key(), "vary.ground_color_jitter");
  EXPECT_EQ(LoadError("vary:\n  wall_color_jitter: -0.1\n").key(), "vary.wall_color_jitter");
  e = LoadError("vary:\n  texture_scale: [2, 1]\n");
  EXPECT_EQ(e.key(), "vary.texture_scale");
  EXPECT_NE(std::string(e.what()).find("min must not exceed max"), std::string::npos);
  EXPECT_EQ(LoadError("vary:\n  texture_scale: [0.01, 1]\n").key(), "vary.texture_scale");
}

TEST(SceneLoader, ResolvedSceneReloadsToTheSameScene) {
  const Scene s = DefaultScene();
  const std::string yaml = ToYaml(s);
  const Scene again = LoadSceneText(yaml, "echo.yaml");
  EXPECT_EQ(ToYaml(again), yaml);
  EXPECT_FALSE(DescribeKeys().empty());
}

// Text that YAML would read differently if it were written as it is: each survives ToYaml and a reload.
TEST(SceneLoader, TextSurvivesASaveAndReload) {
  for (const std::string name : {"two\nlines", "key: value", "say \"hi\" and 'bye'", "  leading space", "trailing  ",
                                 "# not a comment", "[not, a, list]", "null", "true", "back\\slash", "tab\there",
                                 "d\xc3\xa9j\xc3\xa0 vu", ""}) {
    Scene s = DefaultScene();
    s.name = name;
    const std::string yaml = ToYaml(s);
    const Scene again = LoadSceneText(yaml, "echo.yaml");
    EXPECT_EQ(again.name, name) << yaml.substr(0, yaml.find("seed:"));
    EXPECT_EQ(ToYaml(again), yaml);
  }
}

// Every kind of value, away from its default, reloads to the same scene.
TEST(SceneLoader, NonDefaultValuesSurviveASaveAndReload) {
  const Scene s = LoadSceneText(
      "name: 'odd: \"scene\"'\n"
      "character: {hand: left, initial_fixation: [1, 2, 1.5]}\n"
      "eye: {camera: fisheye, image_size: [64, 48], fov_deg: 120}\n"
      "perception: {noise_model: image, occlusions: [[0.3, 0.6], [1, 1.25]]}\n"
      "estimator: {filter: kf}\n"
      "ball: {launch: {target: [0.3, -0.2, 1.1], flight_time_s: 0.9}}\n"
      "world: {distractors: [{position: [3, 1, 1.5], radius_m: 0.05, color: [0.1, 0.2, 0.3]}]}\n"
      "vary: {flight_time_s: [0.8, 1.1], ball_color_jitter: 0.05}\n"
      "output: {video: false}\n",
      "odd.yaml");
  const std::string yaml = ToYaml(s);
  const Scene again = LoadSceneText(yaml, "echo.yaml");
  EXPECT_EQ(ToYaml(again), yaml);
  EXPECT_EQ(again.name, "odd: \"scene\"");
  EXPECT_EQ(again.character.hand, Side::kLeft);
  EXPECT_EQ(again.character.initial_fixation, Eigen::Vector3d(1, 2, 1.5));
  EXPECT_EQ(again.eye.camera, CameraKind::kFisheye);
  EXPECT_EQ(again.eye.width, 64);
  EXPECT_EQ(again.eye.height, 48);
  EXPECT_EQ(again.perception.noise_model, NoiseModel::kImage);
  ASSERT_EQ(again.perception.occlusions.size(), 2u);
  EXPECT_EQ(again.perception.occlusions[1].to_s, 1.25);
  EXPECT_EQ(again.estimator.filter, FilterKind::kKf);
  EXPECT_EQ(*again.ball.launch.velocity, *s.ball.launch.velocity);  // derived from the target, bit for bit
  ASSERT_EQ(again.world.distractors.size(), 1u);
  EXPECT_EQ(again.world.distractors[0].color, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(again.vary.flight_time_s, (std::vector<double>{0.8, 1.1}));
  EXPECT_FALSE(again.output.video);
  // The derived velocity is echoed as a comment, not a key (with the target it would over-determine the throw).
  EXPECT_NE(yaml.find("# velocity: ["), std::string::npos) << yaml;
}

// Inputs the fuzzer found or that probe the parser's limits: each loads or is an InputError.
TEST(SceneLoader, FuzzRegressionsLoadOrFailCleanly) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(EYECATCH_SOURCE_DIR "/tests/fuzz/regressions")) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    try {
      LoadSceneText(text.str(), entry.path().filename().string());
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().rfind(entry.path().filename().string(), 0), 0u) << e.what();
    }
    ++n;
  }
  EXPECT_GE(n, 5);
}

// Scene numbers read the same under a locale with a decimal comma (where one is installed): strtod
// would stop at the '.' of 0.04 and report "expected a number".
TEST(SceneLoader, NumbersDoNotDependOnTheLocale) {
  std::string comma;
  for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8"}) {
    try {
      std::locale l(name);
      comma = name;
      break;
    } catch (const std::runtime_error&) {
    }
  }
  if (comma.empty()) GTEST_SKIP() << "no locale with a decimal comma is installed (e.g. de_DE.UTF-8)";
  const std::locale before = std::locale::global(std::locale(comma));
  double radius = 0.0, time = 0.0;
  std::string error;
  try {
    const Override set{"duration_s", "1.25"};
    const Scene s = LoadSceneText("ball:\n  radius_m: 0.04\n", "locale.yaml", std::span<const Override>(&set, 1));
    radius = s.ball.radius_m;
    time = s.duration_s;
  } catch (const InputError& e) {
    error = e.what();
  }
  std::locale::global(before);
  EXPECT_EQ(error, "");
  EXPECT_EQ(radius, 0.04);
  EXPECT_EQ(time, 1.25);
}

}  // namespace
}  // namespace eyecatch::scenes
