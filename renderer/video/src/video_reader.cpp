#include "imuposer/video/video_reader.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

#include <cstring>
#include <fstream>

#include "av_error.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/core/text_file.h"

namespace imuposer {
namespace {

// MP4/MOV top-level boxes (32-bit big-endian size, type; size 1 = a 64-bit size follows; size 0 =
// to the end of the file): whether `moov` comes before `mdat`, and whether the boxes tile the file
// exactly (a box overrunning the file, or bytes after the last box, mean a damaged write).
struct TopLevelBoxes {
  bool moov_before_mdat = false, tile_file = false;
};

TopLevelBoxes walk_top_level_boxes(const std::string& path) {
  TopLevelBoxes out;
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return out;
  const auto file_size = static_cast<std::uint64_t>(in.tellg());
  std::uint64_t offset = 0;
  bool seen_mdat = false, seen_moov = false;
  while (offset < file_size) {
    unsigned char h[16];
    in.seekg(static_cast<std::streamoff>(offset));
    if (!in.read(reinterpret_cast<char*>(h), 8)) return out;
    std::uint64_t size = (std::uint64_t{h[0]} << 24) | (h[1] << 16) | (h[2] << 8) | h[3];
    const std::string type(reinterpret_cast<char*>(h + 4), 4);
    if (type == "moov" && !seen_mdat) out.moov_before_mdat = true;
    seen_moov = seen_moov || type == "moov";
    seen_mdat = seen_mdat || type == "mdat";
    if (size == 1) {
      if (!in.read(reinterpret_cast<char*>(h + 8), 8)) return out;
      size = 0;
      for (int k = 8; k < 16; ++k) size = size << 8 | h[k];
    } else if (size == 0) {
      size = file_size - offset;
    }
    if (size < 8 || size > file_size - offset) return out;  // overruns the file
    offset += size;
  }
  out.tile_file = offset == file_size && seen_moov && seen_mdat;
  return out;
}

struct Resources {
  AVFormatContext* fmt = nullptr;
  AVCodecContext* codec = nullptr;
  AVPacket* packet = nullptr;
  AVFrame* frame = nullptr;
  SwsContext* sws = nullptr;
  ~Resources() {
    sws_freeContext(sws);
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
    avformat_close_input(&fmt);
  }
};

}  // namespace

VideoInfo read_video(const std::string& path, const std::function<void(const Image&)>& on_frame) {
  Resources r;
  av_log_set_level(AV_LOG_ERROR);
  if (const int e = avformat_open_input(&r.fmt, path.c_str(), nullptr, nullptr); e < 0)
    throw InputError(path + ": cannot open as a video (" + av_error_text(e) + ")");
  if (const int e = avformat_find_stream_info(r.fmt, nullptr); e < 0)
    throw InputError(path + ": unreadable video (" + av_error_text(e) + ")");
  const AVCodec* decoder = nullptr;
  const int index = av_find_best_stream(r.fmt, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
  if (index < 0 || !decoder) throw InputError(path + ": no decodable video stream");
  AVStream* stream = r.fmt->streams[index];
  r.codec = avcodec_alloc_context3(decoder);
  avcodec_parameters_to_context(r.codec, stream->codecpar);
  if (const int e = avcodec_open2(r.codec, decoder, nullptr); e < 0)
    throw InputError(path + ": cannot decode (" + av_error_text(e) + ")");
  VideoInfo info;
  info.codec = decoder->name;
  info.width = stream->codecpar->width;
  info.height = stream->codecpar->height;
  const char* pf = av_get_pix_fmt_name(static_cast<AVPixelFormat>(stream->codecpar->format));
  info.pixel_format = pf ? pf : "";
  info.fps = stream->avg_frame_rate.den ? av_q2d(stream->avg_frame_rate) : 0;
  info.duration_s = r.fmt->duration > 0 ? static_cast<double>(r.fmt->duration) / AV_TIME_BASE : 0;
  info.index_before_data = walk_top_level_boxes(path).moov_before_mdat;
  r.packet = av_packet_alloc();
  r.frame = av_frame_alloc();
  Image rgb;
  const auto drain = [&] {
    for (;;) {
      const int e = avcodec_receive_frame(r.codec, r.frame);
      if (e == AVERROR(EAGAIN) || e == AVERROR_EOF) return;
      if (e < 0) throw InputError(path + ": decoding failed (" + av_error_text(e) + ")");
      ++info.frames;
      const std::int64_t pts = r.frame->best_effort_timestamp;
      info.timestamps_s.push_back(pts == AV_NOPTS_VALUE ? -1.0 : static_cast<double>(pts) * av_q2d(stream->time_base));
      if (on_frame) {
        const int w = r.frame->width, h = r.frame->height;
        r.sws = sws_getCachedContext(r.sws, w, h, static_cast<AVPixelFormat>(r.frame->format), w, h, AV_PIX_FMT_RGB24,
                                     SWS_BICUBIC, nullptr, nullptr, nullptr);
        if (r.frame->colorspace == AVCOL_SPC_BT709)
          sws_setColorspaceDetails(r.sws, sws_getCoefficients(SWS_CS_ITU709), r.frame->color_range == AVCOL_RANGE_JPEG,
                                   sws_getCoefficients(SWS_CS_DEFAULT), 1, 0, 1 << 16, 1 << 16);
        rgb = Image(w, h, 3);
        std::uint8_t* planes[1] = {rgb.pixels.data()};
        const int strides[1] = {3 * w};
        sws_scale(r.sws, r.frame->data, r.frame->linesize, 0, h, planes, strides);
        on_frame(rgb);
      }
    }
  };
  while (av_read_frame(r.fmt, r.packet) >= 0) {
    if (r.packet->stream_index == index) {
      const int e = avcodec_send_packet(r.codec, r.packet);
      av_packet_unref(r.packet);
      if (e < 0) throw InputError(path + ": decoding failed (" + av_error_text(e) + ")");
      drain();
    } else {
      av_packet_unref(r.packet);
    }
  }
  avcodec_send_packet(r.codec, nullptr);
  drain();
  return info;
}

VideoInfo probe_video(const std::string& path) {
  require_regular_file(path, "video");
  const bool mp4 = lower_extension(path) == ".mp4";
  const TopLevelBoxes boxes = mp4 ? walk_top_level_boxes(path) : TopLevelBoxes{};
  if (mp4 && !boxes.tile_file) throw InputError(path + ": damaged MP4 (its boxes do not fill the file exactly)");
  Resources r;
  av_log_set_level(AV_LOG_QUIET);
  if (const int e = avformat_open_input(&r.fmt, path.c_str(), nullptr, nullptr); e < 0)
    throw InputError(path + ": cannot open as a video (" + av_error_text(e) + ")");
  if (const int e = avformat_find_stream_info(r.fmt, nullptr); e < 0)
    throw InputError(path + ": unreadable video (" + av_error_text(e) + ")");
  const int index = av_find_best_stream(r.fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (index < 0) throw InputError(path + ": no video stream");
  const AVStream* stream = r.fmt->streams[index];
  VideoInfo info;
  const AVCodecDescriptor* d = avcodec_descriptor_get(stream->codecpar->codec_id);
  info.codec = d ? d->name : "";
  info.width = stream->codecpar->width;
  info.height = stream->codecpar->height;
  const char* pf = av_get_pix_fmt_name(static_cast<AVPixelFormat>(stream->codecpar->format));
  info.pixel_format = pf ? pf : "";
  info.frames = static_cast<int>(stream->nb_frames);
  info.fps = stream->avg_frame_rate.den ? av_q2d(stream->avg_frame_rate) : 0;
  info.duration_s = r.fmt->duration > 0 ? static_cast<double>(r.fmt->duration) / AV_TIME_BASE : 0;
  info.index_before_data = boxes.moov_before_mdat;
  return info;
}

}  // namespace imuposer
