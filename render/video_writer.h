#pragma once
// An MP4 video of rendered frames: H.264 (libx264 through FFmpeg's libraries, tag avc1), High
// profile, yuv420p, CRF 20 (preset veryfast), which browsers play (MPEG-4 Part 2 they refuse). yuv420p needs even sizes,
// so an odd width or height gets its last column or row repeated. Deterministic: the same frames give
// the same bytes (one encoder thread, every buffer the encoder reads initialised). Written to a
// temporary file and renamed into place by Finish(), so an interrupted run leaves no half-written video.

#include <memory>
#include <string>

#include "core/image.h"

namespace eyecatch::render {

class VideoWriter {
 public:
  // Throws InputError(path, ...) when the file cannot be opened for writing (or this FFmpeg has no
  // libx264: no silent fallback to a codec browsers cannot play).
  VideoWriter(const std::string& path, int width, int height, double fps);
  ~VideoWriter();  // without Finish(): the partial file is removed
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void Add(const ImageRgb8& frame);  // same size as declared
  void Finish();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace eyecatch::render
