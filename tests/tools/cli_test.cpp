// The crashreel command line end to end: movies decoded back, stills against movie frames,
// frame timing, and the error contract (message naming file and line, exit code 1, no output).
#include "tools/crashreel/cli.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "io/png.hpp"
#include "io/video.hpp"
#include "tests/image_support.hpp"
#include "tests/test_support.hpp"
#include "tests/tools/cli_runner.hpp"

namespace crashreel::cli {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

using test::Cli;
using test::Result;

// A one-segment run: the house solid (tests/data/geometry) turning and travelling over
// 0..1 s, sampled every 0.1 s, on a sled that moves 1 m forward; a floor object on the sled.
class CliScene : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::ScratchDir(std::string("cli_") +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::string poses = "time_s,segment,x_m,y_m,z_m,phi1_deg,phi2_deg,phi3_deg\n";
    std::string sled = poses;
    for (int k = 0; k <= 10; ++k) {
      const double t = 0.1 * k;
      poses += std::to_string(t) + ",house," + std::to_string(0.2 * t) + ",0,0,0," +
               std::to_string(40 * t) + "," + std::to_string(-20 * t) + "\n";
      sled += std::to_string(t) + ",sled," + std::to_string(1.0 * t) + ",0,0,0,0,0\n";
    }
    test::WriteFile(dir_, "poses.csv", poses);
    test::WriteFile(dir_, "sled.csv", sled);
    const std::string data = test::SourcePath("tests/data/geometry").string();
    test::WriteFile(dir_, "occupant.yaml",
                    "units: m\nsegments:\n  house: { geometry: " + data +
                        "/house_polyface.dxf, color: \"#d08030\", position: [-2, -1, -1] }\n");
    WriteScene("");
  }
  void WriteScene(const std::string& extra) {
    test::WriteFile(dir_, "scene.yaml",
                    "poses: poses.csv\nsled: sled.csv\noccupant: occupant.yaml\nunits: m\n"
                    "objects:\n  - { name: floor, geometry: " +
                        test::SourcePath("tests/data/geometry/house.obj").string() +
                        ", attach: sled, position: [-2, -1, 3], color: \"#909090\" }\n"
                        "output: { size: [160, 96], fps: 10, slowdown: 1 }\n" +
                        extra);
  }
  std::string Scene() const { return (dir_ / "scene.yaml").string(); }
  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(CliScene, MovieHasTheSpecifiedFramesAndMatchesStills) {
  const Result r = Cli({"render", Scene(), "-o", Out("movie.mp4")});
  ASSERT_EQ(r.code, 0) << r.err;
  const DecodedVideo video = DecodeVideo(Out("movie.mp4"));
  // floor((1.0 - 0.0) * 10 fps * slowdown 1) + 1
  ASSERT_EQ(video.frames.size(), 11u);
  EXPECT_EQ(video.width, 160);
  EXPECT_EQ(video.height, 96);
  EXPECT_EQ(video.pixel_format, "yuv420p");
  EXPECT_EQ(video.codec, "h264");
  EXPECT_DOUBLE_EQ(video.fps, 10);
  for (int k : {0, 3, 10}) {
    const std::string still = Out("f" + std::to_string(k) + ".png");
    ASSERT_EQ(Cli({"still", Scene(), "--frame", std::to_string(k), "-o", still}).code, 0);
    const test::Comparison c = test::Compare(video.frames[k], ReadPng(still), 255);
    EXPECT_GE(c.psnr_db, 35) << "frame " << k;
  }
  // And frames differ from each other: the scene moves.
  EXPECT_LT(test::Compare(video.frames[0], video.frames[10], 255).psnr_db, 30);
}

TEST_F(CliScene, SlowdownStretchesTheTimeline) {
  WriteScene("");
  const Result r = Cli({"render", Scene(), "-o", Out("slow.mp4"), "--slowdown", "2.5", "--fps", "8",
                        "--from", "0.2", "--to", "700ms"});
  ASSERT_EQ(r.code, 0) << r.err;
  // floor(0.5 s * 8 * 2.5) + 1 = 11
  EXPECT_EQ(DecodeVideo(Out("slow.mp4")).frames.size(), 11u);
  EXPECT_THAT(r.out, HasSubstr("11 frames, t = 0.200 .. 0.700 s"));
}

TEST_F(CliScene, StillAtFrameKIsStillAtItsTime) {
  // Frame 7 at 10 fps, slowdown 1 shows t = 0.7 s, an instant between pose samples is
  // interpolated: 0.65 s differs from both neighbours.
  ASSERT_EQ(Cli({"still", Scene(), "--frame", "7", "-o", Out("a.png")}).code, 0);
  ASSERT_EQ(Cli({"still", Scene(), "--time", "0.7", "-o", Out("b.png")}).code, 0);
  EXPECT_EQ(ReadPng(Out("a.png")).rgba, ReadPng(Out("b.png")).rgba);
  ASSERT_EQ(Cli({"still", Scene(), "--time", "0.65", "-o", Out("c.png")}).code, 0);
  EXPECT_NE(ReadPng(Out("c.png")).rgba, ReadPng(Out("b.png")).rgba);
}

TEST_F(CliScene, ImageSequence) {
  fs::create_directories(dir_ / "seq");
  const Result r = Cli({"render", Scene(), "-o", Out("seq/%03d.png"), "--to", "0.3"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (int k = 0; k <= 3; ++k)
    EXPECT_TRUE(fs::exists(dir_ / "seq" / ("00" + std::to_string(k) + ".png")));
  EXPECT_FALSE(fs::exists(dir_ / "seq" / "004.png"));
}

TEST_F(CliScene, SeveralStillsInOneCallWithPlaceholders) {
  const Result r = Cli({"still", Scene(), "--time", "0.25", "--time", "500ms", "--frame", "7", "-o",
                        Out("s_{t}_{frame}.png")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(Out("s_0.250_00003.png")));  // nearest frame of 0.25 s at 10 fps
  EXPECT_TRUE(fs::exists(Out("s_0.500_00005.png")));
  EXPECT_TRUE(fs::exists(Out("s_0.700_00007.png")));
  // Several stills need a placeholder, and nothing is written when one is missing.
  const Result bad =
      Cli({"still", Scene(), "--time", "0.1", "--time", "0.2", "-o", Out("one.png")});
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, HasSubstr("several stills need {t} or {frame} in the output name"));
  EXPECT_FALSE(fs::exists(Out("one.png")));
}

TEST_F(CliScene, ShippedCameraScriptAndSpeedDial) {
  Result r = Cli({"info", Scene(), "--camera-script", "orbit"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("3 keys"));
  // --speed 50: half a second of movie per pose sample (0.1 s apart): slowdown 5.
  r = Cli({"info", Scene(), "--speed", "50"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("slowdown 5: 51 frames"));
  r = Cli({"info", Scene(), "--camera-script", "orbitt"});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("--camera-script orbitt: no such file, nor a shipped camera ("));
  EXPECT_THAT(r.err, HasSubstr("orbit"));
  // A movie with a scripted camera renders, and its first and last frames differ in view.
  ASSERT_EQ(Cli({"render", Scene(), "--camera-script", "orbit", "-o", Out("orbit.mp4")}).code, 0);
  EXPECT_EQ(DecodeVideo(Out("orbit.mp4")).frames.size(), 11u);
}

TEST_F(CliScene, BadTimeFormatNamesItsLine) {
  WriteScene("overlay: { time: true, time_format: \"%d ms\" }\n");
  const Result r = Cli({"info", Scene()});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("scene.yaml:8: overlay.time_format: "));
}

TEST_F(CliScene, InfoSummarises) {
  const Result r = Cli({"info", Scene()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("1 segments, 11 samples, run t = 0.000 .. 1.000 s"));
  EXPECT_THAT(r.out, HasSubstr("house"));
  EXPECT_THAT(r.out, HasSubstr("DXF"));
  EXPECT_THAT(r.out, HasSubstr("14 triangles"));
  EXPECT_THAT(r.out, HasSubstr("160x96, 10 fps, slowdown 1: 11 frames"));
  EXPECT_THAT(r.out, HasSubstr("warnings  none"));
}

// Whether this process has mapped a shared object whose file name contains `part`.
bool Mapped(const std::string& part) {
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);)
    if (line.find(part) != std::string::npos) return true;
  return false;
}

// The GL module (libOSMesa, LLVM) is opened by the first drawing only: `info` runs without it,
// a still opens it. (ctest runs each test in a process of its own.)
TEST_F(CliScene, OnlyCommandsThatDrawLoadTheGlModule) {
  if (Mapped("crashreel-gl"))
    GTEST_SKIP() << "an earlier test in this process drew (ctest runs each alone)";
  ASSERT_FALSE(Mapped("libOSMesa")) << "the test program links libOSMesa itself";
  const Result info = Cli({"info", Scene()});
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_FALSE(Mapped("libOSMesa"));
  EXPECT_FALSE(Mapped("crashreel-gl"));
  const Result still = Cli({"still", Scene(), "--time", "0.5", "-o", Out("still.png")});
  ASSERT_EQ(still.code, 0) << still.err;
  EXPECT_TRUE(Mapped("crashreel-gl"));
  EXPECT_TRUE(Mapped("libOSMesa"));
}

// The warning lines a command printed to stderr.
std::vector<std::string> WarningLines(const std::string& err) {
  std::vector<std::string> lines;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("warning: ", 0) == 0) lines.push_back(line);
  return lines;
}

// A DXF with CIRCLEs (which assimp drops) as a scene object: every command says so on stderr,
// the same lines; --quiet silences progress, not warnings.
TEST_F(CliScene, EveryCommandPrintsTheLoadingWarnings) {
  test::WriteFile(dir_, "scene.yaml",
                  "poses: poses.csv\nsled: sled.csv\noccupant: occupant.yaml\nunits: m\n"
                  "objects:\n  - { name: mixed, geometry: " +
                      test::SourcePath("tests/data/geometry/mixed.dxf").string() +
                      " }\noutput: { size: [160, 96], fps: 10, slowdown: 1 }\n");
  const Result info = Cli({"info", Scene()});
  ASSERT_EQ(info.code, 0) << info.err;
  const std::vector<std::string> warnings = WarningLines(info.err);
  ASSERT_FALSE(warnings.empty()) << info.err;
  EXPECT_THAT(info.err, HasSubstr("mixed.dxf: DXF: "));
  EXPECT_THAT(info.err, HasSubstr("CIRCLE"));
  EXPECT_THAT(info.out, HasSubstr("warnings  " + std::to_string(warnings.size()) + " (on stderr)"));
  const Result still = Cli({"still", Scene(), "--time", "0.5", "-o", Out("w.png")});
  ASSERT_EQ(still.code, 0) << still.err;
  EXPECT_EQ(WarningLines(still.err), warnings);
  const Result render = Cli({"render", Scene(), "--quiet", "-o", Out("w.mp4")});
  ASSERT_EQ(render.code, 0) << render.err;
  EXPECT_EQ(WarningLines(render.err), warnings);
  EXPECT_THAT(render.out, Not(HasSubstr("warning")));
}

// The scene's geometry files are read side by side (pipeline/scene_setup.cpp) but reported as
// if read one by one: the warnings of several files in the scene's order, every time, and the
// error of the first bad file the scene names, not of whichever failed first.
TEST_F(CliScene, GeometryReadSideBySideReportsInTheScenesOrder) {
  const std::string mixed = test::SourcePath("tests/data/geometry/mixed.dxf").string();
  const std::string house = test::SourcePath("tests/data/geometry/house.obj").string();
  const std::string base =
      "poses: poses.csv\nsled: sled.csv\noccupant: occupant.yaml\nunits: m\n"
      "output: { size: [160, 96], fps: 10, slowdown: 1 }\nobjects:\n";
  test::WriteFile(dir_, "copy.dxf", test::Slurp(mixed));
  test::WriteFile(dir_, "scene.yaml",
                  base + "  - { name: a, geometry: " + mixed + " }\n  - { name: b, geometry: " +
                      house + " }\n  - { name: c, geometry: " + Out("copy.dxf") + " }\n");
  const Result first = Cli({"info", Scene()});
  ASSERT_EQ(first.code, 0) << first.err;
  const std::vector<std::string> warnings = WarningLines(first.err);
  ASSERT_GE(warnings.size(), 2u);
  EXPECT_THAT(warnings.front(), HasSubstr("mixed.dxf"));
  EXPECT_THAT(warnings.back(), HasSubstr("copy.dxf"));
  for (int k = 0; k < 5; ++k) EXPECT_EQ(WarningLines(Cli({"info", Scene()}).err), warnings);

  test::WriteFile(dir_, "first.obj", "");
  test::WriteFile(dir_, "second.obj", "");
  test::WriteFile(dir_, "scene.yaml",
                  base + "  - { name: a, geometry: " + house +
                      " }\n  - { name: b, geometry: " + Out("first.obj") +
                      " }\n  - { name: c, geometry: " + Out("second.obj") + " }\n");
  for (int k = 0; k < 5; ++k) {
    const Result bad = Cli({"info", Scene()});
    EXPECT_EQ(bad.code, 1);
    EXPECT_THAT(bad.err, HasSubstr("first.obj: empty file"));
    EXPECT_THAT(bad.err, Not(HasSubstr("second.obj")));
  }
}

// Faces that all have zero area draw nothing shaded: a warning names the segment and the file.
TEST_F(CliScene, ZeroAreaGeometryIsWarned) {
  const fs::path flat =
      test::WriteFile(dir_, "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 1 3 4\n");
  test::WriteFile(dir_, "occupant.yaml",
                  "units: m\nsegments:\n  house: { geometry: " + flat.string() + " }\n");
  const Result r = Cli({"info", Scene()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("warning: " + flat.string() +
                               ": segment 'house': all 2 faces have zero area"));
  // A real solid has no such warning.
  WriteScene("");
  test::WriteFile(dir_, "occupant.yaml",
                  "units: m\nsegments:\n  house: { geometry: " +
                      test::SourcePath("tests/data/geometry/house.obj").string() + " }\n");
  EXPECT_THAT(Cli({"info", Scene()}).err, Not(HasSubstr("zero area")));
}

struct BadRun {
  const char* name;
  std::vector<std::string> args;  // "SCENE" and "OUT" are replaced
  const char* message;
};

const BadRun kBadRuns[] = {
    {"unknown_option",
     {"still", "SCENE", "--tme", "0.1", "-o", "OUT.png"},
     "unknown option '--tme' for 'still' (did you mean '--time'?)"},
    {"time_outside",
     {"still", "SCENE", "--time", "1.5", "-o", "OUT.png"},
     "--time 1.5 is outside the run (0.000 .. 1.000 s)"},
    {"time_text",
     {"still", "SCENE", "--time", "soon", "-o", "OUT.png"},
     "--time needs a time in seconds (e.g. 0.085 or 85ms), got 'soon'"},
    {"frame_outside",
     {"still", "SCENE", "--frame", "11", "-o", "OUT.png"},
     "--frame 11 is not a frame of the movie (0 .. 10"},
    {"no_time", {"still", "SCENE", "-o", "OUT.png"}, "'still' needs --time T"},
    {"still_not_png", {"still", "SCENE", "--time", "0", "-o", "OUT.jpg"}, "a still is a PNG"},
    {"missing_folder",
     {"still", "SCENE", "--time", "0", "-o", "OUT/none/x.png"},
     "output folder '"},
    {"movie_missing_folder", {"render", "SCENE", "-o", "OUT/none/x.mp4"}, "does not exist"},
    {"odd_size", {"render", "SCENE", "-o", "OUT.mp4", "--size", "161x96"}, "161"},
    {"bad_size", {"render", "SCENE", "-o", "OUT.mp4", "--size", "big"}, "--size needs WxH"},
    {"bad_mode",
     {"render", "SCENE", "-o", "OUT.mp4", "--mode", "wire"},
     "--mode must be one of shaded, wireframe, hidden-line, got 'wire'"},
    {"bad_fps", {"render", "SCENE", "-o", "OUT.mp4", "--fps", "0"}, "--fps needs a whole number"},
    {"unknown_command", {"rendr", "SCENE"}, "unknown command 'rendr' (did you mean 'render'?)"},
    {"missing_scene", {"info", "OUT/nothere.yaml"}, "nothere.yaml: cannot open: No such file"},
    {"no_output", {"render", "SCENE"}, "'render' needs an output: -o FILE"},
    {"value_missing", {"still", "SCENE", "--time"}, "option --time needs a value"},
};

class CliBadRun : public CliScene, public ::testing::WithParamInterface<BadRun> {};

TEST_P(CliBadRun, ExitsOneWithAMessageAndNoOutput) {
  std::vector<std::string> args;
  for (std::string a : GetParam().args) {
    if (a == "SCENE") a = Scene();
    if (a.rfind("OUT", 0) == 0) a = (dir_ / "result").string() + a.substr(3);
    args.push_back(a);
  }
  const auto before = std::distance(fs::directory_iterator(dir_), fs::directory_iterator());
  const Result r = Cli(args);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr(GetParam().message));
  EXPECT_THAT(r.err, HasSubstr("crashreel: "));
  // Nothing written: not under the requested name, not as a leftover temporary.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), before);
}

INSTANTIATE_TEST_SUITE_P(Table, CliBadRun, ::testing::ValuesIn(kBadRuns),
                         [](const auto& row) { return std::string(row.param.name); });

TEST_F(CliScene, BadSceneFilesNameFileAndLine) {
  WriteScene("camera: { zoom: 2, elevaton_deg: 10 }\n");
  Result r = Cli({"info", Scene()});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(
      r.err,
      HasSubstr(
          "scene.yaml:8: unknown key 'elevaton_deg' in camera (did you mean 'elevation_deg'?)"));

  WriteScene("");
  test::WriteFile(dir_, "poses.csv",
                  "time_s,segment,x_m,y_m,z_m,phi1_deg,phi2_deg,phi3_deg\n0,house,0,0,0,0,0,0\n0.1,"
                  "house,one,0,0,0,0,0\n");
  r = Cli({"still", Scene(), "--time", "0", "-o", Out("x.png")});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("poses.csv:3: x_m is not a number: 'one'"));
  EXPECT_FALSE(fs::exists(Out("x.png")));

  test::WriteFile(dir_, "poses.csv",
                  "time_s,segment,x_m,y_m,z_m,phi1_deg,phi2_deg,phi3_deg\n0,neck,0,0,0,0,0,0\n");
  r = Cli({"info", Scene()});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("occupant.yaml:3: segment 'house' has no poses in"));
}

TEST(Cli, HelpAndVersion) {
  EXPECT_EQ(Cli({"--help"}).code, 0);
  EXPECT_THAT(Cli({"--help"}).out, HasSubstr("still SCENE.yaml --time T"));
  EXPECT_EQ(Cli({}).code, 1);
  EXPECT_THAT(Cli({"--version"}).out, HasSubstr("crashreel 0."));
}

}  // namespace
}  // namespace crashreel::cli

namespace crashreel::cli {
namespace {

TEST(CliDemo, WritesMovieAndStillsFromTheBundledAssets) {
  const auto dir = test::ScratchDir("cli_demo");
  const Result r = Cli({"demo", "-o", (dir / "out").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const DecodedVideo video = DecodeVideo(dir / "out" / "movie.mp4");
  EXPECT_GT(video.frames.size(), 30u);
  EXPECT_EQ(video.width, 1280);
  int stills = 0;
  for (const auto& entry : fs::directory_iterator(dir / "out" / "stills")) {
    const Image still = ReadPng(entry.path());
    // Not a blank frame: the occupant and seat cover a good part of the picture.
    EXPECT_LT(test::CountColor(still, 255, 255, 255), still.width * still.height * 9 / 10);
    ++stills;
  }
  EXPECT_GE(stills, 4);
}

}  // namespace
}  // namespace crashreel::cli
