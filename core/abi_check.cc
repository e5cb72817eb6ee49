#include "core/abi_check.h"

#include <stdexcept>
#include <string>

namespace eyecatch {

void CheckAbi(std::size_t measurement_bytes, std::size_t measurement_align, int eigen_max_align_bytes,
              int eigen_max_static_align_bytes) {
  // Called with no arguments here, the defaults are the library's own.
  if (measurement_bytes == sizeof(BallMeasurement) && measurement_align == alignof(BallMeasurement) &&
      eigen_max_align_bytes == EIGEN_MAX_ALIGN_BYTES && eigen_max_static_align_bytes == EIGEN_MAX_STATIC_ALIGN_BYTES) {
    return;
  }
  auto layout = [](std::size_t bytes, std::size_t align, int max_align, int max_static) {
    return "sizeof(BallMeasurement) " + std::to_string(bytes) + ", alignof " + std::to_string(align) +
           ", EIGEN_MAX_ALIGN_BYTES " + std::to_string(max_align) + ", EIGEN_MAX_STATIC_ALIGN_BYTES " +
           std::to_string(max_static);
  };
  throw std::logic_error(
      "eyecatch: this program's Eigen layout (" +
      layout(measurement_bytes, measurement_align, eigen_max_align_bytes, eigen_max_static_align_bytes) +
      ") is not the library's (" +
      layout(sizeof(BallMeasurement), alignof(BallMeasurement), EIGEN_MAX_ALIGN_BYTES, EIGEN_MAX_STATIC_ALIGN_BYTES) +
      "): link the eyecatch:: CMake targets (find_package(eyecatch)), which carry the library's definitions");
}

}  // namespace eyecatch
