// The table of bad inputs: every one exits with code 2, names the file (with line and column) or the
// argument, and the key, and writes nothing.

#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

struct Case {
  std::string name;
  std::string scene;                 // written to <dir>/<name>.yaml when not empty
  std::string args;                  // after the program; {scene} and {out} are replaced
  std::vector<std::string> expect;   // substrings of stderr ({scene} replaced)
};

// Test names in ctest show the case's name, not its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = {
      // Malformed YAML.
      {"unclosed_list", "ball:\n  color: [1, 0, 0\n", "catch {scene} --out {out}", {"{scene}:", "malformed YAML"}},
      {"bad_indent", "ball:\n  radius_m: 0.03\n    color: [1, 0, 0]\n", "catch {scene} --out {out}", {"{scene}:", "malformed YAML"}},
      {"tab_indent", "ball:\n\tradius_m: 0.03\n", "catch {scene} --out {out}", {"{scene}:"}},
      {"not_a_map", "- 1\n- 2\n", "catch {scene} --out {out}", {"{scene}:1:1", "map of keys"}},
      {"duplicate_key", "seed: 1\nseed: 2\n", "catch {scene} --out {out}", {"{scene}:2:1", "'seed'", "duplicate"}},
      // Unknown keys.
      {"unknown_top", "sed: 1\n", "catch {scene} --out {out}", {"{scene}:1:1", "'sed'", "unknown key", "did you mean 'seed'"}},
      {"unknown_nested", "motor:\n  sacades: false\n", "catch {scene} --out {out}", {"{scene}:2:3", "'motor.sacades'"}},
      {"unknown_distractor_key", "world:\n  distractors: [{position: [3, 1, 1], size: 1}]\n", "catch {scene} --out {out}",
       {"{scene}:2:", "'world.distractors[0].size'"}},
      // Wrong types.
      {"number_as_text", "ball:\n  radius_m: small\n", "catch {scene} --out {out}", {"{scene}:2:13", "'ball.radius_m'", "expected a number"}},
      {"list_as_number", "eye:\n  fov_deg: [90]\n", "catch {scene} --out {out}", {"{scene}:2:12", "'eye.fov_deg'"}},
      {"bool_as_text", "motor:\n  head: sometimes\n", "catch {scene} --out {out}", {"{scene}:2:9", "'motor.head'"}},
      {"vector_too_short", "ball:\n  color: [1, 0]\n", "catch {scene} --out {out}", {"{scene}:2:10", "'ball.color'", "3 numbers"}},
      {"section_as_value", "ball: 0.035\n", "catch {scene} --out {out}", {"{scene}:1:7", "'ball'"}},
      {"null_value", "duration_s:\n", "catch {scene} --out {out}", {"{scene}:", "'duration_s'"}},
      {"choice", "eye:\n  camera: fisheye9\n", "catch {scene} --out {out}", {"{scene}:2:11", "'eye.camera'", "foveated | pinhole"}},
      // NaN and infinity.
      {"nan", "ball:\n  radius_m: .nan\n", "catch {scene} --out {out}", {"{scene}:2:13", "'ball.radius_m'", "finite"}},
      {"inf", "duration_s: .inf\n", "catch {scene} --out {out}", {"{scene}:1:13", "'duration_s'", "finite"}},
      {"nan_in_vector", "ball:\n  launch:\n    position: [5, nan, 1.4]\n", "catch {scene} --out {out}",
       {"{scene}:3:", "'ball.launch.position'", "finite"}},
      // Negative or absurd sizes.
      {"world_color_out_of_range", "world:\n  wall_color: [1, 3, 1]\n", "catch {scene} --out {out}",
       {"{scene}:2:19", "'world.wall_color'", "must be in"}},
      {"zero_texture_scale", "world:\n  texture_scale: 0\n", "catch {scene} --out {out}",
       {"{scene}:2:18", "'world.texture_scale'", "must be in"}},
      {"negative_radius", "ball:\n  radius_m: -0.035\n", "catch {scene} --out {out}", {"{scene}:2:13", "'ball.radius_m'", "must be in"}},
      {"zero_image", "eye:\n  image_size: [0, 256]\n", "catch {scene} --out {out}", {"{scene}:2:16", "'eye.image_size'"}},
      {"huge_image", "eye:\n  image_size: [100000, 256]\n", "catch {scene} --out {out}", {"{scene}:2:16", "'eye.image_size'"}},
      {"fractional_spp", "eye:\n  samples_per_pixel: 2.5\n", "catch {scene} --out {out}", {"{scene}:2:22", "'eye.samples_per_pixel'", "integer"}},
      {"absurd_duration", "duration_s: 1e9\n", "catch {scene} --out {out}", {"{scene}:1:13", "'duration_s'"}},
      // The person's keys: ranges and types like every key.
      {"suppression_too_long", "perception:\n  suppression_after_s: 2\n", "catch {scene} --out {out}",
       {"{scene}:2:24", "'perception.suppression_after_s'", "must be in"}},
      {"falling_sigmas_text", "motor:\n  falling_sigmas: many\n", "catch {scene} --out {out}",
       {"{scene}:2:19", "'motor.falling_sigmas'", "expected a number"}},
      {"observer_choice", "perception:\n  noise_model: human\n", "catch {scene} --out {out}",
       {"{scene}:2:16", "'perception.noise_model'", "neural | image"}},
      {"mar0_needs_huge_image", "eye:\n  mar0_arcmin: 0.05\n  fov_deg: 160\n", "catch {scene} --out {out}", {"{scene}", "'eye.mar0_arcmin'"}},
      {"two_of_three", "eye:\n  mar0_arcmin: 2\n  image_size: [128, 128]\n  fov_deg: 60\n", "catch {scene} --out {out}",
       {"{scene}", "'eye.mar0_arcmin'", "two of"}},
      // Impossible launches.
      {"underground_launch", "ball:\n  launch:\n    position: [5, 0, -0.5]\n", "catch {scene} --out {out}",
       {"{scene}", "'ball.launch.position'", "below the ground"}},
      {"underground_target", "ball:\n  launch:\n    target: [0.3, 0, -1]\n", "catch {scene} --out {out}",
       {"{scene}", "'ball.launch.target'", "below the ground"}},
      {"velocity_and_target", "ball:\n  launch:\n    velocity: [-4, 0, 5]\n    target: [0.3, 0, 1]\n", "catch {scene} --out {out}",
       {"{scene}", "'ball.launch'", "not both"}},
      {"unreachable_target", "ball:\n  drag_coefficient: 2.0\n  mass_kg: 0.001\n  launch:\n    target: [-90, 0, 1]\n    flight_time_s: 0.2\n",
       "catch {scene} --out {out}", {"{scene}", "'ball.launch.target'", "no ballistic flight"}},
      {"feet_in_the_air", "character:\n  position: [0, 0, 1]\n", "catch {scene} --out {out}", {"{scene}", "'character.position'"}},
      {"bad_interval", "perception:\n  occlusions: [[0.6, 0.3]]\n", "catch {scene} --out {out}", {"{scene}:2:", "'perception.occlusions'"}},
      // Empty and unreadable files, deep nesting.
      {"empty_file", "\n", "catch {scene} --out {out}", {"{scene}", "empty scene"}},
      {"missing_file", "", "catch {dir}/no_such_scene.yaml --out {out}", {"no_such_scene.yaml", "cannot open"}},
      {"directory_as_scene", "", "catch {dir} --out {out}", {"{dir}"}},
      {"deep_nesting", "ball: " + std::string(2000, '[') + std::string(2000, ']') + "\n", "catch {scene} --out {out}",
       {"{scene}:1:", "nesting"}},
      // Bad --set syntax.
      {"set_without_value", "", "catch --set ball.radius_m --out {out}", {"--set ball.radius_m", "key=value"}},
      {"set_unknown_key", "", "catch --set ball.radus_m=0.03 --out {out}", {"--set ball.radus_m=0.03", "'ball.radus_m'", "did you mean"}},
      {"set_bad_value", "", "catch --set ball.radius_m=-1 --out {out}", {"--set ball.radius_m=-1", "'ball.radius_m'"}},
      {"set_bad_list", "", "catch --set perception.occlusions=[[0.3 --out {out}", {"--set perception.occlusions", "malformed"}},
      {"set_bad_key_chars", "", "catch --set 'ball radius=1' --out {out}", {"--set ball radius=1"}},
      // Bad command-line arguments.
      {"shard_syntax", "", "batch {default} --trials 4 --shard 2 --out {out}", {"--shard", "I/K"}},
      {"shard_out_of_range", "", "batch {default} --trials 4 --shard 4/4 --out {out}", {"--shard", "0 <= I < K"}},
      {"shard_negative", "", "batch {default} --trials 4 --shard -1/4 --out {out}", {"--shard"}},
      {"trials_zero", "", "batch {default} --trials 0 --out {out}", {"--trials"}},
      {"jobs_zero", "", "batch {default} --trials 2 --jobs 0 --out {out}", {"--jobs"}},
      {"threads_negative", "", "catch --threads -2 --out {out}", {"--threads"}},
      {"unknown_option", "", "catch --speed 3 --out {out}", {"--speed"}},
      {"fault_stage", "", "catch --inject-fault brain@0.5 --out {out}", {"--inject-fault", "unknown stage"}},
      {"sweep_without_axis", "", "sweep {default} --set motor.head=false --trials 2 --out {out}", {"--set", "several values"}},
      {"sweep_bad_value", "", "sweep {default} --set motor.head=true,maybe --trials 2 --out {out}", {"--set motor.head=maybe", "'motor.head'"}},
      {"dataset_bad_format", "", "dataset {default} --trials 2 --format voc --out {out}", {"--format"}},
      {"vary_bad_key", "", "batch {default} --trials 2 --vary 'flight_time: [1, 2]' --out {out}", {"'vary.flight_time'", "did you mean"}},
      {"vary_bad_texture_scale", "", "batch {default} --trials 2 --vary 'texture_scale: [2, 1]' --out {out}",
       {"'vary.texture_scale'", "min"}},
      {"vary_bad_range", "", "batch {default} --trials 2 --vary 'flight_time_s: [1.4, 1.0]' --out {out}", {"'vary.flight_time_s'", "min"}},
      {"verify_not_a_batch", "", "verify {dir}", {"{dir}", "not a batch"}},
      {"merge_not_a_batch", "", "merge {dir} --out {out}", {"{dir}", "not a batch"}},
  };
  return cases;
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, ExitsWithTwoNamingWhereAndWritesNothing) {
  const Case& c = GetParam();
  const fs::path dir = fs::temp_directory_path() / ("eyecatch_bad_" + std::to_string(::getpid()) + "_" + c.name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path scene = dir / (c.name + ".yaml");
  if (!c.scene.empty()) std::ofstream(scene) << c.scene;
  const fs::path out = dir / "out";
  auto fill = [&](std::string s) {
    s = Replace(s, "{scene}", scene.string());
    s = Replace(s, "{out}", out.string());
    s = Replace(s, "{default}", std::string(EYECATCH_SOURCE_DIR) + "/scenes/default.yaml");
    return Replace(s, "{dir}", dir.string());
  };
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string(EYECATCH_EXE) + " " + fill(c.args) + " >/dev/null 2>" + err.string();
  const int status = std::system(cmd.c_str());
  const std::string message = Slurp(err);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2) << cmd << "\n" << message;
  for (const auto& e : c.expect) EXPECT_NE(message.find(fill(e)), std::string::npos) << "missing '" << fill(e) << "' in:\n" << message;
  EXPECT_FALSE(fs::exists(out)) << "output written for bad input";
  EXPECT_LT(std::count(message.begin(), message.end(), '\n'), 12) << "a message, not a dump:\n" << message;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Table, BadInput, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<Case>& p) { return p.param.name; });

TEST(BadInput, TableHasAtLeastThirtyCases) { EXPECT_GE(Cases().size(), 30u); }

}  // namespace
