#pragma once
// An MP4 (mp4v) video of rendered frames, through OpenCV's videoio. Written to a temporary file and
// renamed into place by Finish(), so an interrupted run leaves no half-written video.

#include <memory>
#include <string>

#include "core/image.h"

namespace eyecatch::render {

class VideoWriter {
 public:
  // Throws InputError(path, ...) when the file cannot be opened for writing.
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
