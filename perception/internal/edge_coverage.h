#pragma once
// How much of each pixel around a blob the ball covers: alpha = 1 inside the blob (eroded by a pixel),
// 0 beyond the edge band (the blob dilated by a pixel), and in the band the unmixing of the pixel's
// linear colour p into the ball's colour direction c (unit; any brightness, since shading varies over
// the ball) and the local background g,
//   p = a c + beta g  (least squares)   =>   alpha = 1 - beta .
// g is the ring pixel (2-4 px outside the blob, not another blob) of median brightness in the 3x3 box
// around the first point outwards from the blob's centroid, 1.5 to 5 px on, whose box holds 3 or more
// of them (else the ring's mean within 3 px, else the whole ring's): a textured background varies,
// the nearest side is the one behind the edge (a 7x7 mean around the pixel, which mixes a wall with the
// ground where they meet behind a ball, misses 20-40% more frames by 3 sigma on the rendered test
// set), and a median is not pulled by bright mortar lines or a checker edge.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/image.h"
#include "perception/internal/chessboard_distance.h"
#include "perception/internal/chroma_classifier.h"

namespace eyecatch::perception::internal {

struct EdgeCoverage {
  std::vector<float> alpha;                // w x h, not clamped to [0, 1] (noise is two-sided)
  std::vector<std::uint8_t> band;          // 1 where alpha was measured: outside <= 1, inside < 2
  std::vector<std::uint8_t> outside;       // distance from the blob (0 on it)
  std::vector<std::uint8_t> inside;        // distance from the non-blob (0 off the blob)
  // With unmix_interior: alpha with the interior unmixed too (where a streak's ball was only part of
  // the exposure: its coverage is not 1); else empty.
  std::vector<float> swept_alpha;
  bool resolved = false;                   // the blob has interior pixels (pure ball colour)
  bool grown = false;                      // a streak's tail was taken in (see MeasureCoverage)
  bool reaches_region_edge = false;        // ... up to 5 px from the region's edge (it may go on)
};

// blob and other: w x h masks of the chosen blob and of other ball-coloured blobs, over the region
// at (x0, y0) of the image. max_growth > 0: a motion-blurred ball's streak fades out over more than
// the band, its tail too mixed to pass the chroma test; the band is then grown outwards (up to
// max_growth pixels) over the pixels that still unmix to a clear share of the ball, the ring and
// `outside` taken from the grown set (`inside` stays the chroma blob's). A sharp edge does not grow.
// unmix_interior: the interior unmixed as well, into swept_alpha (the swept-cap fit's coverage).
// Into *out, whose storage is reused (a detection measures a few hundred pixels; allocating for them
// would cost a tenth of it).
void MeasureCoverage(const ImageView<const std::uint8_t>& rgb, int x0, int y0, int w, int h,
                     const std::vector<std::uint8_t>& blob, const std::vector<std::uint8_t>& other,
                     const ChromaClassifier& chroma, int max_growth, bool unmix_interior, EdgeCoverage* out);

}  // namespace eyecatch::perception::internal
