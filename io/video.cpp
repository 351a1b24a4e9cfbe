#include "io/video.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <mutex>
#include <system_error>
#include <utility>

#include "io/internal/frame_pipeline.hpp"
#include "io/internal/video_module.hpp"
#include "io/output_file.hpp"
#include "io/png.hpp"
#include "sim/kinematics/error.hpp"
#include "sim/kinematics/module_loader.hpp"

namespace crashreel {
namespace {

namespace fs = std::filesystem;
using internal::CheckFrame;
using internal::Pipeline;
using internal::QueuedFrame;
using internal::ThreadCpuSeconds;

// x264's own list (x264_preset_names); libx264 is reached only through libavcodec here, so the
// list is kept in the program to give a clear message before the encoder is opened.
constexpr std::array<const char*, 10> kX264Presets = {
    "ultrafast", "superfast", "veryfast", "faster",   "fast",
    "medium",    "slow",      "slower",   "veryslow", "placebo"};

constexpr std::size_t kPngQueueFrames = 4;
constexpr int kPngWriterThreads = 2;  // PNG compression scales with writers (rendering-notes)

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string SizeText(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

// A unique token for the temporary names of one sink.
std::string TempToken() {
  static std::atomic<int> counter{0};
  return std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

// ---------------------------------------------------------------------------------------------
// PNG sequences

// A file name with one %d / %0Nd conversion.
struct FramePattern {
  fs::path folder;
  std::string prefix;
  std::string suffix;
  int width = 0;
  bool zero_pad = false;

  std::string Name(std::int64_t index) const {
    std::string digits = std::to_string(index);
    if (static_cast<int>(digits.size()) < width)
      digits.insert(0, static_cast<std::size_t>(width) - digits.size(), zero_pad ? '0' : ' ');
    return prefix + digits + suffix;
  }
};

FramePattern ParsePattern(const fs::path& output) {
  const auto fail = [&](const std::string& message) {
    throw Error(output.string(), 0,
                "bad frame pattern: " + message + " (expected one %d or %0Nd, e.g. %05d.png)");
  };
  FramePattern pattern;
  pattern.folder = output.parent_path();
  const std::string name = output.filename().string();
  bool found = false;
  std::string* text = &pattern.prefix;
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (name[i] != '%') {
      *text += name[i];
      continue;
    }
    if (i + 1 < name.size() && name[i + 1] == '%') {
      *text += '%';
      ++i;
      continue;
    }
    if (found) fail("more than one frame number");
    std::size_t j = i + 1;
    if (j < name.size() && name[j] == '0') {
      pattern.zero_pad = true;
      ++j;
    }
    std::size_t digits = 0;
    for (; j < name.size() && std::isdigit(static_cast<unsigned char>(name[j])); ++j, ++digits)
      pattern.width = pattern.width * 10 + (name[j] - '0');
    if (digits > 2) fail("field width too large");
    if (j >= name.size() || name[j] != 'd') fail("unsupported conversion");
    found = true;
    text = &pattern.suffix;
    i = j;
  }
  if (!found) fail("no frame number");
  const std::string suffix = Lower(pattern.suffix);
  if (suffix.size() < 4 || suffix.compare(suffix.size() - 4, 4, ".png") != 0)
    throw Error(output.string(), 0, "image sequences are written as PNG: end the pattern in .png");
  return pattern;
}

class PngSequenceSink final : public FrameSink {
 public:
  PngSequenceSink(const fs::path& output, FramePattern pattern, const VideoSettings& settings)
      : output_(output), pattern_(std::move(pattern)), settings_(settings), token_(TempToken()) {
    pipeline_ = std::make_unique<Pipeline>(
        kPngWriterThreads, kPngQueueFrames, [this](QueuedFrame& frame) { Save(frame); },
        "crashreel-png");
  }

  ~PngSequenceSink() override {
    pipeline_.reset();
    if (finished_) return;
    std::error_code ec;
    for (std::int64_t k = 0; k < frames_; ++k) fs::remove(TempPath(k), ec);
  }

  void Write(Image frame) override {
    CRASHREEL_ASSERT(!finished_ && pipeline_);
    CheckFrame(frame, settings_);
    pipeline_->Push({frames_, std::move(frame)});
    ++frames_;
  }
  Image TakeSpare() override { return pipeline_ ? pipeline_->TakeSpare() : Image{}; }

  void Finish() override {
    CRASHREEL_ASSERT(!finished_ && pipeline_);
    pipeline_->Drain();
    pipeline_.reset();
    for (std::int64_t k = 0; k < frames_; ++k) {
      std::error_code ec;
      fs::rename(TempPath(k), FinalPath(k), ec);
      if (ec) {
        // Take back the frames already renamed: a failed run leaves nothing under the pattern.
        for (std::int64_t done = 0; done < k; ++done) fs::remove(FinalPath(done), ec);
        throw Error(FinalPath(k).string(), 0, "cannot write: " + ec.message());
      }
    }
    finished_ = true;
  }

  FrameSinkTimes times() const override { return {0, 1e-9 * static_cast<double>(encode_ns_)}; }
  std::int64_t frames_written() const override { return frames_; }

 private:
  // Runs on a writer thread.
  void Save(const QueuedFrame& frame) {
    try {
      const double t0 = ThreadCpuSeconds();
      WritePng(TempPath(frame.index), frame.image);
      encode_ns_ += static_cast<std::int64_t>(1e9 * (ThreadCpuSeconds() - t0));
    } catch (const Error& e) {
      throw Error(FinalPath(frame.index).string(), 0,
                  std::string("cannot write frame: ") + e.what());
    }
  }

  fs::path FinalPath(std::int64_t index) const { return pattern_.folder / pattern_.Name(index); }
  fs::path TempPath(std::int64_t index) const {
    return pattern_.folder / ("." + pattern_.Name(index) + ".partial-" + token_ + ".png");
  }

  fs::path output_;
  FramePattern pattern_;
  VideoSettings settings_;
  std::string token_;
  std::int64_t frames_ = 0;
  bool finished_ = false;
  std::atomic<std::int64_t> encode_ns_{0};  // CPU of the writer threads, summed
  std::unique_ptr<Pipeline> pipeline_;      // started last, stopped first
};

// ---------------------------------------------------------------------------------------------
// H.264 movies, through the movie module

struct Container {
  const char* extension;
  const char* muxer;
  bool faststart;
};
constexpr std::array<Container, 3> kContainers = {{
    {".mp4", "mp4", true},
    {".mov", "mov", true},
    {".mkv", "matroska", false},
}};

// Opens the module once per process (never closed: libav keeps global state). Throws
// crashreel::Error naming `what` (the movie being written or read) when it cannot be loaded.
const internal::VideoModuleApi& VideoModule(const fs::path& what) {
  static std::mutex mutex;
  static const internal::VideoModuleApi* api = nullptr;
  std::lock_guard lock(mutex);
  if (api) return *api;
  const ModuleFile file{"the movie module", CRASHREEL_VIDEO_MODULE_NAME,
                        CRASHREEL_VIDEO_MODULE_PATH, "movies need libav; run tools/bootstrap"};
  std::string problem;
  using Entry = const internal::VideoModuleApi* (*)();
  const auto entry =
      reinterpret_cast<Entry>(OpenModuleSymbol(file, kCrashreelVideoModuleSymbol, &problem));
  if (!entry) throw Error(what.string(), 0, problem);
  const internal::VideoModuleApi* found = entry();
  if (!found || found->version != internal::kVideoModuleVersion || !found->open_h264 ||
      !found->decode)
    throw Error(what.string(), 0,
                "the movie module is not from this build of crashreel (rebuild it)");
  api = found;
  return *api;
}

}  // namespace

bool IsMovieFile(const fs::path& output) {
  const std::string extension = Lower(output.extension().string());
  return std::any_of(kContainers.begin(), kContainers.end(),
                     [&](const Container& c) { return extension == c.extension; });
}

void PreloadVideoModule() {
  try {
    VideoModule("");
  } catch (const Error&) {
    // Left for OpenFrameSink, which reports it naming the movie.
  }
}

namespace {

// The module's sink writes a temporary file that this sink renames when the movie is complete:
// a failed or interrupted run leaves nothing under the requested name.
class MovieFile final : public FrameSink {
 public:
  MovieFile(const fs::path& output, const VideoSettings& settings, const Container& container)
      : file_(output) {
    sink_ = VideoModule(output).open_h264(output, file_.temp_path(), settings, container.muxer,
                                          container.faststart);
  }
  void Write(Image frame) override { sink_->Write(std::move(frame)); }
  Image TakeSpare() override { return sink_->TakeSpare(); }
  void Finish() override {
    sink_->Finish();
    file_.Commit();
  }
  std::int64_t frames_written() const override { return sink_->frames_written(); }
  FrameSinkTimes times() const override { return sink_->times(); }

 private:
  OutputFile file_;                  // destroyed last: removes the file unless committed
  std::unique_ptr<FrameSink> sink_;  // destroyed first: closes the file
};

std::string SupportedOutputs() {
  return "supported: .mp4, .mov, .mkv (H.264) or a PNG sequence pattern such as frames/%05d.png";
}

}  // namespace

std::unique_ptr<FrameSink> OpenFrameSink(const fs::path& output, const VideoSettings& settings) {
  const auto fail = [&](const std::string& message) { throw Error(output.string(), 0, message); };
  if (settings.width <= 0 || settings.height <= 0)
    fail("frame size must be positive, got " + SizeText(settings.width, settings.height));

  if (output.filename().string().find('%') != std::string::npos) {
    FramePattern pattern = ParsePattern(output);
    RequireOutputFolder(output);
    return std::make_unique<PngSequenceSink>(output, std::move(pattern), settings);
  }

  const std::string extension = Lower(output.extension().string());
  const auto container = std::find_if(kContainers.begin(), kContainers.end(),
                                      [&](const Container& c) { return extension == c.extension; });
  if (container == kContainers.end()) {
    if (extension.empty())
      fail("no file extension to choose the format from; " + SupportedOutputs());
    fail("unsupported output extension '" + extension + "'; " + SupportedOutputs());
  }
  if (settings.fps <= 0) fail("fps must be positive, got " + std::to_string(settings.fps));
  if (settings.crf < 0 || settings.crf > 51)
    fail("crf must be within 0..51, got " + std::to_string(settings.crf));
  if (settings.width % 2 != 0 || settings.height % 2 != 0) {
    const auto even = [](int n) { return n > 1 ? n - n % 2 : 2; };
    fail("H.264 (yuv420p) needs an even width and height, got " +
         SizeText(settings.width, settings.height) + "; use " +
         SizeText(even(settings.width), even(settings.height)));
  }
  if (std::find_if(kX264Presets.begin(), kX264Presets.end(), [&](const char* name) {
        return settings.preset == name;
      }) == kX264Presets.end()) {
    std::string names;
    for (const char* name : kX264Presets) names += (names.empty() ? "" : ", ") + std::string(name);
    fail("unknown x264 preset '" + settings.preset + "'; use one of " + names);
  }
  RequireOutputFolder(output);
  return std::make_unique<MovieFile>(output, settings, *container);
}

DecodedVideo DecodeVideo(const fs::path& path) { return VideoModule(path).decode(path); }

}  // namespace crashreel
