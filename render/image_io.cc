#include "render/image_io.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "core/check.h"
#include "core/error.h"

namespace eyecatch::render {
namespace {

namespace fs = std::filesystem;

// "dir/name.png" -> "dir/.name.partial.png": same directory (rename is atomic), same extension (the
// writer picks the format from it).
std::string TempPath(const std::string& path) {
  const fs::path p(path);
  return (p.parent_path() / ("." + p.stem().string() + ".partial" + p.extension().string())).string();
}

void Write(const std::string& path, int width, int height, int channels, OIIO::TypeDesc type, const void* pixels,
           const Attributes& attributes, Compression compression, bool exr, const char* channel = nullptr) {
  OIIO::ImageSpec spec(width, height, channels, type);
  if (channel) spec.channelnames = {channel};
  for (const auto& [key, value] : attributes) spec.attribute(key, value);
  const bool fast = compression == Compression::kFast;
  if (exr) {
    spec.attribute("compression", fast ? "zip:1" : "zip");
    spec.attribute("DateTime", "1970:01:01 00:00:00");  // a fixed stamp keeps files byte-identical
  } else {
    // Every row unfiltered (PNG_FILTER_NONE). OpenImageIO's default, 0, lets libpng try all five
    // filters on every row of an 8-bit RGB image: on the eye frames twice the time for larger files
    // (level 6: 7.9 ms and 40 KB against 3.7 ms and 33 KB; level 1: 3.2 ms and 48 KB against 1.8
    // ms and 42 KB), their noise and texture leaving a filter little to predict.
    constexpr int kPngFilterNone = 0x08;
    spec.attribute("png:filter", kPngFilterNone);
    if (fast) spec.attribute("png:compressionLevel", 1);
  }
  const std::string tmp = TempPath(path);
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw InputError(path, "", "cannot create an image writer: " + OIIO::geterror());
  bool ok = out->open(tmp, spec) && out->write_image(type, pixels);
  ok = out->close() && ok;
  if (!ok) {
    const std::string why = out->geterror();
    std::error_code ec;
    fs::remove(tmp, ec);
    throw InputError(path, "", "cannot write the image: " + why);
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path, "", "cannot move the image into place: " + ec.message());
  }
}

void ReadAttributes(const OIIO::ImageSpec& spec, Attributes* attributes) {
  if (!attributes) return;
  attributes->clear();
  for (const auto& p : spec.extra_attribs) {
    if (p.type() == OIIO::TypeDesc::STRING) attributes->emplace_back(p.name().string(), p.get_string());
  }
}

// One named channel of an EXR as float (OIIO converts a uint channel exactly up to 2^24).
ImageF ReadChannel(const std::string& path, const std::string& name, Attributes* attributes) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path, "", "cannot read the image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.width > 16384 || spec.height > 16384) {
    throw InputError(path, "", "unsupported image size");
  }
  const int c = spec.channelindex(name);
  if (c < 0) throw InputError(path, name, "no channel " + name + " in the EXR");
  ImageF image(spec.width, spec.height, 1);
  if (!in->read_image(0, 0, c, c + 1, OIIO::TypeDesc::FLOAT, image.data())) {
    throw InputError(path, name, "cannot decode the image: " + in->geterror());
  }
  ReadAttributes(spec, attributes);
  in->close();
  return image;
}

}  // namespace

void WritePng(const std::string& path, const ImageRgb8& image, const Attributes& attributes, Compression compression) {
  Write(path, image.width(), image.height(), image.channels(), OIIO::TypeDesc::UINT8, image.data(), attributes,
        compression, false);
}

void WriteDepthExr(const std::string& path, const ImageF& depth, const Attributes& attributes, Compression compression) {
  EYECATCH_CHECK(depth.channels() == 1, "depth AOV has one channel");
  Write(path, depth.width(), depth.height(), 1, OIIO::TypeDesc::FLOAT, depth.data(), attributes, compression, true, "Z");
}

void WriteIdExr(const std::string& path, const Image<std::uint32_t>& ids, const Attributes& attributes,
                Compression compression) {
  EYECATCH_CHECK(ids.channels() == 1, "id AOV has one channel");
  ImageF f(ids.width(), ids.height(), 1);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    EYECATCH_CHECK(ids.data()[i] < (1u << 24), "ids are exact in float");
    f.data()[i] = static_cast<float>(ids.data()[i]);
  }
  Write(path, ids.width(), ids.height(), 1, OIIO::TypeDesc::FLOAT, f.data(), attributes, compression, true, "Y");
}

ImageF ReadDepthExr(const std::string& path, Attributes* attributes) { return ReadChannel(path, "Z", attributes); }

Image<std::uint32_t> ReadIdExr(const std::string& path, Attributes* attributes) {
  const ImageF f = ReadChannel(path, "Y", attributes);
  Image<std::uint32_t> ids(f.width(), f.height(), 1);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const float v = f.data()[i];
    if (!(v >= 0 && v < float(1u << 24) && v == std::floor(v))) {
      throw InputError(path, "Y", "an object id that is not a whole number: " + std::to_string(v));
    }
    ids.data()[i] = static_cast<std::uint32_t>(v);
  }
  return ids;
}

ImageRgb8 ReadRgb8(const std::string& path, Attributes* attributes) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path, "", "cannot read the image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.width > 16384 || spec.height > 16384) {
    throw InputError(path, "", "unsupported image size");
  }
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, raw.data())) {
    throw InputError(path, "", "cannot decode the image: " + in->geterror());
  }
  ImageRgb8 image(spec.width, spec.height, 3);
  for (std::size_t i = 0, n = static_cast<std::size_t>(spec.width) * spec.height; i < n; ++i) {
    for (int c = 0; c < 3; ++c) image.data()[3 * i + c] = raw[i * spec.nchannels + (spec.nchannels >= 3 ? c : 0)];
  }
  ReadAttributes(spec, attributes);
  in->close();
  return image;
}

}  // namespace eyecatch::render
