// eyecatch on a CPU without AVX-512, as most laptops are: the program run under qemu-user emulating a
// Haswell (AVX2, no AVX-512) with no EYECATCH_EMBREE_ISA. `render` chooses avx2 and records it, its
// frame matches the native one within the regression's tolerances (image and detection, as `regress`
// compares them), `detect` succeeds on it, and pinning avx512 there is bad input (exit 2).
// Skips when qemu-x86_64 is not installed (Debian: qemu-user, in tools/debian-packages.txt), and in the
// sanitizer build: an AddressSanitizer program maps terabytes of shadow memory, which qemu-user cannot
// give it (the emulated process is killed); the release suite runs it.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/frame_metadata.h"
#include "render/image_compare.h"
#include "render/image_io.h"
#include "sim/regression.h"

#include "tests/e2e/run_eyecatch.h"
#include "tests/sanitizer.h"

namespace {

namespace fs = std::filesystem;
using eyecatch::testing::RunEyecatch;
using eyecatch::testing::RunResult;
using eyecatch::testing::Slurp;

// qemu-x86_64 on PATH, or empty.
std::string FindQemu() {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path candidate = fs::path(dirs.substr(start, end - start)) / "qemu-x86_64";
    if (!candidate.parent_path().empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    start = end + 1;
  }
  return "";
}

class IsaOnAnEmulatedHaswell : public ::testing::Test {
 protected:
  void SetUp() override {
    EYECATCH_SKIP_UNDER_ASAN("an AddressSanitizer program does not run under qemu-user; the release suite runs this");
    qemu_ = FindQemu();
    if (qemu_.empty()) GTEST_SKIP() << "qemu-x86_64 not installed (apt-get install qemu-user)";
    const char* v = std::getenv("EYECATCH_EMBREE_ISA");
    if (v != nullptr) saved_ = v, had_ = true;
    unsetenv("EYECATCH_EMBREE_ISA");
    dir_ = fs::temp_directory_path() / ("eyecatch_qemu_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (had_) setenv("EYECATCH_EMBREE_ISA", saved_.c_str(), 1);
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  // `eyecatch ARGS` on the emulated CPU (qemu's warnings about host-only CPUID bits go to stderr).
  RunResult Emulated(const std::string& args) {
    return eyecatch::testing::RunCommand(qemu_ + " -cpu Haswell " + EYECATCH_EXE + " " + args);
  }
  std::string qemu_, saved_;
  bool had_ = false;
  fs::path dir_;
};

const std::string kScene = std::string(EYECATCH_SOURCE_DIR) + "/scenes/default.yaml";
// A small frame: emulation is slow. At 0.4 s the eye looks at the ball, so detect has a blob.
const std::string kSmallFrame = kScene + " --time 0.4 --set eye.image_size=[64,64] --set eye.samples_per_pixel=1";

TEST_F(IsaOnAnEmulatedHaswell, RenderAndDetectSucceedAndMatchTheNativeFrameWithinTheRegressionTolerances) {
  const fs::path native_png = dir_ / "native.png", emulated_png = dir_ / "emulated.png";
  RunResult r = RunEyecatch("render " + kSmallFrame + " --out " + native_png.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = Emulated("render " + kSmallFrame + " --out " + emulated_png.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("isa avx2"), std::string::npos) << r.out;

  eyecatch::Attributes attributes;
  const eyecatch::ImageRgb8 emulated = eyecatch::render::ReadRgb8(emulated_png.string(), &attributes);
  EXPECT_EQ(eyecatch::FrameMetadata::FromAttributes(attributes, emulated_png.string()).embree_isa, "avx2");
  const eyecatch::ImageRgb8 native = eyecatch::render::ReadRgb8(native_png.string(), &attributes);
  const eyecatch::sim::RegressOptions tolerances;
  const eyecatch::render::CompareResult c = eyecatch::render::CompareImages(emulated, native, tolerances.image);
  EXPECT_TRUE(c.ok) << c.why;

  // detect, emulated on the emulated frame and native on the native one: the same blob within the
  // regression's detection tolerances.
  r = Emulated("detect " + emulated_png.string() + " --scene " + kScene + " --quiet --out " + (dir_ / "e.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(RunEyecatch("detect " + native_png.string() + " --scene " + kScene + " --quiet --out " +
                        (dir_ / "n.json").string()).code, 0);
  const auto e = nlohmann::ordered_json::parse(Slurp(dir_ / "e.json"))["detections"].at(0);
  const auto n = nlohmann::ordered_json::parse(Slurp(dir_ / "n.json"))["detections"].at(0);
  EXPECT_TRUE(e["measured"].get<bool>()) << e.dump();
  EXPECT_EQ(eyecatch::sim::CompareDetections(e, n, tolerances), "");
}

TEST_F(IsaOnAnEmulatedHaswell, PinningAnIsaTheCpuLacksIsBadInput) {
  setenv("EYECATCH_EMBREE_ISA", "avx512", 1);
  const RunResult pinned = Emulated("render " + kSmallFrame + " --out " + (dir_ / "y.png").string());
  unsetenv("EYECATCH_EMBREE_ISA");
  EXPECT_EQ(pinned.code, 2);
  EXPECT_NE(pinned.err.find("cannot run the pinned Embree ISA 'avx512'"), std::string::npos) << pinned.err;
  EXPECT_NE(pinned.err.find("'avx2'"), std::string::npos) << pinned.err;  // it names what the CPU runs
  EXPECT_FALSE(fs::exists(dir_ / "y.png"));
}

}  // namespace
