#pragma once
// The camera model interface: an exact map between continuous pixel coordinates and unit ray
// directions in the eye frame E (x along the visual axis, y left, z up). The renderer uses it to cast
// rays and perception uses the very same object to turn pixels back into rays; it knows nothing of
// Embree or OpenCV.
//
// Pixel convention (OpenCV's): the centre of pixel (i, j) is at (u, v) = (i, j); the image covers
// [-0.5, W - 0.5] x [-0.5, H - 0.5]; u grows to the right (towards -y_E), v downwards (towards -z_E).

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/choices.h"

namespace eyecatch {

// A camera model's kind and parameters as name/value pairs: what image metadata carries so anyone can
// rebuild the model (MakeCamera) and turn pixels back into rays.
struct CameraDescription {
  CameraKind model = CameraKind::kFoveated;
  std::vector<std::pair<std::string, double>> params; // model-specific, SI units, radians

  double Get(const std::string& name) const;          // throws InputError when absent
  std::string ToString() const;                       // "foveated width=256 height=256 mar0_rad=..."
  static CameraDescription Parse(const std::string& text);  // inverse of ToString; throws InputError
                                                           // (also on an unknown model)
};

class CameraModel {
 public:
  virtual ~CameraModel() = default;

  virtual int width() const = 0;
  virtual int height() const = 0;

  // Unit direction in E of the ray through pixel coordinates uv. Defined for every uv inside the
  // image on which IsValidPixel holds.
  virtual Eigen::Vector3d PixelToRay(const Eigen::Vector2d& uv) const = 0;
  // Pixel coordinates where the direction dir_E (need not be unit) lands, or nullopt when it lands
  // outside the image or outside the model's domain (behind a pinhole, say).
  virtual std::optional<Eigen::Vector2d> RayToPixel(const Eigen::Vector3d& dir_E) const = 0;
  // False for pixels that see no valid direction (a foveated corner beyond 180 degrees).
  virtual bool IsValidPixel(const Eigen::Vector2d& uv) const { return true; }
  // Angular size of one pixel at uv (radians per pixel, along the most stretched direction):
  // the local resolution that perception's noise model needs.
  virtual double PixelAngularSize(const Eigen::Vector2d& uv) const = 0;
  // Angle between the visual axis and the ray through the centre of the image's edge, horizontally.
  virtual double HalfFieldOfView() const = 0;

  virtual CameraDescription Describe() const = 0;

  // Many pixels at once, in double.
  virtual void PixelsToRays(std::span<const Eigen::Vector2d> uv, std::span<Eigen::Vector3d> dir_E) const;

  // The renderer's entry point: the same map in single precision, structure of arrays (what a ray
  // packet holds), for n = u.size() pixel coordinates. The models here evaluate it with
  // core/float_math.h, so it vectorises and gives the same bits on every machine; the rays agree with
  // PixelToRay to float precision (tests/core/camera_test.cc bounds the angle). The default calls
  // PixelToRay.
  virtual void PixelsToRaysSoA(std::span<const float> u, std::span<const float> v, std::span<float> x_E,
                               std::span<float> y_E, std::span<float> z_E) const;
  // The renderer's samples: `samples` jittered points in each of `n` pixels. Sample j of pixel i is at
  // (cu[i] - 0.5 + ju[k], cv[i] - 0.5 + jv[k]), k = j n + i, with (cu, cv) the pixel centre and
  // (ju, jv) in [0, 1)^2; its ray goes to x_E[k], y_E[k], z_E[k]. The same map as PixelsToRaysSoA (the
  // default calls it); a model may evaluate per-pixel terms once for all of a pixel's samples.
  virtual void PixelSamplesToRaysSoA(int n, int samples, const float* cu, const float* cv, const float* ju,
                                     const float* jv, float* x_E, float* y_E, float* z_E) const;
  // True when IsValidPixel holds for every pixel centre, so callers can skip the per-pixel test.
  virtual bool AllPixelsValid() const { return true; }
};

// Rebuilds a camera model from its description; throws InputError on bad params.
std::unique_ptr<CameraModel> MakeCamera(const CameraDescription& description);

}  // namespace eyecatch
