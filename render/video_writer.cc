#include "render/video_writer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <vector>

#include "core/check.h"
#include "core/error.h"

namespace eyecatch::render {

namespace fs = std::filesystem;

namespace {

std::string AvError(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(err, buf, sizeof(buf));
  return buf;
}

// Rows of the staged frame are this many bytes apart, and as many zero bytes follow the last: the
// colour conversion's SIMD reads a little past a row and past the frame's end.
constexpr int kStrideAlign = 64;

}  // namespace

// libavformat, libavcodec (libx264) and libswscale directly, every buffer they read zeroed once and
// owned here, the encoder on one thread: OpenCV's FFmpeg writer encoded from a picture buffer it left
// uninitialised (and read past the caller's frame), so what the heap held reached the video's bytes
// and the same frames made different files from run to run.
class VideoWriter::Impl {
 public:
  std::string path, tmp;
  int width = 0, height = 0;  // of the frames given; the video's are rounded up to even
  int even_width = 0, even_height = 0;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* yuv = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  std::vector<std::uint8_t> staged;  // the RGB frame at even size, rows kStrideAlign-aligned, zero tail
  int stride = 0;
  std::int64_t next_pts = 0;
  bool finished = false;

  ~Impl() {
    sws_freeContext(sws);
    av_packet_free(&packet);
    av_frame_free(&yuv);
    avcodec_free_context(&codec);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }

  [[noreturn]] void Fail(const std::string& what, int err) const {
    throw InputError(path, "", what + (err < 0 ? ": " + AvError(err) : std::string()));
  }

  void Open(double fps);
  void ZeroFrame() {  // the whole of each plane's buffer, padding included
    for (int p = 0; p < AV_NUM_DATA_POINTERS && yuv->buf[p]; ++p) std::memset(yuv->buf[p]->data, 0, yuv->buf[p]->size);
  }
  // Sends a frame (nullptr: the end) and writes what the encoder gives back.
  void Encode(const AVFrame* frame);
};

void VideoWriter::Impl::Open(double fps) {
  static std::once_flag quiet;
  std::call_once(quiet, [] { av_log_set_level(AV_LOG_ERROR); });  // x264's statistics are not ours to print
  int err = avformat_alloc_output_context2(&format, nullptr, "mp4", tmp.c_str());
  if (err < 0 || !format) Fail("cannot make an MP4 container", err);
  const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
  if (!h264) Fail("this FFmpeg has no libx264 encoder (H.264, which browsers play)", 0);
  codec = avcodec_alloc_context3(h264);
  stream = avformat_new_stream(format, nullptr);
  yuv = av_frame_alloc();
  packet = av_packet_alloc();
  if (!codec || !stream || !yuv || !packet) Fail("out of memory for the video", 0);
  const AVRational rate = av_d2q(fps, 1000);
  codec->width = even_width, codec->height = even_height;
  codec->pix_fmt = AV_PIX_FMT_YUV420P;
  codec->time_base = av_inv_q(rate);
  codec->framerate = rate;
  codec->thread_count = 1;  // x264's frame threads: bytes that depend on the machine's core count
  codec->max_b_frames = 0;  // no reordering: every frame's decode time is its own (readers count them all)
  if (format->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(codec->priv_data, "profile", "high", 0);
  av_opt_set(codec->priv_data, "crf", "20", 0);
  av_opt_set(codec->priv_data, "preset", "veryfast", 0);  // a third of medium's time, on one thread
  if ((err = avcodec_open2(codec, h264, nullptr)) < 0) Fail("cannot open the H.264 encoder", err);
  if ((err = avcodec_parameters_from_context(stream->codecpar, codec)) < 0) Fail("cannot set the video stream", err);
  stream->time_base = codec->time_base;
  stream->avg_frame_rate = rate;
  if ((err = avio_open(&format->pb, tmp.c_str(), AVIO_FLAG_WRITE)) < 0) Fail("cannot open the video for writing", err);
  AVDictionary* options = nullptr;
  av_dict_set(&options, "movflags", "+faststart", 0);  // the index first: a browser plays while loading
  err = avformat_write_header(format, &options);
  av_dict_free(&options);
  if (err < 0) Fail("cannot write the video's header", err);

  yuv->format = AV_PIX_FMT_YUV420P;
  yuv->width = even_width, yuv->height = even_height;
  if ((err = av_frame_get_buffer(yuv, kStrideAlign)) < 0) Fail("out of memory for the video", err);
  ZeroFrame();
  stride = (3 * even_width + kStrideAlign - 1) / kStrideAlign * kStrideAlign;
  staged.assign(static_cast<std::size_t>(stride) * even_height + kStrideAlign, 0);
  sws = sws_getContext(even_width, even_height, AV_PIX_FMT_RGB24, even_width, even_height, AV_PIX_FMT_YUV420P,
                       SWS_BICUBIC, nullptr, nullptr, nullptr);
  if (!sws) Fail("cannot convert RGB to YUV for the video", 0);
}

void VideoWriter::Impl::Encode(const AVFrame* frame) {
  int err = avcodec_send_frame(codec, frame);
  if (err < 0) Fail("cannot encode a video frame", err);
  while ((err = avcodec_receive_packet(codec, packet)) >= 0) {
    av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
    packet->stream_index = stream->index;
    err = av_interleaved_write_frame(format, packet);  // takes the packet's data
    if (err < 0) Fail("cannot write the video", err);
  }
  if (err != AVERROR(EAGAIN) && err != AVERROR_EOF) Fail("cannot encode a video frame", err);
}

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps) : impl_(std::make_unique<Impl>()) {
  const fs::path p(path);
  impl_->path = path;
  impl_->tmp = (p.parent_path() / ("." + p.stem().string() + ".partial" + p.extension().string())).string();
  impl_->width = width, impl_->height = height;
  impl_->even_width = width + width % 2, impl_->even_height = height + height % 2;
  if (width <= 0 || height <= 0 || !(fps > 0)) throw InputError(path, "", "a video needs a positive size and rate");
  try {
    impl_->Open(fps);
  } catch (...) {
    const std::string tmp = impl_->tmp;
    impl_.reset();  // closes what was opened
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

VideoWriter::~VideoWriter() {
  if (impl_ && !impl_->finished) {
    const std::string tmp = impl_->tmp;
    impl_.reset();
    std::error_code ec;
    fs::remove(tmp, ec);
  }
}

void VideoWriter::Add(const ImageRgb8& frame) {
  Impl& v = *impl_;
  EYECATCH_CHECK(frame.width() == v.width && frame.height() == v.height && frame.channels() == 3, "video frame size");
  // Staged at even size: an odd last column or row repeated.
  const std::size_t row = 3 * static_cast<std::size_t>(v.width);
  for (int y = 0; y < v.even_height; ++y) {
    const std::uint8_t* src = frame.data() + static_cast<std::size_t>(std::min(y, v.height - 1)) * row;
    std::uint8_t* dst = v.staged.data() + static_cast<std::size_t>(y) * v.stride;
    std::memcpy(dst, src, row);
    if (v.even_width != v.width) std::memcpy(dst + row, src + row - 3, 3);
  }
  if (!av_frame_is_writable(v.yuv)) {  // the encoder kept the last one: a new buffer, zeroed as the first
    const int err = av_frame_make_writable(v.yuv);
    if (err < 0) v.Fail("cannot encode a video frame", err);
    v.ZeroFrame();
  }
  const std::uint8_t* planes[1] = {v.staged.data()};
  const int strides[1] = {v.stride};
  sws_scale(v.sws, planes, strides, 0, v.even_height, v.yuv->data, v.yuv->linesize);
  v.yuv->pts = v.next_pts++;
  v.Encode(v.yuv);
}

void VideoWriter::Finish() {
  Impl& v = *impl_;
  v.Encode(nullptr);
  const int err = av_write_trailer(v.format);
  if (err < 0) v.Fail("cannot finish the video", err);
  avio_closep(&v.format->pb);
  std::error_code ec;
  fs::rename(v.tmp, v.path, ec);
  if (ec) throw InputError(v.path, "", "cannot move the video into place: " + ec.message());
  v.finished = true;
}

}  // namespace eyecatch::render
