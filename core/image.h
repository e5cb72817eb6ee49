#pragma once
// Images: an owning Image<T> (row-major, interleaved channels) and a non-owning ImageView<T> over any
// buffer with a row stride, so perception can run on a renderer's output, a file read from disk or a
// user's cv::Mat without a copy. Pixel (x, y) has its centre at integer coordinates (OpenCV's
// convention); x grows to the right, y downwards.

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/check.h"

namespace eyecatch {

template <typename T>
class ImageView {
 public:
  ImageView() = default;
  ImageView(T* data, int width, int height, int channels, std::ptrdiff_t row_stride_elems)
      : data_(data), width_(width), height_(height), channels_(channels), stride_(row_stride_elems) {}
  // A view of mutable pixels converts to a view of const pixels.
  template <typename U>
    requires std::is_same_v<const U, T>
  ImageView(const ImageView<U>& other)  // NOLINT: implicit on purpose
      : ImageView(other.data(), other.width(), other.height(), other.channels(), other.row_stride()) {}

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  std::ptrdiff_t row_stride() const { return stride_; }  // in elements
  bool empty() const { return data_ == nullptr || width_ == 0 || height_ == 0; }

  T* row(int y) const { return data_ + y * stride_; }
  T& at(int x, int y, int c = 0) const { return data_[y * stride_ + x * channels_ + c]; }
  T* data() const { return data_; }

 private:
  T* data_ = nullptr;
  int width_ = 0, height_ = 0, channels_ = 0;
  std::ptrdiff_t stride_ = 0;
};

template <typename T>
class Image {
 public:
  Image() = default;
  Image(int width, int height, int channels, T fill = T{})
      : width_(width), height_(height), channels_(channels),
        pixels_(static_cast<std::size_t>(width) * height * channels, fill) {
    EYECATCH_CHECK(width >= 0 && height >= 0 && channels > 0, "bad image size");
  }

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  bool empty() const { return pixels_.empty(); }
  std::size_t size() const { return pixels_.size(); }

  T* data() { return pixels_.data(); }
  const T* data() const { return pixels_.data(); }
  T& at(int x, int y, int c = 0) { return pixels_[(static_cast<std::size_t>(y) * width_ + x) * channels_ + c]; }
  const T& at(int x, int y, int c = 0) const {
    return pixels_[(static_cast<std::size_t>(y) * width_ + x) * channels_ + c];
  }

  ImageView<T> view() { return {data(), width_, height_, channels_, std::ptrdiff_t{width_} * channels_}; }
  ImageView<const T> view() const {
    return {data(), width_, height_, channels_, std::ptrdiff_t{width_} * channels_};
  }
  bool operator==(const Image&) const = default;

 private:
  int width_ = 0, height_ = 0, channels_ = 0;
  std::vector<T> pixels_;
};

using ImageRgb8 = Image<std::uint8_t>;  // sRGB-encoded, 3 channels
using ImageF = Image<float>;

}  // namespace eyecatch
