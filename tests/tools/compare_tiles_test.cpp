// compare: { style: tiles }: the second run in a tile of its own beside this one, the same
// camera and framing in both, each tile labelled, one time stamp.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "io/pose_csv.hpp"
#include "pipeline/render_setup.hpp"
#include "pipeline/scene_setup.hpp"
#include "tests/test_support.hpp"

namespace crashreel {
namespace {

namespace fs = std::filesystem;

void WritePoses(const fs::path& file, double x) {
  PoseTrack track;
  track.order = {"head"};
  for (int k = 0; k <= 10; ++k) {
    track.segments["head"].times.push_back(0.01 * k);
    track.segments["head"].poses.push_back(Pose::FromBryant({x + 0.01 * k, 0, -1}, {}));
  }
  fs::create_directories(file.parent_path());
  test::WriteFile(file.parent_path(), file.filename().string(), FormatPoseCsv(track));
}

// Pixels clearly blue (the compared run's colour) and clearly red (this run's) in a column range.
std::pair<int, int> BlueAndRed(const Image& image, int x0, int x1) {
  int blue = 0, red = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = image.Pixel(x, y);
      if (p[2] > p[0] + 60) ++blue;
      if (p[0] > p[2] + 60) ++red;
    }
  return {blue, red};
}

TEST(CompareTiles, EachRunInItsOwnTileWithTheSameFraming) {
  const fs::path dir = test::ScratchDir("compare_tiles");
  WritePoses(dir / "baseline" / "poses.csv", 0);
  WritePoses(dir / "padded" / "poses.csv", 0.2);
  test::WriteFile(dir, "head.obj",
                  "v -0.05 -0.05 -0.05\nv 0.05 -0.05 -0.05\nv 0 0.05 -0.05\nv 0 0 0.05\n"
                  "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n");
  test::WriteFile(dir, "occupant.yaml",
                  "units: m\nsegments:\n  head: { geometry: head.obj, color: \"#e03020\" }\n");
  const fs::path scene =
      test::WriteFile(dir, "s.yaml",
                      "poses: baseline/poses.csv\noccupant: occupant.yaml\nunits: m\n"
                      "compare: { run: padded/poses.csv, style: tiles, color: \"#3070e0\" }\n"
                      "camera: { preset: side, projection: ortho }\noverlay: { time: true }\n"
                      "output: { size: [320, 120] }\n");
  const pipeline::RenderSetup setup = pipeline::PrepareRender(pipeline::LoadSceneFiles(scene));
  EXPECT_TRUE(setup.legend.empty()) << "the tiles' labels say which is which";
  ASSERT_EQ(setup.tiles.size(), 2u);
  EXPECT_EQ(setup.tiles[0].label, "baseline");
  EXPECT_EQ(setup.tiles[1].label, "padded");
  EXPECT_EQ(setup.tiles[0].area.width, 160);
  EXPECT_EQ(setup.tiles[1].area.x, 160);
  // Identical framing: the same camera in both tiles at every instant.
  for (double t : {0.0, 0.05, 0.1}) {
    const render::DrawList a = setup.AtTile(0, t), b = setup.AtTile(1, t);
    EXPECT_EQ(a.camera.eye, b.camera.eye) << t;
    EXPECT_EQ(a.camera.target, b.camera.target) << t;
    EXPECT_EQ(a.camera.ortho_height, b.camera.ortho_height) << t;
    // One head each (besides the grid's lines): this run's, the compared run's (opaque,
    // 0.2 m ahead).
    std::vector<render::DrawItem> heads_a, heads_b;
    for (const render::DrawItem& item : a.items)
      if (!item.decoration) heads_a.push_back(item);
    for (const render::DrawItem& item : b.items)
      if (!item.decoration) heads_b.push_back(item);
    ASSERT_EQ(heads_a.size(), 1u);
    ASSERT_EQ(heads_b.size(), 1u);
    EXPECT_FLOAT_EQ(heads_b[0].alpha, 1.0f);
    EXPECT_NEAR((heads_b[0].model.col(3) - heads_a[0].model.col(3)).norm(), 0.2, 1e-5);
  }
  pipeline::FrameRenderer renderer(setup);
  Image image;
  renderer.Draw(0.05, 0, &image);
  const auto [left_blue, left_red] = BlueAndRed(image, 0, 160);
  const auto [right_blue, right_red] = BlueAndRed(image, 160, 320);
  EXPECT_GT(left_red, 20);
  EXPECT_EQ(left_blue, 0);
  EXPECT_GT(right_blue, 20);
  EXPECT_EQ(right_red, 0);
}

}  // namespace
}  // namespace crashreel
