// compare: a second run drawn as a translucent ghost in the same view, the overlay naming both.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "io/pose_csv.hpp"
#include "pipeline/render_setup.hpp"
#include "pipeline/scene_setup.hpp"
#include "tests/test_support.hpp"
#include "tests/tools/cli_runner.hpp"

namespace crashreel {
namespace {

using ::testing::HasSubstr;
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

TEST(Compare, TheSecondRunIsAGhostOfTheSameGeometryNamedInTheOverlay) {
  const fs::path dir = test::ScratchDir("compare_runs");
  WritePoses(dir / "baseline" / "poses.csv", 0);
  WritePoses(dir / "padded" / "poses.csv", 0.2);
  test::WriteFile(dir, "head.obj",
                  "v -0.05 -0.05 -0.05\nv 0.05 -0.05 -0.05\nv 0 0.05 -0.05\nv 0 0 0.05\n"
                  "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n");
  test::WriteFile(dir, "occupant.yaml", "units: m\nsegments:\n  head: { geometry: head.obj }\n");
  const fs::path scene =
      test::WriteFile(dir, "s.yaml",
                      "poses: baseline/poses.csv\noccupant: occupant.yaml\nunits: m\n"
                      "compare: { run: padded/poses.csv, alpha: 0.3, color: \"#3070e0\" }\n");
  const pipeline::LoadedScene loaded = pipeline::LoadSceneFiles(scene);
  ASSERT_EQ(loaded.model.bodies.size(), 2u);
  const render::Body& ghost = loaded.model.bodies[1];
  EXPECT_EQ(ghost.run, 1u);
  EXPECT_FLOAT_EQ(ghost.alpha, 0.3f);
  EXPECT_EQ(ghost.mesh, loaded.model.bodies[0].mesh) << "the scene's geometry";
  EXPECT_NEAR(loaded.model.BodyPose(ghost, 0.05, render::Frame::kSled).p.x(), 0.25, 1e-6);
  const pipeline::RenderSetup setup = pipeline::PrepareRender(loaded);
  EXPECT_EQ(setup.legend, "solid: baseline   ghost: padded");

  const test::Result still =
      test::Cli({"still", scene.string(), "--time", "0.05", "-o", (dir / "s.png").string()});
  EXPECT_EQ(still.code, 0) << still.err;
  EXPECT_TRUE(fs::exists(dir / "s.png"));

  // A compared run without any of the scene's segments is refused at the compare line.
  PoseTrack other;
  other.order = {"pelvis"};
  other.segments["pelvis"].times = {0, 0.1};
  other.segments["pelvis"].poses = {Pose{}, Pose{}};
  test::WriteFile(dir, "other.csv", FormatPoseCsv(other));
  const fs::path bad = test::WriteFile(dir, "bad.yaml",
                                       "poses: baseline/poses.csv\noccupant: occupant.yaml\nunits: "
                                       "m\ncompare: { run: other.csv }\n");
  const test::Result refused =
      test::Cli({"still", bad.string(), "--time", "0", "-o", (dir / "b.png").string()});
  EXPECT_EQ(refused.code, 1);
  EXPECT_THAT(refused.err, HasSubstr("bad.yaml:4: compare: "));
  EXPECT_THAT(refused.err, HasSubstr("has poses of none of the scene's segments"));
  EXPECT_FALSE(fs::exists(dir / "b.png"));
}

}  // namespace
}  // namespace crashreel
