#pragma once
// Every pixel's model of one cap (perception/cap_fit.h): its predicted coverage and the gradient in
// (delta_az, delta_el, rho), for a set of coverage samples at once. What a fit evaluates each pass:
// the cap fit once per pass, the swept-cap fit once per position along the streak.
//
// A pixel wholly inside or outside the cap is decided from the cosine alone (side +1 or -1: coverage
// 1 or 0, no gradient); the others get the footprint model, split into k x k sub-pixels where the cap
// is only a few pixels across (a straight edge is then a poor model of a pixel's share).

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "perception/cap_fit.h"
#include "perception/internal/footprint_model.h"

namespace eyecatch::perception::internal {

struct PixelModel {
  double alpha = 0.0;    // predicted coverage
  double grad[3] = {};   // d alpha / d (delta_az, delta_el, rho)
  bool transitional = false;  // the footprint straddles the edge (the gradient is not zero)
};

class CapModeller {
 public:
  // The pixels of the fits to come (kept by the caller until the next Reset).
  void Reset(std::span<const CoverageSample> pixels);
  double seen() const { return seen_; }  // sum alpha Omega (the same for every cap)

  // Every pixel's side of the cap's edge and, for those that straddle it, the model.
  void Evaluate(std::span<const CoverageSample> pixels, const Eigen::Vector3d& axis, const CapTerms& cap);
  std::int32_t side(std::size_t i) const { return side_[i]; }  // +1 wholly inside, -1 outside, 0 modelled
  PixelModel model(std::size_t i) const;  // of a pixel with side 0

 private:
  double seen_ = 0.0;
  Footprints whole_;            // each pixel's whole footprint, in double
  std::vector<double> reach_;   // its reach (|du| + |dv|)
  std::vector<double> size2_;   // and its largest squared axis
  std::vector<std::int32_t> side_;
  std::vector<int> k_;          // footprints of a modelled pixel: k x k from first_ on
  std::vector<std::size_t> first_;
  Footprints footprints_;
  FootprintModels models_;
};

// One pixel's model of a cap (the batch's, for a single pixel).
PixelModel ModelPixel(const CoverageSample& px, const Eigen::Vector3d& axis, const CapTerms& cap);

}  // namespace eyecatch::perception::internal
