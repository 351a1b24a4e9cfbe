// The movie module (see io/internal/video_module.hpp): H.264 writing and video decoding through
// libav, built as crashreel-video.so and opened by io/video.cpp when a movie is written or read.
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

#include <array>
#include <memory>
#include <mutex>
#include <string>

#include "io/internal/frame_pipeline.hpp"
#include "io/internal/video_module.hpp"
#include "io/internal/yuv420.hpp"
#include "io/video.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel {
namespace {

namespace fs = std::filesystem;

// Conversion flags, measured on rendered-like frames (flat shaded boxes over gradients) at
// 64x48, 160x90 and 1280x720 against bilinear, area, point and lanczos: bicubic chroma filtering
// with full-resolution chroma on the RGB side and accurate rounding was best or within 0.5 dB of
// the best. Decoding without SWS_FULL_CHR_H_INT repeats chroma horizontally: 27 dB instead of
// 37 dB at 160x90 through x264 at crf 18.
constexpr int kEncodeSwsFlags = SWS_BICUBIC | SWS_FULL_CHR_H_INP | SWS_ACCURATE_RND;
constexpr int kDecodeSwsFlags = SWS_BICUBIC | SWS_FULL_CHR_H_INT | SWS_ACCURATE_RND;
// H.264's default chroma siting (MPEG-2 "left"): what players assume, and tagged as well.
constexpr AVChromaLocation kChromaLocation = AVCHROMA_LOC_LEFT;

// Frames in flight between the caller and the encoder: enough to smooth out jitter between
// rendering and encoding, small enough that memory stays flat. Job A, 6 alternating rounds:
// 4.667 s median with 8 against 4.710 with 3 (the two drawers wait less on a full queue), for
// 5 x 3.7 MB more at 720p.
constexpr std::size_t kVideoQueueFrames = 8;
std::string AvError(int code) {
  char buffer[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buffer, sizeof buffer);
  return buffer;
}

// libav prints encoder statistics and banners at INFO level; a batch tool wants errors only.
// A program that chose another level keeps it.
void QuietLibav() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_ERROR);
  });
}

struct FormatContextDeleter {
  void operator()(AVFormatContext* context) const {
    if (context->pb && !(context->oformat->flags & AVFMT_NOFILE)) avio_closep(&context->pb);
    avformat_free_context(context);
  }
};
struct InputContextDeleter {
  void operator()(AVFormatContext* context) const { avformat_close_input(&context); }
};
struct CodecContextDeleter {
  void operator()(AVCodecContext* context) const { avcodec_free_context(&context); }
};
struct FrameDeleter {
  void operator()(AVFrame* frame) const { av_frame_free(&frame); }
};
struct PacketDeleter {
  void operator()(AVPacket* packet) const { av_packet_free(&packet); }
};
using OutputContextPtr = std::unique_ptr<AVFormatContext, FormatContextDeleter>;
using InputContextPtr = std::unique_ptr<AVFormatContext, InputContextDeleter>;
using CodecContextPtr = std::unique_ptr<AVCodecContext, CodecContextDeleter>;
using FramePtr = std::unique_ptr<AVFrame, FrameDeleter>;
using PacketPtr = std::unique_ptr<AVPacket, PacketDeleter>;

struct SwsDeleter {
  void operator()(SwsContext* context) const { sws_freeContext(context); }
};
using SwsPtr = std::unique_ptr<SwsContext, SwsDeleter>;

// A same-size converter between RGBA (full range) and a YUV format with the given matrix, range
// and chroma siting; `to_yuv` picks the direction. Returns null when swscale refuses.
SwsPtr MakeConverter(int width, int height, AVPixelFormat yuv, bool to_yuv, AVColorSpace matrix,
                     AVColorRange range, AVChromaLocation siting) {
  SwsPtr sws(sws_alloc_context());
  if (!sws) return nullptr;
  SwsContext* c = sws.get();
  const AVPixelFormat source = to_yuv ? AV_PIX_FMT_RGBA : yuv;
  const AVPixelFormat destination = to_yuv ? yuv : AV_PIX_FMT_RGBA;
  av_opt_set_int(c, "srcw", width, 0);
  av_opt_set_int(c, "srch", height, 0);
  av_opt_set_int(c, "dstw", width, 0);
  av_opt_set_int(c, "dsth", height, 0);
  av_opt_set_int(c, "src_format", source, 0);
  av_opt_set_int(c, "dst_format", destination, 0);
  av_opt_set_int(c, "sws_flags", to_yuv ? kEncodeSwsFlags : kDecodeSwsFlags, 0);
  int x = 0;
  int y = 0;
  if (avcodec_enum_to_chroma_pos(&x, &y, siting) == 0) {
    av_opt_set_int(c, to_yuv ? "dst_h_chr_pos" : "src_h_chr_pos", x, 0);
    av_opt_set_int(c, to_yuv ? "dst_v_chr_pos" : "src_v_chr_pos", y, 0);
  }
  if (sws_init_context(c, nullptr, nullptr) < 0) return nullptr;
  const int* coefficients = sws_getCoefficients(matrix);
  const int yuv_full_range = range == AVCOL_RANGE_JPEG ? 1 : 0;
  // For RGB -> YUV swscale uses the destination table; for YUV -> RGB the source one.
  if (to_yuv)
    sws_setColorspaceDetails(c, coefficients, 1, coefficients, yuv_full_range, 0, 1 << 16, 1 << 16);
  else
    sws_setColorspaceDetails(c, coefficients, yuv_full_range, coefficients, 1, 0, 1 << 16, 1 << 16);
  return sws;
}

// Owns an AVDictionary and lists the keys a libav call did not consume (libav ignores unknown
// options silently otherwise).
class Options {
 public:
  Options() = default;
  Options(const Options&) = delete;
  Options& operator=(const Options&) = delete;
  ~Options() { av_dict_free(&dict_); }
  void Set(const char* key, const std::string& value) {
    av_dict_set(&dict_, key, value.c_str(), 0);
  }
  AVDictionary** get() { return &dict_; }
  std::string Leftover() const {
    std::string keys;
    const AVDictionaryEntry* entry = nullptr;
    while ((entry = av_dict_get(dict_, "", entry, AV_DICT_IGNORE_SUFFIX))) {
      if (!keys.empty()) keys += ", ";
      keys += entry->key;
    }
    return keys;
  }

 private:
  AVDictionary* dict_ = nullptr;
};

class VideoSink final : public FrameSink {
 public:
  VideoSink(const fs::path& output, const fs::path& temp, const VideoSettings& settings,
            const char* muxer, bool faststart)
      : output_(output), settings_(settings), temp_(temp) {
    const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
    if (!codec) Fail("the H.264 encoder libx264 is not available in this libavcodec");

    AVFormatContext* format = nullptr;
    int ret = avformat_alloc_output_context2(&format, nullptr, muxer, temp_.c_str());
    if (ret < 0 || !format) Fail("cannot create the " + std::string(muxer) + " muxer", ret);
    format_.reset(format);
    stream_ = avformat_new_stream(format_.get(), nullptr);
    if (!stream_) Fail("cannot create the video stream");

    codec_.reset(avcodec_alloc_context3(codec));
    if (!codec_) Fail("cannot allocate the encoder");
    AVCodecContext& c = *codec_;
    c.width = settings.width;
    c.height = settings.height;
    c.pix_fmt = AV_PIX_FMT_YUV420P;
    c.time_base = AVRational{1, settings.fps};
    c.framerate = AVRational{settings.fps, 1};
    c.sample_aspect_ratio = AVRational{1, 1};
    // BT.709, limited range: the same matrix as the RGB->YUV conversion below, tagged in the
    // stream so that players and browsers convert back with it.
    c.color_range = AVCOL_RANGE_MPEG;
    c.colorspace = AVCOL_SPC_BT709;
    c.color_primaries = AVCOL_PRI_BT709;
    c.color_trc = AVCOL_TRC_BT709;
    c.chroma_sample_location = kChromaLocation;
    // One x264 thread on its own thread beat x264's automatic threading when rendering runs
    // alongside on two cores (rendering-notes.md).
    c.thread_count = 1;
    if (format_->oformat->flags & AVFMT_GLOBALHEADER) c.flags |= AV_CODEC_FLAG_GLOBAL_HEADER;

    Options codec_options;
    codec_options.Set("preset", settings.preset);
    codec_options.Set("crf", std::to_string(settings.crf));
    ret = avcodec_open2(&c, codec, codec_options.get());
    if (ret < 0) Fail("cannot open libx264 (preset '" + settings.preset + "')", ret);
    if (const auto unused = codec_options.Leftover(); !unused.empty())
      Fail("libx264 did not accept the option(s) " + unused);

    ret = avcodec_parameters_from_context(stream_->codecpar, &c);
    if (ret < 0) Fail("cannot set the stream parameters", ret);
    stream_->time_base = c.time_base;
    stream_->avg_frame_rate = c.framerate;

    if (!(format_->oformat->flags & AVFMT_NOFILE)) {
      ret = avio_open(&format_->pb, temp_.c_str(), AVIO_FLAG_WRITE);
      if (ret < 0) Fail("cannot open for writing", ret);
    }
    Options muxer_options;
    if (faststart) muxer_options.Set("movflags", "+faststart");
    ret = avformat_write_header(format_.get(), muxer_options.get());
    if (ret < 0) Fail("cannot write the header", ret);
    if (const auto unused = muxer_options.Leftover(); !unused.empty())
      Fail("the muxer did not accept the option(s) " + unused);

    // The same conversion as swscale's with these flags (within one level), in about a third of
    // its time where the processor has AVX2 (io/internal/yuv420.hpp); swscale otherwise.
    if (!internal::Yuv420VectorsAvailable()) {
      sws_ = MakeConverter(c.width, c.height, c.pix_fmt, true, c.colorspace, c.color_range,
                           c.chroma_sample_location);
      if (!sws_) Fail("cannot create the RGBA to YUV converter");
    }

    yuv_.reset(av_frame_alloc());
    packet_.reset(av_packet_alloc());
    if (!yuv_ || !packet_) Fail("out of memory");
    yuv_->format = c.pix_fmt;
    yuv_->width = c.width;
    yuv_->height = c.height;
    yuv_->color_range = c.color_range;
    yuv_->colorspace = c.colorspace;
    yuv_->color_primaries = c.color_primaries;
    yuv_->color_trc = c.color_trc;
    ret = av_frame_get_buffer(yuv_.get(), 0);
    if (ret < 0) Fail("cannot allocate a frame", ret);

    pipeline_ = std::make_unique<internal::Pipeline>(
        1, kVideoQueueFrames, [this](internal::QueuedFrame& frame) { Encode(frame); },
        "crashreel-x264");
  }

  ~VideoSink() override {
    pipeline_.reset();
    // The members close the file without a trailer; the caller removes it.
  }

  void Write(Image frame) override {
    CRASHREEL_ASSERT(!finished_ && pipeline_);
    internal::CheckFrame(frame, settings_);
    pipeline_->Push({frames_, std::move(frame)});
    ++frames_;
  }
  Image TakeSpare() override { return pipeline_ ? pipeline_->TakeSpare() : Image{}; }

  void Finish() override {
    CRASHREEL_ASSERT(!finished_ && pipeline_);
    pipeline_->Drain();
    pipeline_.reset();
    if (frames_ == 0) Fail("no frames to encode");
    const double flush_start = internal::ThreadCpuSeconds();
    Send(nullptr);  // x264 holds frames back for B-frames and lookahead: flush them all
    times_.encode_s += internal::ThreadCpuSeconds() - flush_start;
    int ret = av_write_trailer(format_.get());
    if (ret < 0) Fail("cannot write the trailer", ret);
    if (!(format_->oformat->flags & AVFMT_NOFILE)) {
      ret = avio_closep(&format_->pb);
      if (ret < 0) Fail("write failed (disk full?)", ret);
    }
    finished_ = true;
  }

  std::int64_t frames_written() const override { return frames_; }
  FrameSinkTimes times() const override { return times_; }  // written by one thread at a time

 private:
  [[noreturn]] void Fail(const std::string& message, int code = 0) const {
    throw Error(output_.string(), 0, code < 0 ? message + ": " + AvError(code) : message);
  }

  // Runs on the encoder thread.
  void Encode(internal::QueuedFrame& frame) {
    int ret = av_frame_make_writable(yuv_.get());
    if (ret < 0) Fail("cannot reuse the frame buffer", ret);
    const std::uint8_t* source[] = {frame.image.rgba.data()};
    const int stride[] = {frame.image.width * 4};
    const double t0 = internal::ThreadCpuSeconds();
    if (sws_)
      sws_scale(sws_.get(), source, stride, 0, frame.image.height, yuv_->data, yuv_->linesize);
    else
      internal::RgbaToYuv420Bt709(frame.image.rgba.data(), frame.image.width, frame.image.height,
                                  {yuv_->data[0], yuv_->linesize[0], yuv_->data[1],
                                   yuv_->linesize[1], yuv_->data[2], yuv_->linesize[2]});
    const double t1 = internal::ThreadCpuSeconds();
    yuv_->pts = frame.index;
    Send(yuv_.get());
    times_.convert_s += t1 - t0;
    times_.encode_s += internal::ThreadCpuSeconds() - t1;
  }

  // Sends a frame (nullptr: end of stream) and writes every packet the encoder has ready.
  void Send(const AVFrame* frame) {
    int ret = avcodec_send_frame(codec_.get(), frame);
    if (ret < 0) Fail("encoding failed", ret);
    for (;;) {
      ret = avcodec_receive_packet(codec_.get(), packet_.get());
      if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return;
      if (ret < 0) Fail("encoding failed", ret);
      // libx264 leaves the duration at 0, which makes the MP4 one frame short.
      if (packet_->duration == 0) packet_->duration = 1;
      av_packet_rescale_ts(packet_.get(), codec_->time_base, stream_->time_base);
      packet_->stream_index = stream_->index;
      ret = av_interleaved_write_frame(format_.get(), packet_.get());  // unrefs the packet
      if (ret < 0) Fail("write failed", ret);
    }
  }

  fs::path output_;
  VideoSettings settings_;
  fs::path temp_;  // written here; the caller renames it after Finish()
  OutputContextPtr format_;
  AVStream* stream_ = nullptr;
  CodecContextPtr codec_;
  SwsPtr sws_;  // null where io/internal/yuv420.hpp converts
  FramePtr yuv_;
  PacketPtr packet_;
  std::int64_t frames_ = 0;
  bool finished_ = false;
  FrameSinkTimes times_;
  std::unique_ptr<internal::Pipeline> pipeline_;  // started last, stopped first
};

DecodedVideo Decode(const fs::path& path) {
  const auto fail = [&](const std::string& message, int code = 0) {
    throw Error(path.string(), 0, code < 0 ? message + ": " + AvError(code) : message);
  };

  AVFormatContext* raw_format = nullptr;
  int ret = avformat_open_input(&raw_format, path.c_str(), nullptr, nullptr);
  if (ret < 0) fail("cannot open video", ret);
  InputContextPtr format(raw_format);
  ret = avformat_find_stream_info(format.get(), nullptr);
  if (ret < 0) fail("cannot read stream information", ret);

  const AVCodec* codec = nullptr;
  const int index = av_find_best_stream(format.get(), AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
  if (index == AVERROR_DECODER_NOT_FOUND) fail("no decoder for its video stream");
  if (index < 0) fail("no video stream");
  const AVStream& stream = *format->streams[index];

  CodecContextPtr decoder(avcodec_alloc_context3(codec));
  if (!decoder) fail("cannot allocate the decoder");
  ret = avcodec_parameters_to_context(decoder.get(), stream.codecpar);
  if (ret < 0) fail("cannot set up the decoder", ret);
  decoder->thread_count = 0;  // automatic
  ret = avcodec_open2(decoder.get(), codec, nullptr);
  if (ret < 0) fail("cannot open the decoder", ret);

  DecodedVideo video;
  video.width = stream.codecpar->width;
  video.height = stream.codecpar->height;
  video.codec = avcodec_get_name(stream.codecpar->codec_id);
  if (const char* name = av_get_pix_fmt_name(static_cast<AVPixelFormat>(stream.codecpar->format)))
    video.pixel_format = name;
  const AVRational rate = stream.avg_frame_rate.num > 0 && stream.avg_frame_rate.den > 0
                              ? stream.avg_frame_rate
                              : stream.r_frame_rate;
  if (rate.num > 0 && rate.den > 0) video.fps = av_q2d(rate);

  FramePtr frame(av_frame_alloc());
  PacketPtr packet(av_packet_alloc());
  if (!frame || !packet) fail("out of memory");
  SwsPtr sws;
  std::array<int, 6> sws_key{};  // what `sws` was made for

  const auto convert = [&] {
    // An unspecified siting in H.264 means "left"; other codecs get swscale's default.
    AVChromaLocation siting = frame->chroma_location;
    if (siting == AVCHROMA_LOC_UNSPECIFIED && stream.codecpar->codec_id == AV_CODEC_ID_H264)
      siting = AVCHROMA_LOC_LEFT;
    const std::array<int, 6> key = {frame->width,      frame->height,      frame->format,
                                    frame->colorspace, frame->color_range, siting};
    if (!sws || key != sws_key) {
      sws = MakeConverter(frame->width, frame->height, static_cast<AVPixelFormat>(frame->format),
                          false, frame->colorspace, frame->color_range, siting);
      if (!sws)
        fail("cannot convert frames of pixel format " + std::to_string(frame->format) + " to RGBA");
      sws_key = key;
    }
    Image image(frame->width, frame->height);
    std::uint8_t* destination[] = {image.rgba.data()};
    const int stride[] = {image.width * 4};
    sws_scale(sws.get(), frame->data, frame->linesize, 0, frame->height, destination, stride);
    video.frames.push_back(std::move(image));
  };
  const auto receive = [&] {
    for (;;) {
      ret = avcodec_receive_frame(decoder.get(), frame.get());
      if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return;
      if (ret < 0) fail("decoding failed", ret);
      convert();
      av_frame_unref(frame.get());
    }
  };

  while ((ret = av_read_frame(format.get(), packet.get())) >= 0) {
    if (packet->stream_index == index) {
      const int sent = avcodec_send_packet(decoder.get(), packet.get());
      av_packet_unref(packet.get());
      if (sent < 0) fail("decoding failed", sent);
      receive();
    } else {
      av_packet_unref(packet.get());
    }
  }
  if (ret != AVERROR_EOF) fail("read failed", ret);
  ret = avcodec_send_packet(decoder.get(), nullptr);
  if (ret < 0) fail("decoding failed", ret);
  receive();
  return video;
}

std::unique_ptr<FrameSink> OpenH264(const fs::path& output, const fs::path& temp,
                                    const VideoSettings& settings, const char* muxer,
                                    bool faststart) {
  QuietLibav();
  return std::make_unique<VideoSink>(output, temp, settings, muxer, faststart);
}

DecodedVideo DecodeQuietly(const fs::path& path) {
  QuietLibav();
  return Decode(path);
}

}  // namespace
}  // namespace crashreel

extern "C" const crashreel::internal::VideoModuleApi* crashreel_video_module() {
  static const crashreel::internal::VideoModuleApi api{
      crashreel::internal::kVideoModuleVersion, &crashreel::OpenH264, &crashreel::DecodeQuietly};
  return &api;
}
