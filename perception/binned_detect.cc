// The binned path of a ball predicted large (BallDetector::Impl::Detect): the gate's window of the
// image binned s x s, searched and measured through the binned camera model by the binned level's own
// detector, and whether that measurement stands (DetectorOptions::binned_radius_px).

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "perception/internal/detector_impl.h"

namespace eyecatch::perception {

using internal::Window;

namespace {

// w grown by g on every side, inside [0, width) x [0, height).
Window Grown(const Window& w, int g, int width, int height) {
  const int x0 = std::max(0, w.x - g), y0 = std::max(0, w.y - g);
  const int x1 = std::min(width, w.x + w.width + g), y1 = std::min(height, w.y + w.height + g);
  return {x0, y0, x1 - x0, y1 - y0};
}

// (*mixed)[y * box.width + x] = 1 where the 3 x 3 neighbourhood (inside the width x height mask) of the
// box's bin (x, y) holds both 0 and 255: the OR and AND of rows of three, then of three rows.
void MixedBins(const std::uint8_t* mask, int width, int height, const Window& box, std::vector<std::uint8_t>* mixed) {
  const Window rows = Grown(box, 1, width, height);
  thread_local std::vector<std::uint8_t> any, all;
  const std::size_t n = static_cast<std::size_t>(rows.height) * box.width;
  any.resize(n), all.resize(n), mixed->resize(static_cast<std::size_t>(box.area()));
  for (int y = 0; y < rows.height; ++y) {
    const std::uint8_t* m = mask + static_cast<std::ptrdiff_t>(rows.y + y) * width;
    std::uint8_t* o = any.data() + static_cast<std::size_t>(y) * box.width;
    std::uint8_t* a = all.data() + static_cast<std::size_t>(y) * box.width;
    for (int i = 0; i < box.width; ++i) {
      const int x = box.x + i, l = std::max(0, x - 1), r = std::min(width - 1, x + 1);
      o[i] = m[l] | m[x] | m[r], a[i] = m[l] & m[x] & m[r];
    }
  }
  for (int y = 0; y < box.height; ++y) {
    const int r = box.y + y - rows.y, up = std::max(0, r - 1), down = std::min(rows.height - 1, r + 1);
    const std::uint8_t *o0 = &any[up * box.width], *o1 = &any[r * box.width], *o2 = &any[down * box.width];
    const std::uint8_t *a0 = &all[up * box.width], *a1 = &all[r * box.width], *a2 = &all[down * box.width];
    std::uint8_t* out = mixed->data() + static_cast<std::size_t>(y) * box.width;
    for (int i = 0; i < box.width; ++i) out[i] = (o0[i] | o1[i] | o2[i]) != (a0[i] & a1[i] & a2[i]);
  }
}

// n pixels of 3 bytes, `stride` bytes apart from `in`, packed into `out`: four bytes at a time (the
// fourth is the next pixel's first, written over next), the last three at once.
void CopyMiddles(const std::uint8_t* __restrict in, int stride, int n, std::uint8_t* __restrict out) {
  for (int x = 0; x + 1 < n; ++x, in += stride, out += 3) std::memcpy(out, in, 4);
  if (n > 0) std::memcpy(out, in, 3);
}

}  // namespace

int BallDetector::Impl::Binning(double radius_px) const {
  if (!(o_.binned_radius_px > 0)) return 1;
  return std::clamp(static_cast<int>(radius_px / o_.binned_radius_px), 1, o_.max_binning);
}

bool BallDetector::Impl::AtBinnedScale(const Detection& det, int s, const FrameInfo& frame) const {
  const bool exposed = frame.exposure_s > 0;
  const bool clean = det.reason == Reason::kNone || (exposed && det.reason == Reason::kSmeared);
  return det.measurement && det.radius_px >= 0.5 * o_.binned_radius_px * s && clean &&
         (exposed || det.smear <= o_.binned_max_smear);
}

const BallDetector::Impl::Binned& BallDetector::Impl::BinnedAt(int s) const {
  std::call_once(binned_once_[static_cast<std::size_t>(s)],
                 [&] { binned_[static_cast<std::size_t>(s)] = std::make_unique<Binned>(camera_, s, o_); });
  return *binned_[static_cast<std::size_t>(s)];
}

bool BallDetector::Impl::BinWindow(const ImageView<const std::uint8_t>& rgb, const Binned& level, const Window& w,
                                   std::vector<std::uint8_t>* binned, internal::ClassifiedWindow* classified) const {
  // Each bin holds its middle pixel, and the bins where ball-coloured and other samples meet (the
  // outline, an occluder's edge) the mean of their pixels' linear colours, which the coverage unmixes:
  // the work grows with the ball's outline in bins, not its area in pixels.
  const int s = level.camera.factor(), Wb = level.camera.width();
  binned->resize(static_cast<std::size_t>(Wb) * level.camera.height() * 3);
  for (int y = w.y; y < w.y + w.height; ++y) {
    CopyMiddles(rgb.row(s * y + s / 2) + 3 * (s * w.x + s / 2), 3 * s, w.width,
                binned->data() + (static_cast<std::size_t>(y) * Wb + w.x) * 3);
  }
  const ImageView<const std::uint8_t> view(binned->data(), Wb, level.camera.height(), 3, static_cast<std::ptrdiff_t>(Wb) * 3);
  thread_local std::vector<std::uint8_t> mask;
  mask.resize(static_cast<std::size_t>(w.area()));
  const internal::ChromaClassifier& chroma = level.impl.chroma_;
  const Window set = chroma.Classify(view, w, mask.data());
  *classified = {w, mask.data(), set};
  if (set.area() == 0) return false;
  // The mixed bins lie in the set's box and its ring: where a bin's 3 x 3 neighbourhood (in the window)
  // holds both verdicts.
  const Window box = Grown(set, 1, w.width, w.height);
  thread_local std::vector<std::uint8_t> mixed;
  MixedBins(mask.data(), w.width, w.height, box, &mixed);
  const auto& lin = chroma_.linear_table();
  const float scale = 4096.0f / static_cast<float>(s * s);
  int x0 = w.width, y0 = w.height, x1 = -1, y1 = -1;
  for (int y = box.y; y < box.y + box.height; ++y) {
    for (int x = box.x; x < box.x + box.width; ++x) {
      std::uint8_t& m = mask[static_cast<std::size_t>(y) * w.width + x];
      if (mixed[static_cast<std::size_t>(y - box.y) * box.width + x - box.x]) {
        float sum[3] = {0.0f, 0.0f, 0.0f};
        for (int dy = 0; dy < s; ++dy) {
          const std::uint8_t* in = rgb.row(s * (w.y + y) + dy) + 3 * s * (w.x + x);
          for (int i = 0; i < 3 * s; i += 3) sum[0] += lin[in[i]], sum[1] += lin[in[i + 1]], sum[2] += lin[in[i + 2]];
        }
        std::uint8_t* out = binned->data() + (static_cast<std::size_t>(w.y + y) * Wb + w.x + x) * 3;
        for (int c = 0; c < 3; ++c) {
          out[c] = linear_to_srgb_[static_cast<std::size_t>(std::min(4096.0f, sum[c] * scale) + 0.5f)];
        }
        m = chroma.IsBallColoured(out) ? 255 : 0;  // as Classify would now say
      }
      if (m) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  classified->set = x1 < 0 ? Window{0, 0, 0, 0} : Window{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
  return true;
}

Detection BallDetector::Impl::DetectBinned(const ImageView<const std::uint8_t>& rgb, const FrameInfo& frame,
                                           const Gate& gate, int s) const {
  const Binned& level = BinnedAt(s);
  const internal::BinnedCamera& camera = level.camera;
  Gate g = gate;
  g.uv = camera.FromBase(gate.uv);
  g.cov_px = gate.cov_px / (s * s);
  g.radius_px = gate.radius_px / s;
  // The gate's window of the binned image (only the window is written or read: the search stays in it).
  const Window w = level.impl.GateWindow(g);
  thread_local std::vector<std::uint8_t> binned;
  internal::ClassifiedWindow classified;
  // Nothing ball-coloured: the full image tells why.
  if (!BinWindow(rgb, level, w, &binned, &classified)) return Detection{};
  const ImageView<const std::uint8_t> view(binned.data(), camera.width(), camera.height(), 3,
                                           static_cast<std::ptrdiff_t>(camera.width()) * 3);
  Detection det = level.impl.DetectAt(view, frame, g, 0, internal::Search::kWindowOnly, &classified);
  // The pixel fields in this image's pixels.
  det.centre_px = camera.ToBase(det.centre_px);
  det.area_px *= s * s;
  det.radius_px *= s;
  if (det.measurement) det.pixel_rad = camera_.PixelAngularSize(det.centre_px);
  det.binning = s;
  return det;
}

}  // namespace eyecatch::perception
