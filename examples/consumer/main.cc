// The default closed loop through the C++ API: the built-in default scene, tick by tick, then the
// outcome as `eyecatch catch` prints it. With a path, also the trial's summary as trial.json holds it
// (without the wall-clock fields), for the install test to compare with the program's.
// Before the loop, the ABI: CheckAbi() compares this program's Eigen layout with the library's, and a
// measurement made here is read by the library (ConvertToWorld), which with another layout
// (BallMeasurement 320 bytes under -march=native on AVX-512, against 240) reads the wrong offsets.
// Usage: catch_default [TRIAL_JSON]

#include <cstdio>
#include <exception>
#include <fstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "core/abi_check.h"
#include "core/eye_coordinates.h"
#include "estimator/ball_models.h"
#include "scenes/scene_loader.h"
#include "sim/closed_loop.h"
#include "sim/trial_writer.h"

int main(int argc, char** argv) {
  try {
    eyecatch::CheckAbi();  // this program's Eigen layout must be the library's
    eyecatch::BallMeasurement m;
    m.X_WE = Eigen::Translation3d(0.1, -0.2, 1.6) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
    m.z = Eigen::Vector3d(0.2, 0.1, 3.0);
    const Eigen::Vector3d p_W = m.X_WE * eyecatch::PointFromEyeSpherical(m.z);
    if ((eyecatch::estimator::ConvertToWorld(m).p_W - p_W).norm() > 1e-12) {
      throw std::runtime_error("the library read this program's BallMeasurement wrongly (an ABI mismatch)");
    }
    eyecatch::sim::ClosedLoop loop(eyecatch::scenes::DefaultScene());
    while (loop.Step()) {
    }
    const eyecatch::sim::TrialResult r = loop.Result();
    if (r.caught) std::printf("caught at %.3f s", r.catch_time_s);
    else std::printf("%s (%s)", eyecatch::ToString(r.outcome).c_str(), eyecatch::sim::OutcomeReasonText(r).c_str());
    std::printf(" | %zu saccades | est. RMSE %.4f m | %d frames | sizeof(BallMeasurement) %zu\n", r.saccades.size(),
                r.position_rmse_m, r.frames, sizeof(eyecatch::BallMeasurement));
    if (argc > 1) {
      std::ofstream out(argv[1]);
      out << eyecatch::sim::TrialJson(r, /*timing=*/false);
      if (!out.flush()) throw std::runtime_error(std::string("cannot write ") + argv[1]);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "catch_default: %s\n", e.what());
    return 1;
  }
}
