// camera.follow: the camera moves with a segment's point, smoothed by the critically damped
// filter, so the point stays where the camera put it at the start.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "io/pose_csv.hpp"
#include "pipeline/render_setup.hpp"
#include "pipeline/scene_setup.hpp"
#include "render/camera.hpp"
#include "tests/test_support.hpp"
#include "tests/tools/cli_runner.hpp"

namespace crashreel {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// A head moving 0.4 m forward and 0.1 m up over 0.2 s at constant speed (2 m/s), and a
// pelvis standing still; no geometry (the camera is what is tested).
fs::path WriteRun(const fs::path& dir) {
  PoseTrack track;
  track.order = {"head", "lower_torso"};
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.001 * k;
    track.segments["head"].times.push_back(t);
    track.segments["head"].poses.push_back(Pose::FromBryant({2 * t, 0, -1 - 0.5 * t}, {}));
    track.segments["lower_torso"].times.push_back(t);
    track.segments["lower_torso"].poses.push_back(Pose::FromBryant({0, 0, -0.5}, {}));
  }
  test::WriteFile(dir, "poses.csv", FormatPoseCsv(track));
  return dir;
}

// Where a point lands in the camera's frame (x right, y up, z towards the eye).
Eigen::Vector3f InView(const render::Camera& c, const Eigen::Vector3d& p) {
  return (ViewMatrix(c) * Eigen::Vector4f(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                          static_cast<float>(p.z()), 1))
      .head<3>();
}

TEST(FollowCamera, TheFollowedPointStaysWhereItWas) {
  const fs::path dir = WriteRun(test::ScratchDir("follow_camera"));
  const fs::path scene = test::WriteFile(
      dir, "s.yaml",
      "poses: poses.csv\nunits: m\n"
      "camera: { preset: side, projection: ortho, follow: { segment: head, smoothing: 0 } }\n");
  const pipeline::RenderSetup setup = pipeline::PrepareRender(pipeline::LoadSceneFiles(scene));
  const Eigen::Vector3f start = InView(setup.At(0).camera, {0, 0, -1});
  for (double t : {0.05, 0.1, 0.2}) {
    const Eigen::Vector3d head(2 * t, 0, -1 - 0.5 * t);
    EXPECT_LT((InView(setup.At(t).camera, head) - start).head<2>().norm(), 1e-5) << t;
    // The still pelvis moves back in the view by what the head moved.
    const Eigen::Vector3f pelvis0 = InView(setup.At(0).camera, {0, 0, -0.5});
    const Eigen::Vector3f pelvis = InView(setup.At(t).camera, {0, 0, -0.5});
    EXPECT_NEAR((pelvis - pelvis0).head<2>().norm(), std::hypot(2 * t, 0.5 * t), 1e-5) << t;
  }
  // Centred: the side view's centre is the head at the start.
  EXPECT_NEAR(start.x(), 0, 1e-5);
  EXPECT_NEAR(start.y(), 0, 1e-5);

  // Smoothed (10 ms): at constant speed the camera trails by 2 v tau = 0.04 m along x and
  // 0.01 m along z once it has settled (by 0.2 s, 20 time constants).
  const fs::path smooth = test::WriteFile(
      dir, "smooth.yaml",
      "poses: poses.csv\nunits: m\n"
      "camera: { preset: side, projection: ortho, follow: { segment: head, smoothing: 0.01 } "
      "}\n");
  const pipeline::RenderSetup lagging = pipeline::PrepareRender(pipeline::LoadSceneFiles(smooth));
  const Eigen::Vector3f s0 = InView(lagging.At(0).camera, {0, 0, -1});
  const Eigen::Vector3f s1 = InView(lagging.At(0.2).camera, {0.4, 0, -1.1});
  EXPECT_NEAR((s1 - s0).head<2>().norm(), std::hypot(0.04, 0.01), 1e-4);
}

TEST(FollowCamera, AnUnknownSegmentIsRefusedAtItsLine) {
  const fs::path dir = WriteRun(test::ScratchDir("follow_camera_bad"));
  const fs::path scene = test::WriteFile(dir, "s.yaml",
                                         "poses: poses.csv\nunits: m\n"
                                         "camera:\n  preset: side\n  follow: haed\n");
  const test::Result r =
      test::Cli({"still", scene.string(), "--time", "0", "-o", (dir / "s.png").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("s.yaml:5: camera.follow: the run has no segment 'haed'"));
  EXPECT_THAT(r.err, HasSubstr("head"));
  EXPECT_FALSE(fs::exists(dir / "s.png"));
}

}  // namespace
}  // namespace crashreel
