#pragma once
// A tick's MeasReason (sim/trial_result.h) from what perception and the estimator said.

#include "estimator/ball_tracker.h"
#include "perception/ball_detector.h"
#include "sim/trial_result.h"

namespace eyecatch::sim::internal {

// Perception's reason: the same enumerator (MeasReason lists them first, in Reason's order).
MeasReason FromPerception(perception::Reason reason);
// The estimator's for a measurement it did not use; kNone for one it used.
MeasReason FromOutcome(estimator::MeasurementOutcome outcome);

}  // namespace eyecatch::sim::internal
