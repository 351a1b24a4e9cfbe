#pragma once
// The interface between io/video.cpp and the movie module (io/video_libav.cpp, built as the
// shared module crashreel-video.so beside the programs). Only the module links libav and its
// codec libraries (x264, dav1d, rav1e, SVT-AV1, ...: about 120 shared libraries), so a program
// that writes no movie (a still, a simulation, `info`, `hic`) does not load them at start-up:
// io/video.cpp opens the module the first time a movie is written or read.
// The module is built from this source tree in the same build: no versioning beyond a check of
// kVideoModuleVersion.

#include <filesystem>
#include <memory>

#include "io/video.hpp"

namespace crashreel::internal {

inline constexpr int kVideoModuleVersion = 1;

struct VideoModuleApi {
  int version = 0;  ///< kVideoModuleVersion of the module's build
  /// An H.264 sink writing `temp` (the caller owns the final name and renames `temp` to it after
  /// Finish()); errors name `output`. `muxer` is libavformat's name ("mp4", "mov", "matroska").
  /// The settings are already checked by OpenFrameSink.
  std::unique_ptr<FrameSink> (*open_h264)(const std::filesystem::path& output,
                                          const std::filesystem::path& temp,
                                          const VideoSettings& settings, const char* muxer,
                                          bool faststart) = nullptr;
  /// DecodeVideo's implementation.
  DecodedVideo (*decode)(const std::filesystem::path& path) = nullptr;
};

}  // namespace crashreel::internal

/// The module's one exported symbol.
extern "C" const crashreel::internal::VideoModuleApi* crashreel_video_module();
inline constexpr const char* kCrashreelVideoModuleSymbol = "crashreel_video_module";
