// The simulated person beside published human experiments (sim/human_comparison.h): every finding
// holds on its seeded throws, and the README's table "Compared with human catching" is the command's.

#include "sim/human_comparison.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>

namespace eyecatch::sim {
namespace {

namespace fs = std::filesystem;

TEST(HumanComparison, EveryFindingHoldsAndTheReadmesTableIsTheCommands) {
  const fs::path dir = fs::temp_directory_path() / ("eyecatch_human_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  HumanComparisonOptions o;
  o.out_dir = dir.string();
  o.jobs = 2;
  const std::vector<HumanFinding> findings = CompareWithHumans(o);
  ASSERT_GE(findings.size(), 11u);
  for (const auto& f : findings) EXPECT_TRUE(f.holds) << f.human << " (" << f.source << "): " << f.simulated << ", needs " << f.test;

  std::ifstream in(std::string(EYECATCH_SOURCE_DIR) + "/README.md");
  ASSERT_TRUE(in) << "README.md";
  std::stringstream text;
  text << in.rdbuf();
  const std::string readme = text.str();
  const std::string open = "<!-- compare-human: eyecatch compare-human -->\n", close = "<!-- /compare-human -->";
  const auto a = readme.find(open), b = readme.find(close);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(readme.substr(a + open.size(), b - a - open.size()), HumanComparisonMarkdown(findings));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace eyecatch::sim
