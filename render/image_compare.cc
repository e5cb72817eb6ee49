#include "render/image_compare.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/check.h"

namespace eyecatch::render {
namespace {

OIIO::ImageBuf Wrap(const ImageRgb8& img) {
  OIIO::ImageSpec spec(img.width(), img.height(), img.channels(), OIIO::TypeDesc::UINT8);
  OIIO::ImageBuf buf(spec);
  buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, img.data());
  return buf;
}

}  // namespace

CompareResult CompareImages(const ImageRgb8& a, const ImageRgb8& b, const CompareOptions& o) {
  CompareResult r;
  if (a.width() != b.width() || a.height() != b.height() || a.channels() != b.channels()) {
    r.ok = false;
    char buf[128];
    std::snprintf(buf, sizeof buf, "size differs: %dx%dx%d vs %dx%dx%d", a.width(), a.height(), a.channels(), b.width(),
                  b.height(), b.channels());
    r.why = buf;
    return r;
  }
  // Single-threaded: the result must not depend on the machine.
  const auto c = OIIO::ImageBufAlgo::compare(Wrap(a), Wrap(b), static_cast<float>(o.fail), static_cast<float>(o.fail),
                                             OIIO::ROI(), 1);
  r.mean_error = c.meanerror;
  r.rms_error = c.rms_error;
  r.max_error = c.maxerror;
  r.psnr = c.PSNR;
  r.failing_pixels = static_cast<long>(c.nfail);
  r.failing_percent = 100.0 * static_cast<double>(c.nfail) / (static_cast<double>(a.width()) * a.height());
  char buf[200];
  if (r.max_error > o.hard_fail) {
    r.ok = false;
    std::snprintf(buf, sizeof buf, "a pixel differs by %.3f (hard fail above %.3f)", r.max_error, o.hard_fail);
    r.why = buf;
  } else if (r.failing_percent > o.fail_percent) {
    r.ok = false;
    std::snprintf(buf, sizeof buf, "%.2f%% of pixels differ by more than %.3f (allowed %.2f%%)", r.failing_percent, o.fail,
                  o.fail_percent);
    r.why = buf;
  }
  return r;
}

ImageRgb8 DifferenceImage(const ImageRgb8& a, const ImageRgb8& b, double scale) {
  EYECATCH_CHECK(a.width() == b.width() && a.height() == b.height() && a.channels() == b.channels(), "image sizes");
  ImageRgb8 d(a.width(), a.height(), a.channels());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double diff = std::abs(static_cast<double>(a.data()[i]) - b.data()[i]) * scale;
    d.data()[i] = static_cast<std::uint8_t>(std::min(255.0, std::lround(diff) * 1.0));
  }
  return d;
}

}  // namespace eyecatch::render
