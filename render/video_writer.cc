#include "render/video_writer.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>

#include "core/check.h"
#include "core/error.h"

namespace eyecatch::render {

namespace fs = std::filesystem;

class VideoWriter::Impl {
 public:
  std::string path, tmp;
  int width, height;  // of the frames given; the video's are rounded up to even
  cv::VideoWriter writer;
  bool finished = false;
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps) : impl_(std::make_unique<Impl>()) {
  const fs::path p(path);
  impl_->path = path;
  impl_->tmp = (p.parent_path() / ("." + p.stem().string() + ".partial" + p.extension().string())).string();
  impl_->width = width;
  impl_->height = height;
  const cv::Size even(width + width % 2, height + height % 2);
  if (!impl_->writer.open(impl_->tmp, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps, even)) {
    throw InputError(path, "", "cannot open the video for writing (H.264 through OpenCV's FFmpeg backend)");
  }
}

VideoWriter::~VideoWriter() {
  if (!impl_->finished) {
    impl_->writer.release();
    std::error_code ec;
    fs::remove(impl_->tmp, ec);
  }
}

void VideoWriter::Add(const ImageRgb8& frame) {
  EYECATCH_CHECK(frame.width() == impl_->width && frame.height() == impl_->height && frame.channels() == 3,
                 "video frame size");
  const cv::Mat rgb(frame.height(), frame.width(), CV_8UC3, const_cast<std::uint8_t*>(frame.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (frame.width() % 2 || frame.height() % 2) {
    cv::copyMakeBorder(bgr, bgr, 0, frame.height() % 2, 0, frame.width() % 2, cv::BORDER_REPLICATE);
  }
  impl_->writer.write(bgr);
}

void VideoWriter::Finish() {
  impl_->writer.release();
  std::error_code ec;
  fs::rename(impl_->tmp, impl_->path, ec);
  if (ec) throw InputError(impl_->path, "", "cannot move the video into place: " + ec.message());
  impl_->finished = true;
}

}  // namespace eyecatch::render
