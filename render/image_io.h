#pragma once
// Image files through OpenImageIO: sRGB PNG for colour, EXR for the depth and object-id AOVs, each
// with string attributes (core/frame_metadata.h). Depth is one float channel named Z (OpenEXR's name
// for depth); ids are one float channel named Y (grey, which every viewer shows; a uint channel shows
// black), holding the small integer ids exactly. Writes are atomic: a temporary file in the same
// directory, renamed over the target only when complete, so a crash or a full disk leaves nothing
// half-written. All failures throw InputError naming the path.

#include <cstdint>
#include <string>

#include "core/frame_metadata.h"
#include "core/image.h"

namespace eyecatch::render {

// How hard the encoders work. Both are lossless: a file reads back to the same pixels either way.
enum class Compression {
  kSmall,  // PNG deflate level 6 (libpng's default), EXR zip (OpenImageIO's default level): smaller files
  kFast,   // PNG deflate level 1, EXR zip level 1: datasets, where encoding is a large share of a frame
};

void WritePng(const std::string& path, const ImageRgb8& image, const Attributes& attributes,
              Compression compression = Compression::kSmall);
void WriteDepthExr(const std::string& path, const ImageF& depth, const Attributes& attributes,
                   Compression compression = Compression::kSmall);
void WriteIdExr(const std::string& path, const Image<std::uint32_t>& ids, const Attributes& attributes,
                Compression compression = Compression::kSmall);

// The inverses. Throw InputError naming the path when the file is unreadable or lacks the channel (Z,
// or Y of whole numbers); an id EXR from before the float channel (uint32 Y) is read too.
ImageF ReadDepthExr(const std::string& path, Attributes* attributes);
Image<std::uint32_t> ReadIdExr(const std::string& path, Attributes* attributes);

// Reads any 8-bit-convertible image as 3-channel sRGB (grey is expanded, alpha dropped) with its
// string attributes.
ImageRgb8 ReadRgb8(const std::string& path, Attributes* attributes);

}  // namespace eyecatch::render
