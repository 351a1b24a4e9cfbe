// Force arrows end to end: a simulated run folder draws its head strike at the point the
// contact law used and its belt's tension at the anchors; channels of an imported run at a
// given point; the legend; what a scene gets wrong.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/channels_csv.hpp"
#include "pipeline/render_setup.hpp"
#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"
#include "tests/image_support.hpp"
#include "tests/test_support.hpp"
#include "tests/tools/cli_runner.hpp"

namespace crashreel {
namespace {

using namespace crashreel::pipeline;
using test::Cli;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

// The shipped bulkhead run, simulated once for the tests here.
const fs::path& BulkheadRun() {
  static const fs::path run = [] {
    const fs::path dir = test::ScratchDir("forces_bulkhead") / "run";
    const test::Result r =
        Cli({"simulate", test::SourcePath("assets/runs/bulkhead-head-strike.yaml").string(), "-o",
             dir.string(), "--quiet"});
    EXPECT_EQ(r.code, 0) << r.err;
    return dir;
  }();
  return run;
}

TEST(Forces, ASimulatedRunDrawsItsHeadStrikeWhereTheLawActed) {
  const fs::path run = BulkheadRun();
  const LoadedScene scene = LoadSceneFiles(run / "scene.yaml");
  ASSERT_TRUE(scene.spec.force_scale);
  const RenderSetup setup = PrepareRender(scene);
  const render::ForceArrow* head = nullptr;
  for (const render::ForceArrow& f : setup.model.forces)
    if (f.name == "bulkhead_head_skull") head = &f;
  ASSERT_NE(head, nullptr);
  // The channels as the run folder holds them, read apart.
  const ChannelTable table = ReadChannelsCsv(run / "channels.csv");
  const Channel* force = table.Find("bulkhead_head_skull_force");
  const Channel* px = table.Find("bulkhead_head_skull_px");
  const Channel* pz = table.Find("bulkhead_head_skull_pz");
  const Channel* fx = table.Find("bulkhead_head_skull_fx");
  ASSERT_TRUE(force && px && pz && fx);
  std::size_t peak = 0;
  for (std::size_t k = 0; k < force->values.size(); ++k)
    if (force->values[k] > force->values[peak]) peak = k;
  const double t = table.times()[peak];
  const render::DrawList list = setup.At(t);
  const double scale = scene.spec.force_scale->metres_per_newton;
  bool found = false;
  for (const render::Arrow& a : list.arrows) {
    if (!(a.tip - Eigen::Vector3f(static_cast<float>(px->values[peak]), 0,
                                  static_cast<float>(pz->values[peak])))
             .isZero(1e-5f))
      continue;
    found = true;
    EXPECT_NEAR((a.tip - a.tail).norm(), force->values[peak] * scale, 1e-6);
    // The bulkhead pushes the head aft (its normal), as the recorded components say.
    EXPECT_LT(fx->values[peak], 0);
    EXPECT_TRUE((a.tip - a.tail).normalized().isApprox(Eigen::Vector3f(-1, 0, 0), 1e-5f));
  }
  EXPECT_TRUE(found) << "no arrow ends at the recorded point at " << t << " s";
  // The lap belt's two anchors pull along the webbing with its tension.
  const Channel* lap = table.Find("lap_belt");
  ASSERT_NE(lap, nullptr);
  int belt_arrows = 0;
  for (const render::Arrow& a : list.arrows)
    if (std::abs(a.force - lap->values[peak]) < 1e-6 * lap->values[peak]) ++belt_arrows;
  EXPECT_EQ(belt_arrows, 2);
}

TEST(Forces, TheLegendIsARoundMultipleOfTheScale) {
  ForceScaleSpec key;
  key.force = 500;
  key.force_unit = "lbf";
  key.force_to_si = kPoundForce;
  key.metres_per_newton = kInch / (500 * kPoundForce);
  // 10 px per inch, a 720 px view: at least 45 px, so 5 in: 2500 lbf.
  EXPECT_DOUBLE_EQ(ForceKeyForce(key, 10 / kInch, 720), 2500);
  EXPECT_DOUBLE_EQ(ForceKeyForce(key, 50 / kInch, 720), 500);
  render::Camera ortho;
  ortho.ortho_height = 2;
  EXPECT_DOUBLE_EQ(PixelsPerMetre(ortho, 720), 360);
}

TEST(Forces, StillOfTheHeadStrike) {
  const fs::path run = BulkheadRun();
  const fs::path dir = test::ScratchDir("forces_still");
  const std::string assets = test::SourcePath("assets").string();
  const fs::path scene = test::WriteFile(
      dir, "scene.yaml",
      "poses: " + (run / "poses.csv").string() + "\nsled: " + (run / "sled.csv").string() +
          "\noccupant: " + assets +
          "/occupants/hybrid2-50th/occupant.yaml\nunits: in\nobjects:\n"
          "  - { name: bulkhead, geometry: " +
          assets +
          "/seats/bulkhead.obj, position: [35, 0, 0], color: \"#9aa1ad\" }\n"
          "force_scale: 50 lbf per in\nforces:\n  - { contact: bulkhead_head_skull }\n"
          "camera: { eye: [28, -100, -26], target: [28, 0, -26], projection: ortho, "
          "ortho_height: 24 }\noverlay: { time: false }\noutput: { size: [320, 240] }\n");
  const RenderSetup setup = PrepareRender(LoadSceneFiles(scene));
  FrameRenderer renderer(setup);
  Image image;
  renderer.Draw(0.150, 0, &image);
  EXPECT_EQ(test::MatchesBaseline(image, "forces_head_strike", {8, 0.01}), "");
}

class ImportedForces : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::ScratchDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::string poses = "time_s,segment,x_m,y_m,z_m,phi1_deg,phi2_deg,phi3_deg\n";
    std::string channels = "time_s,head_f_N,head_x_N,head_z_N,head_ax_g\n";
    for (int k = 0; k <= 10; ++k) {
      const double t = 0.01 * k;
      char row[200];
      std::snprintf(row, sizeof row, "%.3f,head,%.3f,0,-1,0,0,0\n", t, 0.5 + t);
      poses += row;
      std::snprintf(row, sizeof row, "%.3f,%d,%d,%d,1\n", t, 100 * k, -60 * k, -80 * k);
      channels += row;
    }
    test::WriteFile(dir_, "poses.csv", poses);
    test::WriteFile(dir_, "channels.csv", channels);
    test::WriteFile(dir_, "box.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nf 1 2 3\n");
    test::WriteFile(dir_, "occupant.yaml", "units: m\nsegments:\n  head: { geometry: box.obj }\n");
  }
  fs::path Scene(const std::string& forces) {
    return test::WriteFile(dir_, "scene.yaml",
                           "poses: poses.csv\noccupant: occupant.yaml\nunits: m\n"
                           "force_scale: 1000 N per m\nforces:\n" +
                               forces);
  }
  std::string ErrorOf(const std::string& forces) {
    try {
      PrepareRender(LoadSceneFiles(Scene(forces)));
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  }
  fs::path dir_;
};

TEST_F(ImportedForces, AMagnitudeOrComponentsAtASegmentPoint) {
  const RenderSetup setup = PrepareRender(LoadSceneFiles(
      Scene("  - { force: head_f, direction: [0, 0, 1], segment: head, point: [0.1, 0, 0] }\n"
            "  - { components: [head_x, head_z], sled: [1, 0, 0], pull: true }\n")));
  const render::DrawList list = setup.At(0.05);
  ASSERT_EQ(list.arrows.size(), 2u);
  // 500 N down (+z) ending at the head's point (0.55 + 0.1, 0, -1): 0.5 m long.
  EXPECT_TRUE(list.arrows[0].tip.isApprox(Eigen::Vector3f(0.65f, 0, -1), 1e-5f));
  EXPECT_TRUE(
      (list.arrows[0].tip - list.arrows[0].tail).isApprox(Eigen::Vector3f(0, 0, 0.5f), 1e-5f));
  // (-300, -400) N from (1, 0, 0): 0.5 m along (-0.6, 0, -0.8).
  EXPECT_TRUE(list.arrows[1].tail.isApprox(Eigen::Vector3f(1, 0, 0), 1e-6f));
  EXPECT_TRUE(
      (list.arrows[1].tip - list.arrows[1].tail).isApprox(Eigen::Vector3f(-0.3f, 0, -0.4f), 1e-5f));
}

TEST_F(ImportedForces, ChannelsTheRunLacksOrOfTheWrongKind) {
  EXPECT_THAT(ErrorOf("  - { contact: bulkhead_head_skull }\n"),
              HasSubstr("scene.yaml:6: forces.contact: the run has no channel "
                        "'bulkhead_head_skull_force'"));
  EXPECT_THAT(ErrorOf("  - { force: head_ax, direction: [1, 0, 0], sled: [0, 0, 0] }\n"),
              HasSubstr("forces.force: channel 'head_ax' is not a force (g)"));
  EXPECT_THAT(ErrorOf("  - { force: head_g, direction: [1, 0, 0], sled: [0, 0, 0] }\n"),
              HasSubstr("forces.force: the run has no channel 'head_g'"));
  EXPECT_THAT(ErrorOf("  - { belt: lap }\n"),
              HasSubstr("forces.belt: the scene has no belt 'lap' (it has no belts:)"));
  EXPECT_THAT(ErrorOf("  - { force: head_f, direction: [1, 0, 0], segment: neck }\n"),
              HasSubstr("forces.segment"));
}

}  // namespace
}  // namespace crashreel
