#include "render/internal/embree_isa.h"

#include <cstdlib>

#include <gtest/gtest.h>

#include "core/error.h"

namespace eyecatch::render::internal {
namespace {

// Restores EYECATCH_EMBREE_ISA when a test is done with it.
class IsaEnvironment : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* v = std::getenv("EYECATCH_EMBREE_ISA");
    had_ = v != nullptr;
    if (had_) saved_ = v;
  }
  void TearDown() override {
    if (had_) {
      setenv("EYECATCH_EMBREE_ISA", saved_.c_str(), 1);
    } else {
      unsetenv("EYECATCH_EMBREE_ISA");
    }
  }
  bool had_ = false;
  std::string saved_;
};

TEST_F(IsaEnvironment, DefaultsToAvx512AndHonoursTheOverride) {
  unsetenv("EYECATCH_EMBREE_ISA");
  EXPECT_EQ(PinnedIsa(), "avx512");
  setenv("EYECATCH_EMBREE_ISA", "avx2", 1);
  EXPECT_EQ(PinnedIsa(), "avx2");
}

TEST_F(IsaEnvironment, AnUnknownIsaIsAnInputError) {
  setenv("EYECATCH_EMBREE_ISA", "avx512skx", 1);  // Embree would silently fall back to SSE2
  try {
    PinnedIsa();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "environment EYECATCH_EMBREE_ISA");
    EXPECT_NE(std::string(e.what()).find("avx512skx"), std::string::npos);
  }
}

TEST(EmbreeIsa, ThisCpuRunsTheBaseline) { EXPECT_TRUE(CpuSupportsIsa("sse2")); }

}  // namespace
}  // namespace eyecatch::render::internal
