// A timeline's meas_reason says what perception and the estimator said, by their own names.

#include "sim/internal/meas_reason.h"

#include <gtest/gtest.h>

namespace eyecatch::sim {
namespace {

TEST(MeasReason, PerceptionsAndTheEstimatorsNamesCarryOver) {
  for (int r = 0; r <= static_cast<int>(perception::Reason::kSuppressed); ++r) {
    const auto reason = static_cast<perception::Reason>(r);
    EXPECT_EQ(ToString(internal::FromPerception(reason)), perception::ReasonName(reason));
  }
  for (int o = 0; o <= static_cast<int>(estimator::MeasurementOutcome::kInvalid); ++o) {
    const auto outcome = static_cast<estimator::MeasurementOutcome>(o);
    estimator::UpdateReport report;
    report.outcome = outcome;
    // A used measurement keeps perception's reason; one not used says the estimator's.
    EXPECT_EQ(ToString(internal::FromOutcome(outcome)), report.used() ? "" : estimator::OutcomeName(outcome));
  }
  EXPECT_EQ(ToString(MeasReason::kLatency), "latency");
  EXPECT_EQ(Parse<MeasReason>("nis_gate"), MeasReason::kNisGate);
}

}  // namespace
}  // namespace eyecatch::sim
