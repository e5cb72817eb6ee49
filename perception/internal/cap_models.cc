#include "perception/internal/cap_models.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace eyecatch::perception::internal {
namespace {

// A pixel's footprints: on a cap smaller than a few pixels the straight edge is a poor model of the
// pixel's share, so the footprint is split into k x k sub-pixels (k up to 4, by the cap's size in
// pixels), each modelled alike and averaged. Appends them, returns k.
int AddFootprints(const CoverageSample& px, const Eigen::Vector3d& axis, double rho, Footprints* out) {
  const Eigen::Vector3d c = px.ray.cast<double>();
  const Eigen::Vector3d du = px.d_du.cast<double>(), dv = px.d_dv.cast<double>();
  const double size2 = std::max(du.squaredNorm(), dv.squaredNorm());
  int k = 1;
  if (4.0 * size2 > rho * rho) {  // else k = 1, without a root
    const double size = std::sqrt(size2);
    k = std::clamp(static_cast<int>(std::ceil(2.0 * size / rho)), 1, 4);
    // Skip the split where the cap is far: the whole pixel is outside (or inside) it.
    if (k > 1) {
      const double phi = std::atan2(axis.cross(c).norm(), axis.dot(c));
      if (phi > rho + size || phi < rho - size) k = 1;
    }
  }
  if (k == 1) {
    out->push_back(c, du, dv);
    return 1;
  }
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      const double x = (i + 0.5) / k - 0.5, y = (j + 0.5) / k - 0.5;
      out->push_back((c + x * du + y * dv).normalized(), du / k, dv / k);
    }
  }
  return k;
}

// The mean of a pixel's k x k footprint models, from `first` on.
inline PixelModel Average(const FootprintModels& m, std::size_t first, int k) {
  if (k == 1) return {m.alpha[first], {m.grad0[first], m.grad1[first], m.grad2[first]}, m.f[first] > 0.0};
  PixelModel sum{};
  for (std::size_t e = first; e < first + static_cast<std::size_t>(k * k); ++e) {
    sum.alpha += m.alpha[e];
    sum.grad[0] += m.grad0[e], sum.grad[1] += m.grad1[e], sum.grad[2] += m.grad2[e];
    sum.transitional = sum.transitional || m.f[e] > 0.0;
  }
  const double n = k * k;
  sum.alpha /= n;
  for (int q = 0; q < 3; ++q) sum.grad[q] /= n;
  return sum;
}

}  // namespace

void CapModeller::Reset(std::span<const CoverageSample> pixels) {
  const std::size_t n = pixels.size();
  whole_.clear();
  k_.resize(n), first_.resize(n), reach_.resize(n), size2_.resize(n);
  whole_.reserve(n), footprints_.reserve(n);
  // The sum in a local and the arrays by index: a double member or a vector's end, written through
  // memory every pixel, would chain each pixel's work to the last's.
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const CoverageSample& px = pixels[i];
    reach_[i] = px.reach;
    sum += static_cast<double>(px.alpha) * px.solid_angle;
    const Eigen::Vector3d du = px.d_du.cast<double>(), dv = px.d_dv.cast<double>();
    whole_.push_back(px.ray.cast<double>(), du, dv);
    size2_[i] = std::max(du.squaredNorm(), dv.squaredNorm());
  }
  seen_ = sum;
}

void CapModeller::Evaluate(std::span<const CoverageSample> pixels, const Eigen::Vector3d& axis, const CapTerms& cap) {
  // First which pixels need the model (wholly inside or outside: exactly 1 or 0 with no gradient,
  // without evaluating it), then all their models at once.
  FootprintSides(cap, whole_, reach_, &side_);
  footprints_.clear();
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    first_[i] = footprints_.size();
    k_[i] = 0;
    if (side_[i] != 0) continue;
    // A pixel small on the cap is one footprint (AddFootprints' first test), copied as it is.
    if (4.0 * size2_[i] <= cap.rho * cap.rho) {
      footprints_.push_back(whole_, i);
      k_[i] = 1;
    } else {
      k_[i] = AddFootprints(pixels[i], axis, cap.rho, &footprints_);
    }
  }
  EvaluateFootprints(cap, footprints_, &models_);
}

PixelModel CapModeller::model(std::size_t i) const { return Average(models_, first_[i], k_[i]); }

PixelModel ModelPixel(const CoverageSample& px, const Eigen::Vector3d& axis, const CapTerms& cap) {
  Footprints f;
  const int k = AddFootprints(px, axis, cap.rho, &f);
  FootprintModels m;
  EvaluateFootprints(cap, f, &m);
  return Average(m, 0, k);
}

}  // namespace eyecatch::perception::internal
