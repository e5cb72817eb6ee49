#pragma once
// What the observer's perception knows from the scene: the ball's colour and size, and the
// perception.* keys. One mapping, for the closed loop and for `eyecatch detect` on stored frames.

#include "perception/ball_detector.h"
#include "scenes/scene.h"

namespace eyecatch::sim {

perception::DetectorOptions DetectorOptionsFrom(const scenes::Scene& scene);

}  // namespace eyecatch::sim
