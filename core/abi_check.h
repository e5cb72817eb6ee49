#pragma once
// Is the caller's ABI the library's? Eigen's alignment sets the layout of every struct with fixed-size
// Eigen members: BallMeasurement (with its optional retinal motion) is 576 bytes at 16-byte alignment
// and more at AVX-512's 64, so a program compiled with other flags than the library passes it garbage. The exported CMake targets
// (eyecatch::*) carry the definitions that pin the alignment (cmake/EyecatchFlags.cmake); CheckAbi()
// catches a program compiled without them. Its default arguments are evaluated where it is called,
// so they describe the caller's layout; the library compares them with its own.

#include <cstddef>

#include <Eigen/Core>

#include "core/measurement.h"

namespace eyecatch {

// Throws std::logic_error naming both layouts and the fix when they differ.
void CheckAbi(std::size_t measurement_bytes = sizeof(BallMeasurement),
              std::size_t measurement_align = alignof(BallMeasurement),
              int eigen_max_align_bytes = EIGEN_MAX_ALIGN_BYTES,
              int eigen_max_static_align_bytes = EIGEN_MAX_STATIC_ALIGN_BYTES);

}  // namespace eyecatch
