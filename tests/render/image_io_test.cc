#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "render/image_io.h"

namespace eyecatch::render {
namespace {

namespace fs = std::filesystem;

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class ImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("eyecatch_image_io_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ImageIo, PngRoundTripsPixelsAndMetadata) {
  ImageRgb8 img(17, 9, 3);
  for (std::size_t i = 0; i < img.size(); ++i) img.data()[i] = static_cast<std::uint8_t>(i * 7);
  const std::string path = (dir_ / "a.png").string();
  WritePng(path, img, {{"eyecatch:camera", "pinhole width=17"}, {"eyecatch:t_s", "0.5"}});
  Attributes attrs;
  const ImageRgb8 back = ReadRgb8(path, &attrs);
  EXPECT_TRUE(back == img);
  bool found = false;
  for (const auto& [k, v] : attrs) found |= (k == "eyecatch:camera" && v == "pinhole width=17");
  EXPECT_TRUE(found);
  // No temporary left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 1);
}

TEST_F(ImageIo, ExrIsByteIdenticalAcrossWrites) {
  ImageF depth(8, 8, 1, 2.5f);
  WriteDepthExr((dir_ / "d1.exr").string(), depth, {{"eyecatch:seed", "1"}});
  WriteDepthExr((dir_ / "d2.exr").string(), depth, {{"eyecatch:seed", "1"}});
  EXPECT_EQ(Bytes((dir_ / "d1.exr").string()), Bytes((dir_ / "d2.exr").string()));
}

// The channels as a viewer (or OpenImageIO's own reader) sees them: depth Z, ids a float Y.
TEST_F(ImageIo, DepthIsChannelZAndIdsAFloatChannelY) {
  ImageF depth(5, 3, 1);
  Image<std::uint32_t> ids(5, 3, 1);
  for (std::size_t i = 0; i < depth.size(); ++i) depth.data()[i] = 0.25f * i, ids.data()[i] = i % 4;
  depth.data()[7] = INFINITY;  // nothing hit
  const std::string dp = (dir_ / "d.exr").string(), ip = (dir_ / "i.exr").string();
  WriteDepthExr(dp, depth, {{"eyecatch:t_s", "0.5"}});
  WriteIdExr(ip, ids, {{"eyecatch:t_s", "0.5"}});
  for (const auto& [path, name] : {std::pair{dp, "Z"}, std::pair{ip, "Y"}}) {
    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in) << path;
    ASSERT_EQ(in->spec().nchannels, 1);
    EXPECT_EQ(in->spec().channelnames[0], name);
    EXPECT_EQ(in->spec().format, OIIO::TypeDesc::FLOAT) << path;
  }
  Attributes attrs;
  const ImageF d = ReadDepthExr(dp, &attrs);
  ASSERT_EQ(d.width(), 5);
  for (std::size_t i = 0; i < depth.size(); ++i) EXPECT_EQ(d.data()[i], depth.data()[i]) << i;
  EXPECT_NE(std::find(attrs.begin(), attrs.end(), std::pair<std::string, std::string>("eyecatch:t_s", "0.5")), attrs.end());
  EXPECT_TRUE(ReadIdExr(ip, nullptr) == ids);
  // Each reader refuses the other's file by its channel's name.
  try {
    ReadDepthExr(ip, nullptr);
    ADD_FAILURE() << "an id EXR read as depth";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no channel Z"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadIdExr(dp, nullptr), InputError);
}

TEST_F(ImageIo, UnwritableDirectoryIsAnInputErrorAndLeavesNothing) {
  ImageRgb8 img(4, 4, 3);
  EXPECT_THROW(WritePng((dir_ / "missing" / "a.png").string(), img, {}), InputError);
  EXPECT_THROW(ReadRgb8((dir_ / "nothing.png").string(), nullptr), InputError);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 0);
}

// Compression::kFast is a throughput setting, never a loss: the pixels (the sky's +inf depths too) read
// back exactly as kSmall's do, while the files differ (it is another setting, not the same one).
TEST_F(ImageIo, FastCompressionIsLossless) {
  ImageRgb8 rgb(64, 48, 3);
  ImageF depth(64, 48, 1);
  Image<std::uint32_t> ids(64, 48, 1);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * 64 + x;
      for (int c = 0; c < 3; ++c) rgb.data()[3 * i + c] = static_cast<std::uint8_t>((x * 5 + y * 3 + c * 40 + (x * y) % 7) & 255);
      depth.data()[i] = y < 10 ? INFINITY : 1.0f + 0.013f * x + 0.0007f * static_cast<float>(x * y);
      ids.data()[i] = static_cast<std::uint32_t>((x / 9 + y / 11) % 4);
    }
  }
  const Attributes attrs = {{"eyecatch:seed", "3"}};
  for (const Compression c : {Compression::kSmall, Compression::kFast}) {
    const std::string stem = (dir_ / (c == Compression::kFast ? "fast" : "small")).string();
    WritePng(stem + ".png", rgb, attrs, c);
    WriteDepthExr(stem + "_depth.exr", depth, attrs, c);
    WriteIdExr(stem + "_ids.exr", ids, attrs, c);
    EXPECT_TRUE(ReadRgb8(stem + ".png", nullptr) == rgb);
    const ImageF d = ReadDepthExr(stem + "_depth.exr", nullptr);
    EXPECT_EQ(0, std::memcmp(d.data(), depth.data(), depth.size() * sizeof(float)));
    EXPECT_TRUE(ReadIdExr(stem + "_ids.exr", nullptr) == ids);
  }
  const std::string small = (dir_ / "small").string(), fast = (dir_ / "fast").string();
  EXPECT_NE(Bytes(small + ".png"), Bytes(fast + ".png"));
  EXPECT_NE(Bytes(small + "_depth.exr"), Bytes(fast + "_depth.exr"));
}

}  // namespace
}  // namespace eyecatch::render
