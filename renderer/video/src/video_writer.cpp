#include "imuposer/video/video_writer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string_view>

#include "av_error.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/core/held_temporary.h"
#include "imuposer/core/image_io.h"
#include "imuposer/core/text_file.h"

namespace imuposer {
namespace fs = std::filesystem;

namespace {

constexpr std::array<std::string_view, 10> kPresets = {"ultrafast", "superfast", "veryfast", "faster",   "fast",
                                                       "medium",    "slow",      "slower",   "veryslow", "placebo"};

}  // namespace

struct VideoWriter::Impl {
  std::string path;
  std::optional<HeldTemporary> held;  // the MP4's temporary, or the PNG sequence's staging folder
  bool mp4 = false, finished = false, created_folder = false;
  int width = 0, height = 0, enc_w = 0, enc_h = 0, frames = 0;
  VideoOptions options;
  AVFormatContext* fmt = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* yuv = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  std::vector<std::uint8_t> rgb;  // enc_w × enc_h × 3, the frame with its padding

  [[noreturn]] void fail(const std::string& what, int code) const {
    throw InputError(path + ": " + what + (code < 0 ? " (" + av_error_text(code) + ")" : ""));
  }

  void release() {
    sws_freeContext(sws);
    sws = nullptr;
    av_frame_free(&yuv);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
    if (fmt) {
      if (fmt->pb) avio_closep(&fmt->pb);
      avformat_free_context(fmt);
      fmt = nullptr;
    }
  }

  ~Impl() {
    release();
    if (!finished) {
      std::error_code ec;
      if (held) fs::remove_all(held->path(), ec);
      if (created_folder) fs::remove(path, ec);  // the frame folder this writer made, if still empty
    }
  }

  static std::string frame_name(int f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", f);
    return name;
  }

  // The PNG sequence, complete in its staging folder, replaces the folder's frames: moved in, then
  // the frames a longer earlier sequence left beyond the new last are removed.
  void commit_frames() {
    std::error_code ec;
    for (int f = 0; f < frames; ++f) {
      fs::rename(fs::path(held->path()) / frame_name(f), fs::path(path) / frame_name(f), ec);
      if (ec) throw InputError((fs::path(path) / frame_name(f)).string() + ": cannot move into place (" + ec.message() + ")");
    }
    for (int f = frames; fs::exists(fs::path(path) / frame_name(f), ec); ++f) fs::remove(fs::path(path) / frame_name(f), ec);
    fs::remove_all(held->path(), ec);
  }

  void open_mp4() {
    remove_abandoned_temporaries_of(path);  // of killed runs
    held.emplace(path, HeldTemporary::Kind::file);
    if (avformat_alloc_output_context2(&fmt, nullptr, "mp4", held->path().c_str()) < 0 || !fmt)
      fail("cannot set up an MP4 muxer", -1);
    const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
    if (!h264) throw InputError("this libavcodec has no libx264 encoder (Debian's libavcodec59 has one)");
    stream = avformat_new_stream(fmt, nullptr);
    codec = avcodec_alloc_context3(h264);
    if (!stream || !codec) fail("out of memory", -1);
    const AVRational rate = av_d2q(options.fps, 1 << 16);
    codec->width = enc_w;
    codec->height = enc_h;
    codec->pix_fmt = AV_PIX_FMT_YUV420P;
    codec->time_base = av_inv_q(rate);
    codec->framerate = rate;
    codec->gop_size = std::max(1, static_cast<int>(2 * options.fps));  // a keyframe every 2 s for seeking
    // sRGB frames → BT.709 limited range, tagged as such (what browsers assume for HD video).
    codec->colorspace = AVCOL_SPC_BT709;
    codec->color_primaries = AVCOL_PRI_BT709;
    codec->color_trc = AVCOL_TRC_BT709;
    codec->color_range = AVCOL_RANGE_MPEG;
    if (fmt->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    av_opt_set(codec->priv_data, "preset", options.preset.c_str(), 0);
    av_opt_set(codec->priv_data, "crf", std::to_string(options.crf).c_str(), 0);
    // No MB-tree: with it (and B-frames), Debian's x264 (core 164) reads heap memory it never wrote,
    // so the same frames gave different bytes depending on what the process had freed before (shown
    // with MALLOC_PERTURB_: four fill bytes, four outputs; without MB-tree, one). Reports must repeat
    // byte for byte and a resumed report's items must equal an uninterrupted run's. Cost: ~13 % larger
    // files at the same CRF (measured on the report test's 24 videos).
    av_opt_set(codec->priv_data, "x264-params", "mbtree=0", 0);
    if (const int r = avcodec_open2(codec, h264, nullptr); r < 0) fail("cannot open the H.264 encoder", r);
    if (const int r = avcodec_parameters_from_context(stream->codecpar, codec); r < 0)
      fail("cannot set up the stream", r);
    stream->time_base = codec->time_base;
    stream->avg_frame_rate = rate;
    if (const int r = avio_open(&fmt->pb, held->path().c_str(), AVIO_FLAG_WRITE); r < 0) fail("cannot write", r);
    AVDictionary* mux = nullptr;
    av_dict_set(&mux, "movflags", "+faststart", 0);
    const int r = avformat_write_header(fmt, &mux);
    av_dict_free(&mux);
    if (r < 0) fail("cannot write", r);
    yuv = av_frame_alloc();
    packet = av_packet_alloc();
    if (!yuv || !packet) fail("out of memory", -1);
    yuv->format = AV_PIX_FMT_YUV420P;
    yuv->width = enc_w;
    yuv->height = enc_h;
    if (const int e = av_frame_get_buffer(yuv, 0); e < 0) fail("out of memory", e);
    sws = sws_getContext(enc_w, enc_h, AV_PIX_FMT_RGB24, enc_w, enc_h, AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr,
                         nullptr, nullptr);
    if (!sws) fail("cannot set up the colour conversion", -1);
    sws_setColorspaceDetails(sws, sws_getCoefficients(SWS_CS_DEFAULT), 1, sws_getCoefficients(SWS_CS_ITU709), 0, 0,
                             1 << 16, 1 << 16);
  }

  // Sends `frame` (nullptr: flush) and writes every packet the encoder gives back.
  void encode(AVFrame* frame) {
    if (const int r = avcodec_send_frame(codec, frame); r < 0) fail("encoding failed", r);
    for (;;) {
      const int r = avcodec_receive_packet(codec, packet);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      if (r < 0) fail("encoding failed", r);
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      const int w = av_interleaved_write_frame(fmt, packet);
      if (w < 0) fail("cannot write", w);
      if (fmt->pb->error < 0) fail("cannot write", fmt->pb->error);
    }
  }
};

void check_video_options(const VideoOptions& options, const std::string& what) {
  if (!(options.fps > 0 && options.fps <= 1000)) throw InputError(what + ": fps must be in (0, 1000]");
  if (options.crf < 0 || options.crf > 51)
    throw InputError(what + ": crf must be 0–51 (got " + std::to_string(options.crf) + ")");
  bool known = false;
  for (const auto p : kPresets) known = known || p == options.preset;
  if (!known) throw InputError(what + ": unknown x264 preset '" + options.preset + "' (ultrafast … veryslow)");
}

VideoWriter::VideoWriter(const std::string& path, int width, int height, const VideoOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.width = width;
  m.height = height;
  m.options = options;
  const std::string ext = lower_extension(path);
  m.mp4 = ext == ".mp4";
  if (!m.mp4) {  // a folder for frames, unless it names another video or image format
    for (const char* other : {".avi", ".mov", ".mkv", ".webm", ".gif", ".m4v", ".mpg", ".mpeg", ".png", ".jpg"})
      if (ext == other)
        throw InputError(path + ": unsupported video format '" + ext + "' (expected .mp4, or a folder for PNG frames)");
  }
  if (width < 2 || height < 2)
    throw InputError(path + ": frames of " + std::to_string(width) + "×" + std::to_string(height) + " are too small");
  check_video_options(options, path);
  m.enc_w = m.mp4 ? (width + 1) / 2 * 2 : width;
  m.enc_h = m.mp4 ? (height + 1) / 2 * 2 : height;
  if (m.mp4) {
    const fs::path parent = fs::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !fs::is_directory(parent, ec))
      throw InputError(path + ": no such folder " + parent.string());
    av_log_set_level(AV_LOG_ERROR);
    m.open_mp4();
    m.rgb.assign(static_cast<std::size_t>(m.enc_w) * m.enc_h * 3, 0);
  } else {
    std::error_code ec;
    m.created_folder = !fs::exists(path, ec);
    fs::create_directories(path, ec);
    if (!fs::is_directory(path))
      throw InputError(path + ": cannot create the frame folder" + (ec ? " (" + ec.message() + ")" : ""));
    // Frames go to a hidden staging folder inside it until finish(): a run killed or stopped by a full
    // disk leaves the folder's earlier sequence whole.
    const std::string staging_for = (fs::path(path) / "frames").string();
    remove_abandoned_temporaries_of(staging_for);  // of killed runs
    m.held.emplace(staging_for, HeldTemporary::Kind::folder);
  }
}

VideoWriter::~VideoWriter() = default;

int VideoWriter::frames_written() const {
  return impl_->frames;
}
int VideoWriter::encoded_width() const {
  return impl_->enc_w;
}
int VideoWriter::encoded_height() const {
  return impl_->enc_h;
}

void VideoWriter::write(const Image& frame) {
  Impl& m = *impl_;
  if (m.finished) throw std::invalid_argument("VideoWriter::write after finish");
  if (frame.width != m.width || frame.height != m.height || (frame.channels != 3 && frame.channels != 4))
    throw InputError(m.path + ": frame " + std::to_string(m.frames) + " is " + std::to_string(frame.width) + "×" +
                     std::to_string(frame.height) + "×" + std::to_string(frame.channels) + ", the video is " +
                     std::to_string(m.width) + "×" + std::to_string(m.height) + " RGB(A)");
  if (!m.mp4) {
    write_png(frame.with_channels(3), (fs::path(m.held->path()) / Impl::frame_name(m.frames)).string());
    ++m.frames;
    return;
  }
  // Copy into the even-sized RGB buffer, repeating the last column/row into the padding.
  for (int y = 0; y < m.enc_h; ++y) {
    const std::uint8_t* src = frame.at(0, std::min(y, m.height - 1));
    std::uint8_t* dst = m.rgb.data() + static_cast<std::size_t>(y) * m.enc_w * 3;
    if (frame.channels == 3) {
      std::memcpy(dst, src, static_cast<std::size_t>(m.width) * 3);
    } else {
      for (int x = 0; x < m.width; ++x, src += 4, dst += 3) {
        dst[0] = src[0];
        dst[1] = src[1];
        dst[2] = src[2];
      }
      dst -= static_cast<std::size_t>(m.width) * 3;
    }
    if (m.enc_w > m.width) std::memcpy(dst + 3 * m.width, dst + 3 * (m.width - 1), 3);
  }
  if (const int r = av_frame_make_writable(m.yuv); r < 0) m.fail("out of memory", r);
  const std::uint8_t* planes[1] = {m.rgb.data()};
  const int strides[1] = {3 * m.enc_w};
  sws_scale(m.sws, planes, strides, 0, m.enc_h, m.yuv->data, m.yuv->linesize);
  m.yuv->pts = m.frames++;
  m.encode(m.yuv);
}

void VideoWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  if (!m.mp4) {
    m.commit_frames();
    m.finished = true;
    return;
  }
  if (m.frames == 0) throw InputError(m.path + ": no frames to write");
  m.encode(nullptr);
  if (const int r = av_write_trailer(m.fmt); r < 0) m.fail("cannot write", r);
  if (m.fmt->pb->error < 0) m.fail("cannot write", m.fmt->pb->error);
  if (const int r = avio_closep(&m.fmt->pb); r < 0) m.fail("cannot write", r);
  rename_into_place(m.held->path(), m.path);
  m.finished = true;
  m.release();
}

}  // namespace imuposer
