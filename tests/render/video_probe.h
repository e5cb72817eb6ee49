#pragma once
// What a video file holds, decoded: OpenCV's FFmpeg reader counts the frames it can decode, and ffprobe
// (when installed) says the codec and pixel format, which a browser needs (h264, yuv420p).

#include <cstdio>
#include <cstdlib>
#include <string>

#include <opencv2/videoio.hpp>

namespace eyecatch::testing {

struct VideoProbe {
  std::string fourcc;   // the container's codec tag, e.g. "avc1"
  int frames = 0;       // decoded, one by one
  int width = 0, height = 0;
  std::string ffprobe;  // "codec_name=...\nprofile=...\npix_fmt=...\nnb_read_frames=...\n"; empty without ffprobe
};

inline VideoProbe ProbeVideo(const std::string& path) {
  VideoProbe p;
  cv::VideoCapture in(path, cv::CAP_FFMPEG);
  if (!in.isOpened()) return p;
  const int tag = static_cast<int>(in.get(cv::CAP_PROP_FOURCC));
  for (int k = 0; k < 4; ++k) p.fourcc += static_cast<char>((tag >> (8 * k)) & 0xff);
  cv::Mat frame;
  while (in.read(frame)) {
    ++p.frames;
    p.width = frame.cols, p.height = frame.rows;
  }
  if (std::system("command -v ffprobe >/dev/null 2>&1") != 0) return p;
  const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                          "stream=codec_name,profile,pix_fmt,nb_read_frames -of default=noprint_wrappers=1 '" + path + "'";
  if (FILE* f = ::popen(cmd.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, f)) p.ffprobe += buf;
    ::pclose(f);
  }
  return p;
}

}  // namespace eyecatch::testing
