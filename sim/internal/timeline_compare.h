#pragma once
// Regression's trials compared as trajectories: the subset of a timeline.csv kept as a reference
// (tick, phases, measurement flag, estimate, gaze and hand) and the first difference beyond tolerances.

#include <string>

namespace eyecatch::sim::internal {

// The compared columns of a full timeline CSV, in their order.
std::string TimelineSubset(const std::string& full);

// The first cell where two subsets differ (exactly for the tick, phases and flag; by metres_tol for
// positions and degrees_tol for gaze angles), in words; "" when none does.
std::string CompareTimelines(const std::string& now, const std::string& ref, double metres_tol, double degrees_tol);

}  // namespace eyecatch::sim::internal
