#pragma once
// The figures by which psychophysics describes a person's looking, measured on a trial's timeline so
// that they can be set beside published ones: first-saccade latency, the visual delay, how many frames
// taken during saccades are used (saccadic suppression), pursuit gain, whether saccades start with
// hand submovements (Yeo et al. 2012), and where the gaze is when the ball reappears after a blank
// (Binaee & Diaz 2019).

#include <vector>

#include "sim/trial_result.h"

namespace eyecatch::sim {

// `timeline` in time order; `saccades` and `hand` the trial's submovement intervals; `exposure_s` the
// eye's shutter time (a frame's measurement is stamped at mid-exposure, half of it before the frame).
ObserverStats MeasureObserver(const std::vector<TickRecord>& timeline, const std::vector<Interval>& saccades,
                              const std::vector<Interval>& hand, double exposure_s);

}  // namespace eyecatch::sim
