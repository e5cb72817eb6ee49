#pragma once
// Image files through OpenImageIO: sRGB PNG for colour, EXR for depth (float) and object ids (uint),
// each with string attributes (core/frame_metadata.h). Writes are atomic: a temporary file in the same
// directory, renamed over the target only when complete, so a crash or a full disk leaves nothing
// half-written. All failures throw InputError naming the path.

#include <cstdint>
#include <string>

#include "core/frame_metadata.h"
#include "core/image.h"

namespace eyecatch::render {

void WritePng(const std::string& path, const ImageRgb8& image, const Attributes& attributes);
void WriteExr(const std::string& path, const ImageF& image, const Attributes& attributes);
void WriteExr(const std::string& path, const Image<std::uint32_t>& image, const Attributes& attributes);

// Reads any 8-bit-convertible image as 3-channel sRGB (grey is expanded, alpha dropped) with its
// string attributes.
ImageRgb8 ReadRgb8(const std::string& path, Attributes* attributes);

}  // namespace eyecatch::render
