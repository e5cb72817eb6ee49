#pragma once
// How a scene configures the detector and the tracker (the eye camera is render::MakeEyeCamera). One
// place, used by the closed loop and by everything that runs a stage on its own (regress, detect).

#include <memory>

#include "core/camera_model.h"
#include "estimator/ball_tracker.h"
#include "perception/ball_detector.h"
#include "scenes/scene.h"

namespace eyecatch::sim {

perception::DetectorOptions DetectorOptionsFor(const scenes::Scene& scene);
estimator::TrackerOptions TrackerOptionsFor(const scenes::Scene& scene);

}  // namespace eyecatch::sim
