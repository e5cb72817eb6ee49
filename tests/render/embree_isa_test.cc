#include "render/internal/embree_isa.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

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

// The CPU's feature flags as the kernel reports them (/proc/cpuinfo), an independent witness for the
// compiler's __builtin_cpu_supports.
std::set<std::string> KernelCpuFlags() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("flags", 0) != 0) continue;
    std::istringstream words(line.substr(line.find(':') + 1));
    std::set<std::string> flags;
    for (std::string w; words >> w;) flags.insert(w);
    return flags;
  }
  return {};
}

TEST(EmbreeIsa, CpuSupportAgreesWithTheKernelsFlags) {
  const std::set<std::string> flags = KernelCpuFlags();
  if (flags.empty()) GTEST_SKIP() << "no /proc/cpuinfo flags";
  auto has = [&](std::initializer_list<const char*> names) {
    return std::all_of(names.begin(), names.end(), [&](const char* n) { return flags.count(n) > 0; });
  };
  EXPECT_EQ(CpuSupportsIsa(EmbreeIsa::kSse2), has({"sse2"}));
  EXPECT_EQ(CpuSupportsIsa(EmbreeIsa::kSse42), has({"sse4_2"}));
  EXPECT_EQ(CpuSupportsIsa(EmbreeIsa::kAvx), has({"avx"}));
  EXPECT_EQ(CpuSupportsIsa(EmbreeIsa::kAvx2), has({"avx2", "fma", "bmi2"}));
  EXPECT_EQ(CpuSupportsIsa(EmbreeIsa::kAvx512), has({"avx512f", "avx512dq", "avx512cd", "avx512bw", "avx512vl"}));
  EXPECT_FALSE(Parse<EmbreeIsa>("avx512skx"));  // Embree's own alias is not one of ours
  EXPECT_EQ(ToString(EmbreeIsa::kSse42), "sse4.2");
}

TEST(EmbreeIsa, TheBestSupportedIsaIsTheFirstThisCpuRuns) {
  const EmbreeIsa best = BestSupportedIsa();
  ASSERT_TRUE(CpuSupportsIsa(best)) << ToString(best);
  for (const EmbreeIsa isa : kIsasBestFirst) {
    if (best == isa) break;
    EXPECT_FALSE(CpuSupportsIsa(isa)) << ToString(isa) << " is better than " << ToString(best) << " and supported";
  }
}

TEST_F(IsaEnvironment, WithoutTheVariableTheBestIsChosenAndTheVariablePinsAnother) {
  unsetenv("EYECATCH_EMBREE_ISA");
  EXPECT_EQ(ChosenIsa(), BestSupportedIsa());
  setenv("EYECATCH_EMBREE_ISA", "", 1);  // empty: as if unset
  EXPECT_EQ(ChosenIsa(), BestSupportedIsa());
  setenv("EYECATCH_EMBREE_ISA", "sse2", 1);
  EXPECT_EQ(ChosenIsa(), EmbreeIsa::kSse2);
}

TEST_F(IsaEnvironment, AnUnknownIsaIsAnInputError) {
  setenv("EYECATCH_EMBREE_ISA", "avx512skx", 1);  // Embree would silently fall back to SSE2
  try {
    ChosenIsa();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "environment EYECATCH_EMBREE_ISA");
    EXPECT_NE(std::string(e.what()).find("avx512skx"), std::string::npos);
  }
}

TEST_F(IsaEnvironment, AnIsaThisCpuLacksIsAnInputError) {
  const auto lacking = std::find_if(kIsasBestFirst.begin(), kIsasBestFirst.end(),
                                    [](EmbreeIsa isa) { return !CpuSupportsIsa(isa); });
  if (lacking == kIsasBestFirst.end()) GTEST_SKIP() << "this CPU runs every ISA (the emulated-CPU e2e test covers it)";
  setenv("EYECATCH_EMBREE_ISA", ToString(*lacking).c_str(), 1);
  try {
    ChosenIsa();
    FAIL() << "no error for " << ToString(*lacking);
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "environment EYECATCH_EMBREE_ISA");
    EXPECT_NE(std::string(e.what()).find("cannot run the pinned Embree ISA"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace eyecatch::render::internal
