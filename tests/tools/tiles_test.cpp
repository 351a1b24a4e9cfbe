// tiles: a frame of several views, each the still its tile's size and camera would be.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "io/png.hpp"
#include "io/pose_csv.hpp"
#include "tests/test_support.hpp"
#include "tests/tools/cli_runner.hpp"

namespace crashreel {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path WriteRun(const fs::path& dir) {
  PoseTrack track;
  track.order = {"head"};
  for (int k = 0; k <= 10; ++k) {
    track.segments["head"].times.push_back(0.01 * k);
    track.segments["head"].poses.push_back(
        Pose::FromBryant({0.02 * k, 0, -1}, {0.1 * k, 0.2 * k, 0}));
  }
  test::WriteFile(dir, "poses.csv", FormatPoseCsv(track));
  // An irregular tetrahedron, so that each view shows something different.
  test::WriteFile(dir, "head.obj",
                  "v -0.1 -0.05 -0.05\nv 0.1 -0.07 -0.02\nv 0 0.08 -0.05\nv 0.02 0 0.1\n"
                  "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n");
  test::WriteFile(dir, "occupant.yaml", "units: m\nsegments:\n  head: { geometry: head.obj }\n");
  return dir;
}

constexpr const char* kScene =
    "poses: poses.csv\noccupant: occupant.yaml\nunits: m\nview: { grid: false }\n"
    "camera: { projection: ortho }\noverlay: { time: false }\n";

TEST(Tiles, EachTileIsTheStillOfItsSizeAndCamera) {
  const fs::path dir = WriteRun(test::ScratchDir("tiles"));
  const fs::path scene = test::WriteFile(
      dir, "tiles.yaml",
      std::string(kScene) +
          "tiles: { layout: 2x1, views: [{ preset: side, label: '' }, { preset: top, label: '' }] "
          "}\n");
  const fs::path plain = test::WriteFile(dir, "plain.yaml", kScene);
  ASSERT_EQ(test::Cli({"still", scene.string(), "--time", "0.05", "--size", "640x240", "-o",
                       (dir / "tiles.png").string()})
                .code,
            0);
  ASSERT_EQ(test::Cli({"still", plain.string(), "--time", "0.05", "--size", "320x240", "--camera",
                       "side", "-o", (dir / "side.png").string()})
                .code,
            0);
  ASSERT_EQ(test::Cli({"still", plain.string(), "--time", "0.05", "--size", "320x240", "--camera",
                       "top", "-o", (dir / "top.png").string()})
                .code,
            0);
  const Image tiles = ReadPng(dir / "tiles.png"), side = ReadPng(dir / "side.png"),
              top = ReadPng(dir / "top.png");
  ASSERT_EQ(tiles.width, 640);
  int differ_side = 0, differ_top = 0, drawn = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      differ_side += std::memcmp(tiles.Pixel(x, y), side.Pixel(x, y), 3) != 0;
      // The right tile's first column is the hairline between the tiles.
      if (x > 0) differ_top += std::memcmp(tiles.Pixel(320 + x, y), top.Pixel(x, y), 3) != 0;
      drawn += side.Pixel(x, y)[0] != 255 || side.Pixel(x, y)[1] != 255;
    }
  EXPECT_EQ(differ_side, 0);
  EXPECT_EQ(differ_top, 0);
  EXPECT_GT(drawn, 200) << "the views show the head";
  // The hairline: a light grey column between the tiles.
  EXPECT_LT(tiles.Pixel(320, 10)[0], 250);
}

TEST(Tiles, BadTilesAreRefusedAtTheirLine) {
  const fs::path dir = WriteRun(test::ScratchDir("tiles_bad"));
  const fs::path scene = test::WriteFile(
      dir, "s.yaml", std::string(kScene) + "tiles: { layout: 2x2, views: [side] }\n");
  const test::Result r =
      test::Cli({"still", scene.string(), "--time", "0", "-o", (dir / "s.png").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("s.yaml:7: tiles: a 2x2 layout needs 4 views, got 1"));
  EXPECT_FALSE(fs::exists(dir / "s.png"));
}

}  // namespace
}  // namespace crashreel
