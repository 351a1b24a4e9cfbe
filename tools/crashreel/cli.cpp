#include "tools/crashreel/cli.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>
#include <set>
#include <thread>

#include "io/iso_mme.hpp"
#include "io/lsdyna_deck.hpp"
#include "io/output_file.hpp"
#include "io/png.hpp"
#include "io/sim_config.hpp"
#include "io/text.hpp"
#include "io/video.hpp"
#include "pipeline/render_setup.hpp"
#include "pipeline/scene_setup.hpp"
#include "render/renderer.hpp"
#include "sim/kinematics/error.hpp"
#include "tools/crashreel/args.hpp"
#include "tools/crashreel/heap.hpp"
#include "tools/crashreel/import_command.hpp"
#include "tools/crashreel/injury_commands.hpp"
#include "tools/crashreel/iso_mme_command.hpp"
#include "tools/crashreel/lsdyna_info.hpp"
#include "tools/crashreel/marker_info.hpp"
#include "tools/crashreel/movie.hpp"
#include "tools/crashreel/opensim_info.hpp"
#include "tools/crashreel/plot_command.hpp"
#include "tools/crashreel/simulate_command.hpp"
#include "tools/crashreel/study_command.hpp"

namespace crashreel::cli {

using namespace crashreel::pipeline;  // scene loading and render set-up

std::atomic<int> g_interrupted{0};

namespace {

constexpr const char* kUsage =
    "usage: crashreel <command> [options]\n"
    "\n"
    "commands:\n"
    "  demo [-o DIR]                        simulate FAR 25.562 Test 2 with a seat row ahead into\n"
    "                                       DIR/run, render DIR/movie.mp4 and DIR/stills/*.png,\n"
    "                                       print the summary (default DIR: ./crashreel-demo)\n"
    "  render SCENE.yaml -o OUT.mp4         H.264 movie (or -o DIR/%05d.png: image sequence)\n"
    "         [--from T0] [--to T1]         a window of the run (seconds, or e.g. 85ms)\n"
    "  still SCENE.yaml --time T -o OUT.png report still at simulation time T (or --frame N);\n"
    "                                       several --time/--frame with {t} or {frame} in OUT\n"
    "  info SCENE.yaml                      validate and summarise the scene\n"
    "  render|still|info MODEL.osim         an OpenSim model moved by a motion (.mot/.sto of\n"
    "         [--motion M.mot]              coordinates or body kinematics; none: default pose)\n"
    "  info M.mot|M.sto [--model X.osim]    what an OpenSim table holds\n"
    "  info TEST.mme [--object N --seat P]  an ISO-MME test (.mme, its folder or a .zip): header\n"
    "                                       and channels (code decoded, filter, unit, rate)\n"
    "  info binout|nodout|rbdout            LS-DYNA output: nodes, rigid bodies, states, time\n"
    "         [--units L-T-M]               range, other branches (units as stated: mm-ms-kg)\n"
    "  info MODEL.k [--units L-T-M]         an LS-DYNA keyword deck: parts, nodes, elements,\n"
    "                                       rigid parts, bounding box\n"
    "  render|still MODEL.k --motion BINOUT a deck's parts moved by its binout (nodout, rbdout)\n"
    "         --units L-T-M\n"
    "  info FILE.c3d | FILE.trc             markers (labels, rate, frames, units, gaps), analog\n"
    "                                       channels, C3D processor type and parameters\n"
    "  simulate CONFIG.yaml -o RUN_DIR      planar occupant run (assets/runs/*.yaml): poses.csv,\n"
    "           [--quiet]                   sled.csv, channels.csv, summary.json, scene.yaml\n"
    "           [--iso-mme]                 also RUN_DIR/iso-mme/<title>.mme + Channel/ (ISO/TS "
    "13499)\n"
    "           [--c3d]                     also RUN_DIR/targets.c3d: the head's film targets\n"
    "  study STUDY.yaml -o DIR [-j N]       a parametric study (assets/studies/*.yaml): variants\n"
    "        [--quiet]                      in parallel processes (default: all cores) as run\n"
    "                                       folders DIR/variants/<k>/, study.csv, study.json,\n"
    "                                       plots/, contact-sheet.png; a rerun resumes\n"
    "        [--collect]                    only the tables, plots and sheet from DIR as it is\n"
    "        [--slurm [--dry-run]]          a Slurm job array and a dependent collect job:\n"
    "        [--chunk C] [--max-running K]  C variants per task, at most K tasks at once,\n"
    "        [--partition P] [--time T] [--mem M] [--account A] [--sbatch --opt=value ...]\n"
    "  import FILE -o RUN_DIR               a test, marker or other tool's file as a run folder\n"
    "         [--format F] [--map MAP.yaml] (poses.csv, channels.csv, points.csv, events.csv,\n"
    "         [--seat S] [--object O]       scene.yaml); formats: README \"Data from other "
    "tools\"\n"
    "\n"
    "  plot RUN... --channels A,B -o OUT.svg  time histories for reports (PNG, SVG, PDF): one\n"
    "       [--channels C ...] [--label L,M] plot per --channels, the runs overlaid, HIC window\n"
    "       [--cfc N] [--hic 36|15|none]    shaded on head accelerations, events marked\n"
    "       [--units us|si] [--from T0 --to T1] [--size WxH] [--title T]\n"
    "\n"
    "injury criteria (channel CSV: time_s, then <name>_<unit> columns; or an ISO-MME test, with\n"
    "--object N --seat P choosing the occupant when it has several; README):\n"
    "  hic FILE.csv|TEST.mme                HIC of the head resultant (head_ax/ay/az), or of\n"
    "      [--column C | --columns X,Y,Z]   one channel or the resultant of two or three\n"
    "      [--window 15|36|none|MS]         window limit (default 36; none with --from/--to)\n"
    "      [--from T0] [--to T1]            search inside an interval (FAR: head contact)\n"
    "      [--cfc 60|180|600|1000] [--iso6487]  SAE J211 filter first (ISO 6487 constant)\n"
    "      [--json]                         {\"hic\", \"t1\", \"t2\", \"window_ms\"}\n"
    "  criteria CHANNELS.csv|TEST.mme       every criterion the channel names allow: head HIC,\n"
    "      [--from T0 --to T1] [--no-filter] SI, 3 ms clips; chest clips; DRI; lumbar, strap,\n"
    "      [--json]                         femur loads; FAR 25.562/23.562 pass/fail\n"
    "  padding --speed V | --speeds A:B:STEP  head strike on linear padding (half-sine):\n"
    "      [--mass M]                       head mass, e.g. 10lb or 4.5kg (default 9.29lb)\n"
    "      [--stiffness K]                  peak g, duration, crush, HIC of one padding\n"
    "      [--table PADS.csv]               check name,stiffness_<u>,thickness_<u> rows\n"
    "                                       (neither: allowable stiffness for the HIC limit)\n"
    "      [--window 15|36|none|MS] [--hic-limit H] [--units us|si] [--csv]\n"
    "      speeds in ft/s, m/s, km/h, mph; stiffness in lb/in, N/mm, kN/m, N/m\n"
    "\n"
    "overrides of scene keys (render, still, info):\n"
    "  --size WxH  --fps N  --slowdown K  --speed D (delay per pose sample, 1/100 s)\n"
    "  --crf N  --preset NAME (x264)  --no-aa\n"
    "  --mode shaded|wireframe|hidden-line  --ref sled|ground  --no-grid\n"
    "  --camera side|right|front|rear|top|iso  --camera-script FILE|NAME\n"
    "  --zoom Z  --azimuth DEG  --elevation DEG\n"
    "  --seat2 [--row-pitch X]  --title TEXT  --no-time\n"
    "  --quiet                             no progress line (warnings are still printed)\n"
    "\n"
    "Warnings of loading go to stderr as 'warning: ...' lines, for every command.\n"
    "other: --help, --version\n";

const std::vector<Flag> kOverrideFlags = {
    {"--size", true},          {"--fps", true},     {"--slowdown", true},  {"--crf", true},
    {"--preset", true},        {"--mode", true},    {"--ref", true},       {"--camera", true},
    {"--zoom", true},          {"--azimuth", true}, {"--elevation", true}, {"--no-grid", false},
    {"--no-time", false},      {"--no-aa", false},  {"--seat2", false},    {"--row-pitch", true},
    {"--camera-script", true}, {"--speed", true},   {"--title", true},     {"--quiet", false}};

void PrintWarnings(const std::vector<std::string>& warnings, std::ostream& err) {
  for (const std::string& w : warnings) err << "warning: " << w << "\n";
  err.flush();
}

// Progress lines go to a terminal only, and not with --quiet.
bool ShowProgress(const Arguments& a) { return !a.Has("--quiet") && ::isatty(2) != 0; }

std::filesystem::path AssetDir() {
  if (const char* env = std::getenv("CRASHREEL_ASSETS"); env && *env) return env;
  return CRASHREEL_ASSET_DIR;
}

// A camera script by path, or by the name of one shipped in assets/cameras/.
std::filesystem::path CameraScriptPath(const std::string& name) {
  std::error_code ec;
  if (std::filesystem::exists(name, ec)) return name;
  const auto shipped = AssetDir() / "cameras" / (name + ".yaml");
  if (name.find('/') == std::string::npos && std::filesystem::exists(shipped, ec)) return shipped;
  std::string known;
  for (const auto& entry : std::filesystem::directory_iterator(AssetDir() / "cameras", ec))
    known += (known.empty() ? "" : ", ") + entry.path().stem().string();
  throw UsageError("--camera-script " + name + ": no such file, nor a shipped camera (" + known +
                   ")");
}

void ApplyOverrides(const Arguments& a, LoadedScene* scene) {
  SceneSpec* spec = &scene->spec;
  if (const auto* v = a.Value("--size")) {
    const auto x = v->find('x');
    if (x == std::string::npos)
      throw UsageError("--size needs WxH, e.g. 1280x720, got '" + *v + "'");
    spec->output.width = ParseInt("--size", v->substr(0, x), 16, 8192);
    spec->output.height = ParseInt("--size", v->substr(x + 1), 16, 8192);
  }
  if (const auto* v = a.Value("--fps")) spec->output.fps = ParseInt("--fps", *v, 1, 240);
  if (const auto* v = a.Value("--slowdown"))
    spec->output.slowdown = ParsePositive("--slowdown", *v);
  if (const auto* v = a.Value("--crf")) spec->output.crf = ParseInt("--crf", *v, 0, 51);
  if (const auto* v = a.Value("--preset")) spec->output.preset = *v;
  if (const auto* v = a.Value("--mode"))
    spec->view.mode = ParseChoice<ViewMode>("--mode", *v,
                                            {{"shaded", ViewMode::kShaded},
                                             {"wireframe", ViewMode::kWireframe},
                                             {"hidden-line", ViewMode::kHiddenLine}});
  if (const auto* v = a.Value("--ref"))
    spec->view.ref = ParseChoice<RefFrame>(
        "--ref", *v, {{"sled", RefFrame::kSled}, {"ground", RefFrame::kGround}});
  if (const auto* v = a.Value("--camera"); v && !a.Value("--camera-script")) {
    const auto& names = CameraPresetNames();
    const std::vector<std::string_view> views(names.begin(), names.end());
    if (!IsOneOf(*v, views)) throw UsageError(OneOfMessage("--camera", *v, views));
    spec->camera.preset = *v;
    // A preset on the command line replaces an explicit camera of the scene.
    spec->camera.eye.reset();
    spec->camera.target.reset();
  }
  if (const auto* v = a.Value("--zoom")) spec->camera.zoom = ParsePositive("--zoom", *v);
  auto angle = [&](const char* flag, int limit, double* out) {
    if (const auto* v = a.Value(flag)) {
      const auto d = ParseDouble(*v);
      if (!d || !std::isfinite(*d) || std::abs(*d) > limit)
        throw UsageError(std::string(flag) + " needs degrees within -" + std::to_string(limit) +
                         ".." + std::to_string(limit) + ", got '" + *v + "'");
      *out = *d;
    }
  };
  angle("--azimuth", 360, &spec->camera.azimuth_deg);
  angle("--elevation", 90, &spec->camera.elevation_deg);
  if (a.Has("--no-grid")) spec->view.grid = false;
  if (a.Has("--no-time")) spec->overlay.time = false;
  if (a.Has("--no-aa")) spec->output.antialias = false;
  if (const auto* v = a.Value("--title")) spec->overlay.title = *v;
  if (a.Has("--seat2") || a.Value("--row-pitch")) {
    if (!spec->seat2) spec->seat2 = Seat2Spec{};
    if (const auto* v = a.Value("--row-pitch"))
      spec->seat2->row_pitch = ParsePositive("--row-pitch", *v) * spec->metres_per_unit;
  }
  if (const auto* v = a.Value("--camera-script")) {
    if (a.Value("--camera")) throw UsageError("give --camera or --camera-script, not both");
    spec->camera = LoadCameraScript(CameraScriptPath(*v), spec->metres_per_unit);
  }
  if (const auto* v = a.Value("--speed")) {
    // The seed's speed dial: the delay between pictures (pose samples) in hundredths of a
    // second of the movie.
    if (a.Value("--slowdown")) throw UsageError("give --slowdown or --speed, not both");
    const double delay = ParsePositive("--speed", *v) / 100;
    const double interval = scene->SampleInterval();
    if (!(interval > 0)) throw UsageError("--speed needs a pose track with more than one sample");
    spec->output.slowdown = delay / interval;
  }
}

std::string Scene(const Arguments& a, const std::string& command) {
  if (a.positional.empty())
    throw UsageError("'" + command + "' needs a scene file: crashreel " + command +
                     " SCENE.yaml ...");
  if (a.positional.size() > 1) throw UsageError("unexpected argument '" + a.positional[1] + "'");
  return a.positional[0];
}

std::string RequiredOutput(const Arguments& a, const std::string& command) {
  const auto* o = a.Value("--output");
  if (!o || o->empty()) throw UsageError("'" + command + "' needs an output: -o FILE");
  return *o;
}

std::string FormatTime(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", t);
  return buffer;
}

void CheckPngName(const std::filesystem::path& out) {
  if (out.extension() != ".png")
    throw UsageError(out.string() + ": a still is a PNG; name it *.png");
}

// Replaces {t} (seconds, 3 decimals) and {frame} (5 digits) in an output name.
std::string Expand(const std::string& pattern, double t, std::int64_t frame) {
  std::string out;
  for (std::size_t i = 0; i < pattern.size();) {
    if (pattern.compare(i, 3, "{t}") == 0) {
      out += FormatTime(t);
      i += 3;
    } else if (pattern.compare(i, 7, "{frame}") == 0) {
      char buffer[24];
      std::snprintf(buffer, sizeof buffer, "%05lld", static_cast<long long>(frame));
      out += buffer;
      i += 7;
    } else {
      out += pattern[i++];
    }
  }
  return out;
}

// An OpenSim model given in place of a scene: the scene SceneOfModel makes of it and --motion.
LoadedScene LoadModelOrScene(const Arguments& a, const std::string& command) {
  const std::filesystem::path file = Scene(a, command);
  const auto* motion = a.Value("--motion");
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".mot" || ext == ".sto")
    throw UsageError("a motion needs its model: crashreel " + command + " MODEL.osim --motion " +
                     file.string() + " ...");
  if (ext == ".osim")
    return LoadSceneFiles(
        SceneOfModel(file, motion ? std::optional<std::filesystem::path>(*motion) : std::nullopt));
  const auto* units = a.Value("--units");
  if (IsKeywordDeckPath(file)) {
    const std::string usage =
        "crashreel " + command + " " + file.string() + " --motion binout0000 --units mm-ms-kg ...";
    if (!motion) throw UsageError("a keyword deck needs its run: " + usage);
    if (!units) throw UsageError("a keyword deck does not record its units; state them: " + usage);
    LsDynaUnits u;
    try {
      u = ParseLsDynaUnits(*units);
    } catch (const Error& e) {
      throw UsageError(std::string("--units: ") + e.what());
    }
    return LoadSceneFiles(SceneOfDeck(file, *motion, u));
  }
  if (units)
    throw UsageError("--units goes with an LS-DYNA keyword deck (MODEL.k --motion binout0000)");
  if (motion)
    throw UsageError(
        "--motion goes with an OpenSim model (MODEL.osim) or a keyword deck (MODEL.k), not a "
        "scene");
  return LoadSceneFiles(file);
}

// Loads the scene, prints what loading had to say and applies the command line.
LoadedScene LoadWithOverrides(const Arguments& a, const std::string& command, std::ostream& err) {
  LoadedScene scene = LoadModelOrScene(a, command);
  PrintWarnings(scene.warnings, err);
  ApplyOverrides(a, &scene);
  return scene;
}

// Loads shared modules on a thread of its own while the command goes on (joined when this goes
// out of scope, whatever happens meanwhile): the movie module (libav, about 50 ms of dynamic
// loading) for a command that writes a movie, then the GL module (libOSMesa and LLVM, about
// 60 ms) for one that draws. One thread: the dynamic loader takes them one at a time anyway.
class ModulesAhead {
 public:
  ModulesAhead(bool movie, bool gl) {
    if (movie || gl)
      thread_ = std::thread([movie, gl] {
        if (movie) PreloadVideoModule();
        if (gl) render::PreloadGlModule();
      });
  }
  ModulesAhead(const ModulesAhead&) = delete;
  ModulesAhead& operator=(const ModulesAhead&) = delete;
  ~ModulesAhead() {
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::thread thread_;
};

// What a still or a movie of the demo scene allocates while it loads and draws (heap.hpp).
constexpr std::size_t kDrawingHeap = 64u << 20;

int Still(const Arguments& a, std::ostream& out, std::ostream& err) {
  const ModulesAhead ahead(/*movie=*/false, /*gl=*/true);
  const HeapPrefault prefault(kDrawingHeap);
  LoadedScene scene = LoadWithOverrides(a, "still", err);
  const std::string output = RequiredOutput(a, "still");
  const Timeline timeline = scene.timeline();
  const std::int64_t n = timeline.FrameCount();
  struct Shot {
    double t;
    std::int64_t frame;  // -1 when asked by time
  };
  std::vector<Shot> shots;
  if (const auto it = a.repeated.find("--time"); it != a.repeated.end()) {
    for (const std::string& v : it->second) {
      const double t = ParseSeconds("--time", v);
      // Half a nanosecond of slack absorbs decimal input of an end time.
      if (t < scene.range.start - 5e-10 || t > scene.range.end + 5e-10)
        throw UsageError("--time " + v + " is outside the run (" + FormatTime(scene.range.start) +
                         " .. " + FormatTime(scene.range.end) + " s)");
      shots.push_back({std::clamp(t, scene.range.start, scene.range.end), -1});
    }
  }
  if (const auto it = a.repeated.find("--frame"); it != a.repeated.end()) {
    for (const std::string& f : it->second) {
      const auto k = ParseDouble(f);
      if (!k || *k != std::floor(*k) || *k < 0 || *k >= static_cast<double>(n))
        throw UsageError("--frame " + f + " is not a frame of the movie (0 .. " +
                         std::to_string(n - 1) + " at " + std::to_string(scene.spec.output.fps) +
                         " fps, slowdown " + FormatTime(scene.spec.output.slowdown) + ")");
      const auto frame = static_cast<std::int64_t>(*k);
      shots.push_back({timeline.TimeOf(frame), frame});
    }
  }
  if (shots.empty()) throw UsageError("'still' needs --time T (seconds) or --frame N");
  const bool placeholder =
      output.find("{t}") != std::string::npos || output.find("{frame}") != std::string::npos;
  if (shots.size() > 1 && !placeholder)
    throw UsageError(
        "several stills need {t} or {frame} in the output name, e.g. -o still_{t}.png");
  // Check every name before rendering anything.
  std::vector<std::filesystem::path> paths;
  std::vector<std::int64_t> frames;
  for (const Shot& shot : shots) {
    // A still asked by time is numbered as the nearest movie frame.
    const std::int64_t frame =
        shot.frame >= 0 ? shot.frame
                        : static_cast<std::int64_t>(std::llround(
                              (shot.t - timeline.start) * timeline.frames_per_second_of_sim));
    frames.push_back(frame);
    paths.push_back(Expand(output, shot.t, frame));
    CheckPngName(paths.back());
    RequireOutputFolder(paths.back());
  }
  const RenderSetup setup = PrepareRender(std::move(scene));  // scene is not used below
  FrameRenderer renderer(setup);
  // Every still under its temporary name first; all appear together at the end, so an
  // interrupt leaves none of them.
  std::vector<std::unique_ptr<OutputFile>> files;
  for (std::size_t i = 0; i < shots.size(); ++i) {
    if (g_interrupted) throw Interrupted(paths[i].string());
    Image image;
    renderer.Draw(shots[i].t, frames[i], &image);
    files.push_back(std::make_unique<OutputFile>(paths[i]));
    WritePng(files.back()->temp_path(), image);
  }
  if (g_interrupted) throw Interrupted(output);
  for (std::size_t i = 0; i < shots.size(); ++i) {
    files[i]->Commit();
    out << paths[i].string() << "  t = " << FormatTime(shots[i].t) << " s\n";
  }
  return 0;
}

}  // namespace

namespace {

// Drawers for a movie: one per core, at most two. llvmpipe rasterises the scenes of every GL
// context of a process with one set of threads (its screen's), so a second context gains by
// overlapping one frame's GL submission, vertex work and binning (the caller's share, about a
// third of a frame's drawing) with the other's rasterisation; a third adds nothing (Job A, 3
// alternating rounds: 5.35-5.55 s with one, 5.13-5.31 s with two, 5.22-5.28 s with three).
int MovieDrawers() {
  return std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 2);
}

// llvmpipe's rasteriser threads for a movie, set before anything starts a thread or a GL context
// (llvmpipe reads LP_NUM_THREADS when the first context makes its screen): with two drawers
// on two cores, three instead of its default of one per core, which keeps both cores busy when
// one drawer waits on the other's rasterisation or x264 has a frame less to do. Job A, 6
// alternating rounds on 2 cores: 4.595 s median with 2, 4.497 with 3, 4.535 with 4. Untried on
// other core counts, which keep llvmpipe's default; a user's own LP_NUM_THREADS is kept.
void RasteriserThreadsForMovies() {
  if (MovieDrawers() == 2 && std::thread::hardware_concurrency() == 2)
    setenv("LP_NUM_THREADS", "3", /*overwrite=*/0);
}

}  // namespace

// The drawing below the encoder: this thread, and llvmpipe's rasteriser threads that the GL
// context made after this inherits the setting from, run 5 nice levels below the encoder's
// thread (made by the sink, before). On two cores the encoder (x264, one thread) and the two
// rasterisers compete; given equal shares x264 falls behind, the frame queue fills and a core
// idles while the drawing waits for it. With x264 served first it keeps one core and the drawing
// takes the rest. Job A (1280x720, 300 frames), 4 alternating rounds on a shared machine: median
// 6.56 s at the same level, 5.80 / 5.85 / 5.85 s at 3 / 5 / 8 levels below (CPU 9.5 -> 8.9 s).
// Linux keeps a nice value per thread; lowering it back needs privilege, so the rest of the
// command (the demo's stills) stays there, which costs nothing on its own.
static void YieldToTheEncoder() {
  constexpr int kDrawingBelowEncoder = 5;
  const auto self = static_cast<id_t>(gettid());
  errno = 0;
  const int now = getpriority(PRIO_PROCESS, self);
  if (errno == 0) setpriority(PRIO_PROCESS, self, std::min(19, now + kDrawingBelowEncoder));
}

// `shown` is the name printed for `output` (the demo renders into a staging folder).
void RenderMovie(const LoadedScene& scene, const RenderSetup& setup, const Timeline& timeline,
                 const std::string& output, const std::string& shown, std::ostream& out,
                 bool progress, int drawers) {
  VideoSettings settings;
  settings.width = scene.spec.output.width;
  settings.height = scene.spec.output.height;
  settings.fps = scene.spec.output.fps;
  settings.crf = scene.spec.output.crf;
  settings.preset = scene.spec.output.preset;
  auto sink = OpenFrameSink(output, settings);
  YieldToTheEncoder();
  const std::int64_t n = timeline.FrameCount();
  drawers = static_cast<int>(std::clamp<std::int64_t>(drawers, 1, std::max<std::int64_t>(1, n)));
  const auto started = std::chrono::steady_clock::now();
  // Drawer i draws frames i, i + drawers, ... (each drawer its own GL context and overlays) and
  // hands them to the sink in order: the drawer whose frame is next writes it, the others wait.
  // Each frame is drawn over one the sink is done with (no zeroed 3.7 MB buffer a 720p frame).
  std::mutex mutex;
  std::condition_variable turn;
  std::int64_t next = 0;
  bool stop = false;
  std::exception_ptr error;
  auto draw = [&](int first) {
    try {
      FrameRenderer renderer(setup);
      for (std::int64_t k = first; k < n; k += drawers) {
        if (g_interrupted) break;
        Image image = sink->TakeSpare();  // the sink takes care of its own locking
        renderer.Draw(timeline.TimeOf(k), k, &image);
        std::unique_lock<std::mutex> lock(mutex);
        turn.wait(lock, [&] { return next == k || stop; });
        if (stop) return;
        // Leaving by exception removes the partial movie (the sink's temporary file).
        sink->Write(std::move(image));
        next = k + 1;
        if (progress && (k % 10 == 0 || k + 1 == n))
          std::fprintf(stderr, "\rcrashreel: frame %lld/%lld", static_cast<long long>(k + 1),
                       static_cast<long long>(n));
        turn.notify_all();
      }
      if (!g_interrupted) return;
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(mutex);
    stop = true;
    turn.notify_all();
  };
  std::vector<std::thread> others;
  for (int i = 1; i < drawers; ++i) others.emplace_back(draw, i);
  draw(0);
  for (std::thread& t : others) t.join();
  if (error) std::rethrow_exception(error);
  if (g_interrupted) {
    if (progress) std::fprintf(stderr, "\n");
    throw Interrupted(shown);
  }
  sink->Finish();
  if (progress) std::fprintf(stderr, "\n");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  char line[160];
  std::snprintf(line, sizeof line, "  %lld frames, t = %s .. %s s, %.1f fps rendered\n",
                static_cast<long long>(n), FormatTime(timeline.start).c_str(),
                FormatTime(timeline.TimeOf(n - 1)).c_str(), static_cast<double>(n) / seconds);
  out << shown << line;
}

namespace {

int Render(const Arguments& a, std::ostream& out, std::ostream& err) {
  // The modules' dynamic loading beside the scene's loading.
  const auto* named = a.Value("--output");
  if (named && IsMovieFile(*named)) RasteriserThreadsForMovies();
  const ModulesAhead ahead(named && IsMovieFile(*named), /*gl=*/true);
  const HeapPrefault prefault(kDrawingHeap);
  const LoadedScene scene = LoadWithOverrides(a, "render", err);
  const std::string output = RequiredOutput(a, "render");
  Timeline timeline = scene.timeline();
  auto window = [&](const char* flag, double* bound) {
    if (const auto* v = a.Value(flag)) {
      const double t = ParseSeconds(flag, *v);
      if (t < scene.range.start - 5e-10 || t > scene.range.end + 5e-10)
        throw UsageError(std::string(flag) + " " + *v + " is outside the run (" +
                         FormatTime(scene.range.start) + " .. " + FormatTime(scene.range.end) +
                         " s)");
      *bound = std::clamp(t, scene.range.start, scene.range.end);
    }
  };
  window("--from", &timeline.start);
  window("--to", &timeline.end);
  if (timeline.end < timeline.start) throw UsageError("--to is before --from");
  const RenderSetup setup = PrepareRender(scene);
  RenderMovie(scene, setup, timeline, output, output, out, ShowProgress(a), MovieDrawers());
  return 0;
}

void PrintBox(std::ostream& out, const Eigen::AlignedBox3d& b) {
  char line[200];
  std::snprintf(line, sizeof line, "x %.3f .. %.3f, y %.3f .. %.3f, z %.3f .. %.3f m", b.min().x(),
                b.max().x(), b.min().y(), b.max().y(), b.min().z(), b.max().z());
  out << line;
}

int Info(const Arguments& a, std::ostream& out, std::ostream& err) {
  if (!a.positional.empty() && IsOpenSimFile(a.positional[0]) && a.positional.size() == 1) {
    const auto* other = a.Value("--motion") ? a.Value("--motion") : a.Value("--model");
    return OpenSimInfo(a.positional[0],
                       other ? std::optional<std::filesystem::path>(*other) : std::nullopt, out,
                       err);
  }
  const LoadedScene scene = LoadWithOverrides(a, "info", err);
  const RenderSetup setup = PrepareRender(scene);
  const SceneSpec& s = scene.spec;
  out << "scene     " << s.file.string() << " (units " << s.units << ")\n";
  out << "poses     " << s.poses.file.string() << ": " << scene.model.poses.segments.size()
      << " segments, " << scene.model.poses.SampleCount()
      << " samples, run t = " << FormatTime(scene.range.start) << " .. "
      << FormatTime(scene.range.end) << " s\n";
  if (scene.model.sled)
    out << "sled      " << s.sled->string() << ": " << scene.model.sled->times.size()
        << " samples, t = " << FormatTime(scene.model.sled->Range().start) << " .. "
        << FormatTime(scene.model.sled->Range().end) << " s\n";
  else
    out << "sled      none (the sled frame stands still)\n";
  if (s.occupant.file.empty())
    out << "occupant  none (the geometry below comes from the model, deck or objects)\n";
  else
    out << "occupant  " << s.occupant.file.string() << ": " << s.occupant.segments.size()
        << " segments\n";
  std::size_t triangles = 0;
  for (const GeometryInfo& g : scene.geometry) {
    char line[400];
    const Eigen::Vector3d size =
        g.bounds.isEmpty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(g.bounds.sizes());
    std::snprintf(
        line, sizeof line,
        "  %-16s %-4s %7zu triangles %6zu polygons %5zu lines  %.3f x %.3f x %.3f m  %s\n",
        g.body.c_str(), g.format.c_str(), g.triangles, g.polygons, g.lines, size.x(), size.y(),
        size.z(), g.file.filename().c_str());
    out << line;
    triangles += g.triangles;
  }
  out << "objects   " << s.objects.size() << "\n";
  for (const ObjectSpec& o : s.objects)
    out << "  " << o.name << " ("
        << (!o.segment.empty()            ? "on segment " + o.segment
            : o.attach == Attach::kGround ? std::string("ground")
                                          : std::string("sled"))
        << ") " << o.geometry.filename().string() << "\n";
  if (s.seat2) {
    char line[120];
    std::snprintf(line, sizeof line, "seat2     a second seat row %.3f m (%g %s) ahead\n",
                  s.seat2->row_pitch, s.seat2->row_pitch / s.metres_per_unit, s.units.c_str());
    out << line;
  }
  out << "geometry  " << scene.meshes.size() << " meshes, " << triangles << " triangles\n";
  static const char* kModes[] = {"shaded", "wireframe", "hidden-line"};
  out << "view      " << kModes[static_cast<int>(s.view.mode)] << ", "
      << (s.view.ref == RefFrame::kGround ? "ground" : "sled") << " frame";
  if (setup.grid_spacing > 0) {
    char line[80];
    std::snprintf(line, sizeof line, ", grid every %g %s", setup.grid_spacing / s.metres_per_unit,
                  s.units.c_str());
    out << line;
  }
  out << "\n";
  static const char* kFits[] = {"animation", "initial", "bounds"};
  out << "camera    "
      << (s.camera.Explicit() ? std::string("explicit") : "preset " + s.camera.preset) << ", "
      << (s.camera.perspective ? "perspective" : "orthographic") << ", fit "
      << (s.camera.follow && !s.camera.fit_given ? "initial"
                                                 : kFits[static_cast<int>(s.camera.fit)]);
  if (!s.camera.keys.empty()) out << ", " << s.camera.keys.size() << " keys";
  if (s.camera.follow)
    out << ", follows " << s.camera.follow->segment << " (smoothing "
        << s.camera.follow->smoothing * 1000 << " ms)";
  out << "\n";
  const Timeline t = scene.timeline();
  char line[200];
  std::snprintf(
      line, sizeof line, "output    %dx%d, %d fps, slowdown %g: %lld frames, %.2f s of video\n",
      s.output.width, s.output.height, s.output.fps, s.output.slowdown,
      static_cast<long long>(t.FrameCount()), static_cast<double>(t.FrameCount()) / s.output.fps);
  out << line;
  out << "extent    ";
  PrintBox(out, setup.bounds);
  out << " (whole run, " << (s.view.ref == RefFrame::kGround ? "ground" : "sled") << " frame)\n";
  for (const std::string& note : scene.notes) out << "fit       " << note << "\n";
  // The warnings themselves went to stderr with every command's.
  out << "warnings  "
      << (scene.warnings.empty() ? "none" : std::to_string(scene.warnings.size()) + " (on stderr)")
      << "\n";
  return 0;
}

// The demo's folder is built under a hidden staging name beside it and moved into place when
// complete, so an interrupted or failed demo leaves nothing under DIR. An existing DIR is
// replaced only when it holds nothing but an earlier demo's entries.
class StagedFolder {
 public:
  explicit StagedFolder(const std::filesystem::path& dir) : dir_(dir.lexically_normal()) {
    if (dir_.filename().empty()) dir_ = dir_.parent_path();  // "out/" is "out"
    std::error_code ec;
    if (std::filesystem::exists(dir_, ec)) {
      if (!std::filesystem::is_directory(dir_, ec))
        throw UsageError(dir_.string() + " exists and is not a folder; give another -o");
      for (const auto& entry : std::filesystem::directory_iterator(dir_, ec)) {
        const std::string name = entry.path().filename().string();
        if (name != "run" && name != "stills" && name != "movie.mp4")
          throw UsageError(dir_.string() + " exists and holds '" + name +
                           "', which is not from a crashreel demo; give another -o");
      }
    }
    const std::filesystem::path parent = dir_.parent_path().empty() ? "." : dir_.parent_path();
    stage_ = parent / ("." + dir_.filename().string() + ".partial-" + std::to_string(::getpid()));
    std::filesystem::remove_all(stage_, ec);
    std::filesystem::create_directories(stage_, ec);
    if (ec) throw Error(dir_.string(), 0, "cannot create the demo folder: " + ec.message());
  }
  ~StagedFolder() {
    std::error_code ec;
    if (!committed_) std::filesystem::remove_all(stage_, ec);
  }
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  const std::filesystem::path& stage() const { return stage_; }
  void Commit() {
    std::error_code ec;
    const std::filesystem::path old = stage_.string() + "-old";
    const bool replace = std::filesystem::exists(dir_, ec);
    if (replace) std::filesystem::rename(dir_, old, ec);
    if (!ec) std::filesystem::rename(stage_, dir_, ec);
    if (ec) {
      std::error_code back;
      if (replace && !std::filesystem::exists(dir_, back)) std::filesystem::rename(old, dir_, back);
      throw Error(dir_.string(), 0, "cannot write: " + ec.message());
    }
    committed_ = true;
    if (replace) std::filesystem::remove_all(old, ec);
  }

 private:
  std::filesystem::path dir_, stage_;
  bool committed_ = false;
};

// The whole pipeline on the shipped FAR 25.562 Test 2 config with a seat row 35 in ahead:
// simulate into DIR/run, render DIR/movie.mp4, stills at the start, at the maximum head
// excursion, at the head strike (if any) and at the end, and print the summary.
int Demo(const Arguments& a, std::ostream& out, std::ostream& err) {
  if (!a.positional.empty()) throw UsageError("unexpected argument '" + a.positional[0] + "'");
  RasteriserThreadsForMovies();
  const std::filesystem::path dir = a.Value("--output") ? *a.Value("--output") : "crashreel-demo";
  const auto config_file = AssetDir() / "runs" / "far25-562-test2.yaml";
  SimConfigFile config = ReadSimConfig(config_file);
  config.config.front = dynamics::FrontKind::kSeatBack;
  config.config.row_pitch = 35 * kInch;
  const bool progress = ShowProgress(a);
  StagedFolder folder(dir);
  const std::filesystem::path stage = folder.stage();
  std::error_code ec;
  std::filesystem::create_directories(stage / "run", ec);
  std::filesystem::create_directories(stage / "stills", ec);
  if (ec) throw Error(dir.string(), 0, "cannot create the demo folder: " + ec.message());
  out << "crashreel demo: " << config_file.string() << " with a seat row 35 in ahead\n";
  RunSummary summary;
  const dynamics::RunResult run =
      WriteRun(config.config, "FAR 25.562 Test 2, lap belt, seat row 35 in ahead",
               config_file.string(), stage / "run", AssetDir(), progress, &summary);
  PrintWarnings(summary.warnings, err);
  out << (dir / "run").string() << ": poses.csv sled.csv channels.csv summary.json scene.yaml\n";

  const ModulesAhead ahead(/*movie=*/true, /*gl=*/true);
  const HeapPrefault prefault(kDrawingHeap);
  const LoadedScene scene = LoadSceneFiles(stage / "run" / "scene.yaml");
  PrintWarnings(scene.warnings, err);
  const RenderSetup setup = PrepareRender(scene);
  RenderMovie(scene, setup, scene.timeline(), (stage / "movie.mp4").string(),
              (dir / "movie.mp4").string(), out, progress, MovieDrawers());
  FrameRenderer renderer(setup);
  const double t0 = scene.range.start, t1 = scene.range.end;
  // The pose sample where the head is furthest forward in the sled frame.
  const double t_excursion = HeadExcursionTime(run);
  std::vector<std::pair<std::string, double>> stills = {{"start", t0},
                                                        {"max-head-excursion", t_excursion}};
  if (run.head_strike.happened) stills.push_back({"head-strike", run.head_strike.time});
  stills.push_back({"end", t1});
  for (const auto& [name, time] : stills) {
    if (g_interrupted) throw Interrupted(dir.string());
    const double t = std::clamp(time, t0, t1);
    Image image;
    const auto frame = static_cast<std::int64_t>(
        std::llround((t - t0) * scene.timeline().frames_per_second_of_sim));
    renderer.Draw(t, frame, &image);
    const std::string file = name + "-t" + FormatTime(t) + "s.png";
    WritePng(stage / "stills" / file, image);
    out << (dir / "stills" / file).string() << "  t = " << FormatTime(t) << " s\n";
  }
  if (g_interrupted) throw Interrupted(dir.string());
  folder.Commit();
  out << "summary (" << (dir / "run" / "summary.json").string() << "):\n" << summary.json;
  return 0;
}

}  // namespace

int Run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    const bool help = std::find(args.begin(), args.end(), "--help") != args.end() ||
                      std::find(args.begin(), args.end(), "-h") != args.end();
    if (args.empty() || help || args[0] == "help") {
      (args.empty() ? err : out) << kUsage;
      return args.empty() ? 1 : 0;
    }
    if (args[0] == "--version") {
      out << "crashreel " << CRASHREEL_VERSION << "\n";
      return 0;
    }
    const std::string& command = args[0];
    std::vector<Flag> flags = kOverrideFlags;
    flags.push_back({"--motion", true});  // with an OpenSim model in place of the scene
    if (command == "still" || command == "render")
      flags.push_back({"--units", true});  // with a keyword deck in place of the scene
    if (command == "still") {
      flags.insert(flags.end(),
                   {{"--output", true}, {"--time", true, true}, {"--frame", true, true}});
      return Still(Parse(command, args, flags), out, err);
    }
    if (command == "render") {
      flags.insert(flags.end(), {{"--output", true}, {"--from", true}, {"--to", true}});
      return Render(Parse(command, args, flags), out, err);
    }
    // Marker files (C3D, TRC) are summarised by their own command; scenes below.
    // LS-DYNA output (binout, nodout, rbdout) likewise.
    if (command == "info" && args.size() > 1 && IsLsDynaFile(args[1]))
      return LsDynaInfoCommand(Parse(command, args, {{"--units", true}}), out, err);
    if (command == "info" && args.size() > 1 && IsMarkerFile(args[1]))
      return MarkerInfoCommand(Parse(command, args, {}), out, err);
    if (command == "info") {
      // A scene, or an ISO-MME test (.mme, its folder, a .zip).
      const auto iso = IsoMmeInfoFlags();
      flags.insert(flags.end(), iso.begin(), iso.end());
      flags.push_back({"--model", true});  // info M.mot --model X.osim
      const Arguments parsed = Parse(command, args, flags);
      if (!parsed.positional.empty() && LooksLikeIsoMme(parsed.positional[0]))
        return IsoMmeInfo(parsed, out);
      return Info(parsed, out, err);
    }
    if (command == "demo")
      return Demo(Parse(command, args, {{"--output", true}, {"--quiet", false}}), out, err);
    if (command == "simulate")
      return SimulateCommand(Parse(command, args, SimulateFlags()), out, err, AssetDir());
    if (command == "study")
      return StudyCommand(Parse(command, args, StudyFlags()), out, err, AssetDir());
    if (command == "import")
      return ImportCommand(Parse(command, args, ImportFlags()), out, err, AssetDir());
    if (command == "plot") return PlotCommand(Parse(command, args, PlotFlags()), out, err);
    if (command == "hic") return HicCommand(Parse(command, args, HicFlags()), out, err);
    if (command == "criteria")
      return CriteriaCommand(Parse(command, args, CriteriaFlags()), out, err);
    if (command == "padding") return PaddingCommand(Parse(command, args, PaddingFlags()), out);
    std::vector<std::string_view> commands = {"demo",   "render",   "still",   "info",
                                              "hic",    "criteria", "padding", "simulate",
                                              "import", "plot",     "study"};
    std::string message = "unknown command '" + command + "'";
    if (const auto near = NearestWord(command, commands))
      message += " (did you mean '" + *near + "'?)";
    throw UsageError(message + "; see crashreel --help");
  } catch (const Interrupted& e) {
    err << "crashreel: " << e.what() << "\n";
    return 128 + g_interrupted.load();
  } catch (const Error& e) {
    err << "crashreel: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    err << "crashreel: internal error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace crashreel::cli
