// The scene's closed sets of choices in combination: eye camera x filter x noise model x hand x
// exposure x drag. All 144 combinations would be 144 trials; a covering array of strength 2 (every
// value of every option beside every value of every other at least once, 9 trials) finds any defect
// that two options cause together, which is where combinations break. Each trial runs twice, on one
// thread and on two, and must give the same timeline to the byte; each catches the default throw, and
// its filter is not overconfident.

#include <tbb/global_control.h>

#include <array>
#include <cmath>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "scenes/scene_loader.h"
#include "sim/trial_runner.h"
#include "sim/trial_writer.h"
#include "tests/sanitizer.h"

namespace eyecatch::sim {
namespace {

// Each option's values as scene overrides (several keys where a value needs them: the left hand
// catches a ball thrown to its side).
using Values = std::vector<std::vector<std::string>>;
const std::array<Values, 6> kOptions = {{
    {{"eye.camera=foveated"}, {"eye.camera=pinhole"}, {"eye.camera=fisheye"}},
    {{"estimator.filter=ukf"}, {"estimator.filter=ekf"}, {"estimator.filter=kf"}},
    {{"perception.noise_model=neural"}, {"perception.noise_model=image"}},
    {{"character.hand=right"},
     {"character.hand=left", "ball.launch.position=[5,-0.2,1.4]", "ball.launch.target=[0.3,0.18,1.15]"}},
    {{"eye.exposure_s=0"}, {"eye.exposure_s=0.01"}},
    {{"ball.drag_coefficient=0"}, {"ball.drag_coefficient=0.5"}},
}};

// The covering array: a row is one value index per option, in kOptions' order.
using Row = std::array<int, 6>;
const std::vector<Row> kRows = {{0, 0, 1, 1, 1, 1}, {0, 1, 0, 0, 0, 0}, {0, 2, 1, 1, 0, 0},
                                {1, 0, 0, 0, 0, 1}, {1, 1, 1, 1, 1, 0}, {1, 2, 0, 0, 1, 1},
                                {2, 0, 1, 0, 1, 0}, {2, 1, 0, 1, 0, 1}, {2, 2, 1, 1, 0, 1}};

TEST(OptionMatrix, EveryPairOfOptionValuesIsInSomeRow) {
  std::set<std::tuple<int, int, int, int>> seen;
  for (const Row& r : kRows) {
    for (int a = 0; a < 6; ++a) ASSERT_LT(static_cast<std::size_t>(r[a]), kOptions[a].size()) << a;
    for (int a = 0; a < 6; ++a) {
      for (int b = a + 1; b < 6; ++b) seen.insert({a, r[a], b, r[b]});
    }
  }
  std::size_t pairs = 0;
  for (int a = 0; a < 6; ++a) {
    for (int b = a + 1; b < 6; ++b) pairs += kOptions[a].size() * kOptions[b].size();
  }
  EXPECT_EQ(seen.size(), pairs);
}

std::vector<scenes::Override> Overrides(const std::vector<std::string>& sets) {
  std::vector<scenes::Override> overrides;
  for (const std::string& s : sets) overrides.push_back(scenes::ParseOverride(s));
  return overrides;
}

TrialResult RunOn(int threads, const std::vector<std::string>& sets) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
  return RunTrial(scenes::DefaultScene(Overrides(sets)), RunOptions{});
}

// Caught, the same with one thread or two, and the filter's mean NIS over the flight under the upper 95%
// bound of a mean of n chi-square(3) draws, its mean NEES under twice the 6 of a consistent filter.
void ExpectCaughtDeterministicAndConsistent(const std::vector<std::string>& sets) {
  const TrialResult one = RunOn(1, sets), two = RunOn(2, sets);
  EXPECT_EQ(TimelineCsv(one), TimelineCsv(two));
  EXPECT_EQ(ToString(one.outcome), "caught") << OutcomeReasonText(one);
  ASSERT_GT(one.measurements, 10);
  EXPECT_LT(one.nis_mean, 3.0 + 1.96 * std::sqrt(6.0 / one.measurements));
  EXPECT_LT(one.nees_mean, 12.0);
}

class OptionMatrixRow : public ::testing::TestWithParam<Row> {};

TEST_P(OptionMatrixRow, CatchesTheDefaultThrowTheSameOnAnyThreadCount) {
  EYECATCH_SKIP_UNDER_ASAN("whole trials under the sanitizers (each part has its own tests there)");
  std::vector<std::string> sets;
  for (int o = 0; o < 6; ++o) {
    for (const std::string& s : kOptions[o][GetParam()[o]]) sets.push_back(s);
  }
  SCOPED_TRACE(::testing::PrintToString(sets));
  ExpectCaughtDeterministicAndConsistent(sets);
}

INSTANTIATE_TEST_SUITE_P(ClosedLoop, OptionMatrixRow, ::testing::ValuesIn(kRows));

// Beyond the array: the streak as a velocity measurement enters the EKF too.
TEST(OptionMatrix, RetinalMotionIntoTheEkf) {
  EYECATCH_SKIP_UNDER_ASAN("a whole trial under the sanitizers");
  ExpectCaughtDeterministicAndConsistent({"eye.exposure_s=0.01", "perception.retinal_motion=true", "estimator.filter=ekf"});
}

}  // namespace
}  // namespace eyecatch::sim
