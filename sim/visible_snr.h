#pragma once
// How visible the ball is in a frame, whatever the detector: the signal-to-noise ratio of the ideal
// observer that knows exactly what the ball adds to the image (the matched filter of the difference
// it makes), from two noiseless renders of the same exposure with and without the ball:
//   SNR^2 = sum over pixels near its path and channels of (x_ball - x_none)^2 / (Var(x_ball) + q(x_ball)^2),
// x the linear values, Var the sensor's noise (perception::SensorModel: shot and read noise) and q the
// 8-bit code's quantisation (a step over sqrt(12) in linear terms; a clean image still holds only 256
// levels, so a faint smear in bright light is visible but not infinitely so). Only pixels within the
// ball's radius plus 2 pixels of its path over the exposure count: its shadow, elsewhere, is a change
// the ball makes but not the ball. No detector tells the ball from noise below an SNR of a few.

#include <Eigen/Core>

#include "core/camera_model.h"
#include "core/image.h"
#include "perception/sensor_model.h"

namespace eyecatch::sim {

// The ball's path: its direction (unit, in the camera's frame) at shutter open and close and its
// angular radius (rad).
struct BallPath {
  Eigen::Vector3d open = Eigen::Vector3d::UnitX(), close = Eigen::Vector3d::UnitX();
  double rho = 0.0;
};

double VisibleSnr(const CameraModel& camera, const ImageRgb8& with_ball, const ImageRgb8& without_ball,
                  const BallPath& path, const perception::SensorModel& sensor);

}  // namespace eyecatch::sim
