// The video decodes as H.264 with every frame given, at the size given (odd sizes rounded up to even).

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "render/video_writer.h"
#include "tests/render/video_probe.h"

namespace eyecatch::render {
namespace {

namespace fs = std::filesystem;

TEST(VideoWriter, WritesH264WithEveryFrameAndRoundsOddSizesUp) {
  const fs::path dir = fs::temp_directory_path() / ("eyecatch_video_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "v.mp4").string();
  constexpr int kFrames = 23;
  {
    VideoWriter w(path, 33, 17, 50.0);
    ImageRgb8 frame(33, 17, 3);
    for (int k = 0; k < kFrames; ++k) {
      for (std::size_t i = 0; i < frame.size(); ++i) frame.data()[i] = static_cast<std::uint8_t>(i * 3 + k * 11);
      w.Add(frame);
    }
    w.Finish();
  }
  const testing::VideoProbe p = testing::ProbeVideo(path);
  EXPECT_EQ(p.fourcc, "avc1");
  EXPECT_EQ(p.frames, kFrames);
  EXPECT_EQ(p.width, 34);
  EXPECT_EQ(p.height, 18);
  if (p.ffprobe.empty()) GTEST_SKIP() << "ffprobe not installed (tools/setup installs ffmpeg): codec unchecked";
  EXPECT_NE(p.ffprobe.find("codec_name=h264\n"), std::string::npos) << p.ffprobe;
  EXPECT_NE(p.ffprobe.find("pix_fmt=yuv420p\n"), std::string::npos) << p.ffprobe;
  EXPECT_NE(p.ffprobe.find("nb_read_frames=" + std::to_string(kFrames) + "\n"), std::string::npos) << p.ffprobe;
  fs::remove_all(dir);
}

TEST(VideoWriter, TheSameFramesGiveTheSameBytesWhateverTheHeapHeld) {
  // Two videos of the same frames, the heap filled with different bytes before and between them:
  // nothing of it reaches the file (OpenCV's FFmpeg writer let it through).
  const fs::path dir = fs::temp_directory_path() / ("eyecatch_video_same_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string bytes[2];
  for (int run = 0; run < 2; ++run) {
    std::vector<std::vector<std::uint8_t>> junk;
    auto scribble = [&](int k) {
      for (int j = 0; j < 8; ++j) junk.emplace_back(1000 + 977 * ((j + k + run) % 13), static_cast<std::uint8_t>(17 * run + j + k));
      junk.erase(junk.begin(), junk.begin() + static_cast<std::ptrdiff_t>(junk.size() / 2));
    };
    scribble(0);
    const std::string path = (dir / ("v" + std::to_string(run) + ".mp4")).string();
    VideoWriter w(path, 96, 64, 50.0);
    ImageRgb8 frame(96, 64, 3);
    for (int k = 0; k < 30; ++k) {
      scribble(k + 1);
      for (std::size_t i = 0; i < frame.size(); ++i) frame.data()[i] = static_cast<std::uint8_t>((i * 7) / 5 + k * 9);
      w.Add(frame);
    }
    w.Finish();
    std::ifstream in(path, std::ios::binary);
    bytes[run].assign(std::istreambuf_iterator<char>(in), {});
  }
  EXPECT_GT(bytes[0].size(), 1000u);
  EXPECT_TRUE(bytes[0] == bytes[1]);
  fs::remove_all(dir);
}

TEST(VideoWriter, UnfinishedVideoLeavesNoFile) {
  const fs::path dir = fs::temp_directory_path() / ("eyecatch_video_partial_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    VideoWriter w((dir / "v.mp4").string(), 32, 16, 50.0);
    w.Add(ImageRgb8(32, 16, 3));
  }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace eyecatch::render
