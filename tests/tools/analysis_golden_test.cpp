// Golden images of the analysis layers, each on its own over a simulated run, as a user draws
// them: `crashreel still` of the scene `simulate` wrote with one layer kept (belt, head trace,
// panel with its cursor) or one key added (a ghost, 2x2 tiles, a follow camera). The force
// arrows' golden image is tests/tools/forces_test.cpp's. Each test also checks that its layer
// is in the picture (its colour counted), so a baseline of a blank view cannot pass.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "io/png.hpp"
#include "io/run_file.hpp"
#include "pipeline/render_setup.hpp"
#include "tests/image_support.hpp"
#include "tests/test_support.hpp"
#include "tests/tools/cli_runner.hpp"
#include "tools/crashreel/movie.hpp"

namespace crashreel {
namespace {

using test::Cli;
namespace fs = std::filesystem;

// A shipped run simulated once for the tests here.
fs::path SimulatedRun(const std::string& config, const std::string& name) {
  const fs::path dir = test::ScratchDir("analysis_golden_" + name) / name;
  const test::Result r = Cli({"simulate", test::SourcePath("assets/runs/" + config).string(), "-o",
                              dir.string(), "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  return dir;
}

const fs::path& Test2() {
  static const fs::path run = SimulatedRun("far25-562-test2.yaml", "test2");
  return run;
}

const fs::path& Bulkhead() {
  static const fs::path run = SimulatedRun("bulkhead-head-strike.yaml", "bulkhead");
  return run;
}

// The run's scene.yaml without the top-level keys `drop` (each key with its block), plus
// `extra`, written beside it (its file names are relative to the run folder).
fs::path SceneOf(const fs::path& run, const std::vector<std::string>& drop,
                 const std::string& extra, const std::string& name) {
  std::istringstream in(test::Slurp(run / "scene.yaml"));
  std::string out, line;
  bool skipping = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ' && line[0] != '-' && line[0] != '#') {
      skipping = false;
      for (const std::string& key : drop)
        if (line.rfind(key + ":", 0) == 0) skipping = true;
    }
    if (!skipping) out += line + "\n";
  }
  return test::WriteFile(run, name + ".yaml", out + extra);
}

// Everything but the geometry, the camera and the overlay.
const std::vector<std::string> kLayers = {"traces", "belts",  "forces", "force_scale",
                                          "panel",  "camera", "overlay"};

Image Still(const fs::path& scene, const char* time, const char* size) {
  const fs::path png = fs::path(scene).replace_extension(".png");
  const test::Result r =
      Cli({"still", scene.string(), "--time", time, "--size", size, "-o", png.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  return ReadPng(png);
}

// Pixels for which `hue` holds.
template <class Hue>
int CountPixels(const Image& image, Hue hue) {
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += hue(image.Pixel(x, y));
  return n;
}

// A red hue (red well above green, green and blue alike): the tensioned belt, the trace and its
// anti-aliased edge; not the dummy's gold, the grey seat or the white ground.
int CountRed(const Image& image) {
  return CountPixels(
      image, [](const std::uint8_t* p) { return p[0] - p[1] > 60 && std::abs(p[1] - p[2]) < 40; });
}

// A blue hue: the ghost's blue blended over whatever lies behind it.
int CountBlue(const Image& image) {
  return CountPixels(image,
                     [](const std::uint8_t* p) { return p[2] - p[0] > 50 && p[2] - p[1] > 20; });
}

// The same view with no analysis layer: what a layer's colour count is checked against.
Image BareView(const std::string& camera, const char* time, const std::string& name) {
  return Still(SceneOf(Test2(), kLayers, camera + "overlay: { time: false }\n", name), time,
               "400x300");
}

constexpr test::Tolerance kTolerance{8, 0.01};

TEST(AnalysisGolden, BeltInTheIsoView) {
  // The lap belt alone, coloured by the run's tension, at 0.1 s (about 2,700 of its 4,400 lb).
  const fs::path scene = SceneOf(
      Test2(), {"traces", "forces", "force_scale", "panel", "camera", "overlay"},
      "camera: { preset: iso, projection: ortho, zoom: 1.6 }\noverlay: { time: false }\n", "belt");
  const Image image = Still(scene, "0.1", "400x300");
  const Image bare =
      BareView("camera: { preset: iso, projection: ortho, zoom: 1.6 }\n", "0.1", "belt_bare");
  EXPECT_GT(CountRed(image), 200) << "the tensioned belt, red-brown";
  EXPECT_LT(CountRed(bare), 20) << "nothing else in the view is red";
  EXPECT_EQ(test::MatchesBaseline(image, "analysis_belt", kTolerance), "");
}

TEST(AnalysisGolden, HeadTraceInTheSideView) {
  const fs::path scene =
      SceneOf(Test2(), {"belts", "forces", "force_scale", "panel", "camera", "overlay"},
              "camera: { preset: side, projection: ortho }\noverlay: { time: false }\n", "trace");
  const Image image = Still(scene, "0.2", "400x300");
  const Image bare = BareView("camera: { preset: side, projection: ortho }\n", "0.2", "trace_bare");
  EXPECT_GT(CountRed(image), 200) << "the head path's red line";
  EXPECT_LT(CountRed(bare), 20) << "nothing else in the view is red";
  EXPECT_EQ(test::MatchesBaseline(image, "analysis_trace", kTolerance), "");
}

TEST(AnalysisGolden, PanelWithItsCursor) {
  // The scene as simulate wrote it, less the belt and trace: the 3-plot panel at 0.15 s.
  const fs::path scene = SceneOf(Test2(), {"traces", "belts", "forces", "force_scale", "overlay"},
                                 "overlay: { time: false }\n", "panel");
  const Image image = Still(scene, "0.15", "800x450");
  EXPECT_GT(test::CountColor(image, 217, 26, 26), 3 * 80) << "a cursor through each plot";
  EXPECT_EQ(test::MatchesBaseline(image, "analysis_panel", kTolerance), "");
}

TEST(AnalysisGolden, GhostOfTheBulkheadRun) {
  const fs::path& other = Bulkhead();
  const fs::path scene =
      SceneOf(Test2(), kLayers,
              "camera: { preset: side, projection: ortho }\noverlay: { time: false }\n"
              "compare: { run: " +
                  (other / "poses.csv").string() +
                  ", label_main: test2, label: bulkhead, color: \"#1060e0\" }\n",
              "ghost");
  const Image image = Still(scene, "0.12", "400x300");
  EXPECT_GT(CountBlue(image), 1000) << "the translucent blue ghost";
  const Image bare =
      BareView("camera: { preset: side, projection: ortho }\n", "0.12", "ghost_bare");
  EXPECT_LT(CountBlue(bare), 20) << "nothing else in the view is blue";
  EXPECT_EQ(test::MatchesBaseline(image, "analysis_ghost", kTolerance), "");
}

TEST(AnalysisGolden, TilesTwoByTwo) {
  const fs::path scene = SceneOf(
      Test2(), kLayers,
      "camera: { projection: ortho }\noverlay: { time: false }\n"
      "tiles: { layout: 2x2, views: [side, front, top, { preset: iso, mode: hidden-line }] }\n",
      "tiles");
  const Image image = Still(scene, "0.12", "480x360");
  EXPECT_EQ(test::MatchesBaseline(image, "analysis_tiles", kTolerance), "");
}

TEST(AnalysisGolden, FollowCameraOnTheHead) {
  const fs::path scene =
      SceneOf(Test2(), kLayers,
              "camera: { preset: side, projection: ortho, follow: head, zoom: 1.6 }\n"
              "overlay: { time: false }\n",
              "follow");
  const Image image = Still(scene, "0.15", "400x300");
  EXPECT_EQ(test::MatchesBaseline(image, "analysis_follow", kTolerance), "");
}

// The scene simulate writes names poses.csv; the panel's plots still mark the run folder's
// events (events.csv: the head strike), as `crashreel plot` does.
TEST(AnalysisGolden, ThePanelMarksTheRunsHeadStrike) {
  const std::vector<Event> events = ParseEventsCsv(test::Slurp(Bulkhead() / "events.csv"), "");
  ASSERT_EQ(events.size(), 1u);
  ASSERT_EQ(events[0].name, "head_strike");
  const pipeline::RenderSetup setup =
      pipeline::PrepareRender(pipeline::LoadSceneFiles(Bulkhead() / "scene.yaml"));
  ASSERT_EQ(setup.panel.size(), 3u);
  for (const render::Plot& plot : setup.panel) {
    ASSERT_EQ(plot.markers.size(), 1u);
    EXPECT_DOUBLE_EQ(plot.markers[0].t, events[0].time);
    char label[64];
    std::snprintf(label, sizeof label, "head strike %.0f ms", events[0].time * 1000);
    EXPECT_EQ(plot.markers[0].label, label);
  }
}

// A movie's frames are shared among drawers (each its own GL context), handed to the sink in
// order and drawn over frames the sink is done with: whatever the number of drawers, every frame
// is the one a renderer draws afresh at its time (the bulkhead run's scene: belt, trace, forces,
// the panel with its cursor; a PNG sequence, so nothing is lost to the encoder).
TEST(MovieDrawers, EveryFrameIsTheOneDrawnAfreshWhateverTheDrawers) {
  pipeline::LoadedScene scene = pipeline::LoadSceneFiles(Bulkhead() / "scene.yaml");
  scene.spec.output.width = 320;
  scene.spec.output.height = 180;
  const pipeline::RenderSetup setup = pipeline::PrepareRender(scene);
  pipeline::Timeline timeline = scene.timeline();
  timeline.start = 0.1;  // the head strike's approach: the panel's curves and the belt change
  timeline.end = timeline.TimeOf(9);
  ASSERT_EQ(timeline.FrameCount(), 10);
  pipeline::FrameRenderer fresh(setup);
  std::vector<Image> expected(10);
  for (std::int64_t k = 0; k < 10; ++k) fresh.Draw(timeline.TimeOf(k), k, &expected[k]);
  EXPECT_NE(expected[0].rgba, expected[9].rgba);
  for (int drawers : {1, 2, 3}) {
    const fs::path dir = test::ScratchDir("movie_drawers_" + std::to_string(drawers));
    std::ostringstream out;
    cli::RenderMovie(scene, setup, timeline, (dir / "%02d.png").string(), "movie", out, false,
                     drawers);
    EXPECT_THAT(out.str(), ::testing::HasSubstr("10 frames"));
    for (int k = 0; k < 10; ++k) {
      char name[16];
      std::snprintf(name, sizeof name, "%02d.png", k);
      EXPECT_EQ(ReadPng(dir / name).rgba, expected[k].rgba) << drawers << " drawers, frame " << k;
    }
  }
}

}  // namespace
}  // namespace crashreel
