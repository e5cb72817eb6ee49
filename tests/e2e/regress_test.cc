// eyecatch regress as a user runs it: the stored references pass; a changed shading constant fails
// with the diff page, and --update then passes; a user's image set is checked against its stored
// detector results.

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "render/internal/embree_isa.h"
#include "tests/e2e/run_eyecatch.h"
#include "tests/sanitizer.h"

namespace {

namespace fs = std::filesystem;
using eyecatch::testing::RunEyecatch;
using eyecatch::testing::RunResult;
using eyecatch::testing::Slurp;

const fs::path kGolden = fs::path(EYECATCH_SOURCE_DIR) / "tests" / "golden";

class Regress : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("eyecatch_regress_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Regress, TheStoredReferencesPass) {
  const RunResult r = RunEyecatch("regress --golden " + kGolden.string() + " --report " + (dir_ / "report").string());
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ok: 7 frames, 3 trials, 0 failures"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "report")) << "a report for a pass";
}

// The references were made under one ISA; regress compares with tolerances, not the ISA string, so
// they pass under every ISA this CPU runs (pinned by EYECATCH_EMBREE_ISA; the best one is the test above).
TEST_F(Regress, TheStoredReferencesPassUnderEveryIsa) {
  EYECATCH_SKIP_UNDER_ASAN("the ISA is Embree's own, uninstrumented code; TheStoredReferencesPass runs ours under the sanitizers");
  const char* saved = std::getenv("EYECATCH_EMBREE_ISA");
  const std::string restore = saved != nullptr ? saved : "";
  int runs = 0;
  for (const auto id : eyecatch::render::internal::kIsasBestFirst) {
    if (!eyecatch::render::internal::CpuSupportsIsa(id)) continue;
    const std::string isa = eyecatch::ToString(id);
    setenv("EYECATCH_EMBREE_ISA", isa.c_str(), 1);
    const RunResult r = RunEyecatch("regress --golden " + kGolden.string() + " --report " + (dir_ / isa).string());
    EXPECT_EQ(r.code, 0) << isa << ": " << r.out << r.err;
    EXPECT_NE(r.out.find("ok: 7 frames, 3 trials, 0 failures"), std::string::npos) << isa << ": " << r.out;
    ++runs;
  }
  if (saved != nullptr) {
    setenv("EYECATCH_EMBREE_ISA", restore.c_str(), 1);
  } else {
    unsetenv("EYECATCH_EMBREE_ISA");
  }
  EXPECT_GE(runs, 2);  // sse2 and at least one more on any x86-64 worth running
}

TEST_F(Regress, AChangedShadingConstantFailsWithTheDiffPageAndUpdateThenPasses) {
  EYECATCH_SKIP_UNDER_ASAN("two regressions and an update (a minute under the sanitizers); TheStoredReferencesPass runs one there");
  const fs::path golden = dir_ / "golden", report = dir_ / "report";
  fs::copy(kGolden, golden, fs::copy_options::recursive);
  const std::string brighter = " --set light.ambient=0.35";  // 0.2 by default
  RunResult r = RunEyecatch("regress --golden " + golden.string() + " --report " + report.string() + brighter);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("FAILED frame foveated_fovea: image:"), std::string::npos) << r.out;
  const std::string page = Slurp(report / "index.html");
  EXPECT_NE(page.find("FAILED"), std::string::npos);
  for (const char* part : {"new", "reference", "diff"}) {
    EXPECT_TRUE(fs::exists(report / part / "foveated_fovea.png")) << part;
    EXPECT_NE(page.find(std::string(part) + "/foveated_fovea.png"), std::string::npos) << part;
  }
  // The references are untouched by a failing run.
  EXPECT_EQ(Slurp(golden / "frames" / "foveated_fovea.png"), Slurp(kGolden / "frames" / "foveated_fovea.png"));
  r = RunEyecatch("regress --golden " + golden.string() + " --update" + brighter);
  ASSERT_EQ(r.code, 0) << r.err;
  r = RunEyecatch("regress --golden " + golden.string() + " --report " + (dir_ / "report2").string() + brighter);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  // And the unchanged scene now fails against the updated references.
  EXPECT_EQ(RunEyecatch("regress --golden " + golden.string() + " --report " + (dir_ / "report3").string()).code, 1);
}

TEST_F(Regress, AUsersImageSetIsCheckedAgainstItsStoredDetections) {
  const fs::path set = dir_ / "set";
  const std::string scene = std::string(EYECATCH_SOURCE_DIR) + "/tests/data/small_batch.yaml";
  ASSERT_EQ(RunEyecatch("dataset " + scene + " --trials 1 --every 8 --quiet --out " + set.string()).code, 0);
  // No stored results yet: bad input, nothing written.
  RunResult r = RunEyecatch("regress --images " + set.string() + " --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("eyecatch_regress.json"), std::string::npos) << r.err;
  r = RunEyecatch("regress --images " + set.string() + " --quiet --update");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("scored"), std::string::npos) << r.out;  // the dataset's labels.jsonl is found
  ASSERT_TRUE(fs::exists(set / "eyecatch_regress.json"));
  // The same detector: a pass. The set moved elsewhere: still a pass (paths are relative).
  EXPECT_EQ(RunEyecatch("regress --images " + set.string() + " --quiet").code, 0);
  fs::rename(set, dir_ / "moved");
  r = RunEyecatch("regress --images " + (dir_ / "moved").string() + " --quiet --report " + (dir_ / "r").string());
  EXPECT_EQ(r.code, 0) << r.out;
  // A changed detector (a larger minimum blob): the images it now refuses are named.
  r = RunEyecatch("regress --images " + (dir_ / "moved").string() +
                  " --quiet --set perception.min_blob_px=40 --report " + (dir_ / "r").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("FAILED trials/000000/eye/"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("detector outcome 'too_small'"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "r" / "detections.json"));
  // An extra image not in the stored results fails too.
  fs::copy_file(dir_ / "moved" / "trials" / "000000" / "eye" / "000000.png", dir_ / "moved" / "extra.png");
  r = RunEyecatch("regress --images " + (dir_ / "moved").string() + " --quiet --report " + (dir_ / "r").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("extra.png: not in the stored results"), std::string::npos) << r.out;
}

TEST_F(Regress, BadArgumentsExitWithTwo) {
  RunResult r = RunEyecatch("regress --images " + (dir_ / "nothing").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("argument --images"), std::string::npos) << r.err;
  r = RunEyecatch("regress --images " + dir_.string());  // a directory without images
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no PNG images"), std::string::npos) << r.err;
  // No reference directory: the wrong place, said so, never a hint to --update (which would pass).
  r = RunEyecatch("regress --golden " + (dir_ / "none").string() + " --report " + (dir_ / "report").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no reference directory"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("--update"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "report"));
  // A reference directory without its regress.json names the file.
  fs::create_directories(dir_ / "empty");
  r = RunEyecatch("regress --golden " + (dir_ / "empty").string() + " --report " + (dir_ / "report").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("regress.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "report"));
}

}  // namespace
