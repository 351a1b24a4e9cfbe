#pragma once
/// @file
/// Streaming frame output (H.264 movies through libav, or numbered PNG sequences) and a
/// whole-file video decoder for tests and `crashreel info`. No libav type appears here.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sim/kinematics/mesh.hpp"

namespace crashreel {

struct VideoSettings {
  int width = 0;                    ///< pixels; even for H.264 (yuv420p)
  int height = 0;                   ///< pixels; even for H.264 (yuv420p)
  int fps = 30;                     ///< frames per second of the output, > 0
  int crf = 18;                     ///< x264 constant rate factor, 0 (lossless) .. 51
  std::string preset = "veryfast";  ///< an x264 preset name, ultrafast .. placebo
};

/// CPU seconds a sink's own threads spent, for benchmarks (crashreel-bench's breakdown).
struct FrameSinkTimes {
  double convert_s = 0;  ///< RGBA to YUV (io/internal/yuv420.hpp); 0 for PNG sequences
  double encode_s = 0;   ///< x264 (the flush at Finish included), or PNG compression and writing
};

/// Streaming frame output. Frames are encoded on a background thread fed through a small bounded
/// queue (memory does not grow with the number of frames), so rendering and encoding overlap.
class FrameSink {
 public:
  /// If Finish() was not called (or failed): stops the thread, removes every temporary file and
  /// leaves nothing under the requested name.
  virtual ~FrameSink() = default;
  /// Queues an RGBA frame of exactly width x height (anything else is a programmer error and
  /// aborts). Blocks while the queue is full. Rethrows an error of the background thread.
  virtual void Write(Image frame) = 0;
  /// A frame the sink has finished with, to draw the next one over (its pixels are stale and
  /// its size that of the frames written), or an empty Image when none is free yet.
  virtual Image TakeSpare() { return {}; }
  /// Drains the queue, flushes the encoder, writes the trailer and renames the output(s) to the
  /// final name(s). Throws crashreel::Error on failure. Call at most once.
  virtual void Finish() = 0;
  /// Frames accepted by Write(); after a successful Finish() the number of frames in the output.
  virtual std::int64_t frames_written() const = 0;
  /// What the sink's threads spent so far; complete after Finish().
  virtual FrameSinkTimes times() const = 0;
};

/// Opens a sink for `output`:
/// - a printf-style frame pattern in the file name ("dir/%05d.png", also "%d"; "%%" is a literal
///   percent sign) -> a numbered PNG sequence, frame k in file k from 0, each written under a
///   hidden temporary name and renamed at Finish(); fps, crf and preset are not used;
/// - ".mp4", ".mov" or ".mkv" -> H.264 (libx264), yuv420p, BT.709 limited range, constant frame
///   rate `fps`, "+faststart" for MP4/MOV so playback starts before the download ends.
/// Throws crashreel::Error naming `output` for an unsupported extension, a bad pattern, a missing
/// output folder, a size that is not positive (or odd, for H.264), fps <= 0, crf outside 0..51,
/// an unknown preset or a missing encoder.
std::unique_ptr<FrameSink> OpenFrameSink(const std::filesystem::path& output,
                                         const VideoSettings& settings);

/// Whether OpenFrameSink writes `output` as a movie (H.264 in one of its containers).
bool IsMovieFile(const std::filesystem::path& output);

/// Loads the movie module (libav, about 50 ms of dynamic loading) ahead of the first
/// OpenFrameSink, from any thread, so that a command can do it while it loads its scene; a
/// failure is left for OpenFrameSink to report.
void PreloadVideoModule();

/// A whole video file decoded into memory.
struct DecodedVideo {
  int width = 0;
  int height = 0;
  double fps = 0;             ///< average frame rate of the stream
  std::string codec;          ///< libav codec name, e.g. "h264"
  std::string pixel_format;   ///< libav pixel format name of the stream, e.g. "yuv420p"
  std::vector<Image> frames;  ///< every frame in presentation order, converted to RGBA
};

/// Decodes the best video stream of `path` (libavformat + libavcodec, swscale to RGBA using the
/// stream's colour matrix and range). Throws crashreel::Error "path: message" on failure.
DecodedVideo DecodeVideo(const std::filesystem::path& path);

}  // namespace crashreel
