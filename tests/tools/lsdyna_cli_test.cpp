// `crashreel info` on LS-DYNA files and scenes reading them (`poses: { file, units }`), with
// binout and nodout fixtures written by the project's writers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "io/binout.hpp"
#include "io/lsdyna_ascii.hpp"
#include "io/png.hpp"
#include "pipeline/scene_setup.hpp"
#include "tests/image_support.hpp"
#include "tests/test_support.hpp"
#include "tests/tools/cli_runner.hpp"

namespace crashreel {
namespace {

using test::Cli;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

// Four nodes falling 100 mm over 10 ms (mm, ms), one of them titled; one rigid body turning.
LsDynaHistory Falling() {
  LsDynaHistory h;
  h.title = "drop";
  h.version = "ls-dyna test";
  h.date = "12/17/2026";
  for (int k = 0; k <= 10; ++k) {
    h.node_times.push_back(k);
    h.body_times.push_back(k);
  }
  for (int i = 0; i < 4; ++i) {
    LsDynaNode n;
    n.id = 11 + i;
    if (i == 0) n.legend = "corner";
    for (int k = 0; k <= 10; ++k)
      n.position.emplace_back(100.0 * (i % 2), 100.0 * (i / 2), -10.0 * k);
    h.nodes.push_back(n);
  }
  LsDynaRigidBody b;
  b.id = 3;
  b.legend = "PLATE";
  for (int k = 0; k <= 10; ++k) {
    b.position.emplace_back(50, 50, -10.0 * k);
    b.rows.push_back(Eigen::Matrix3d::Identity());
  }
  h.bodies.push_back(b);
  return h;
}

fs::path WriteBinout(const fs::path& dir, int pieces = 1) {
  BinoutLayout layout;
  layout.pieces = pieces;
  const std::vector<std::string> bytes = FormatBinout(Falling(), layout);
  for (std::size_t p = 0; p < bytes.size(); ++p) {
    char name[32];
    std::snprintf(name, sizeof name, "binout%04zu", p);
    test::WriteFile(dir, name, bytes[p]);
  }
  return dir / "binout0000";
}

TEST(LsDynaCli, InfoOnABinoutOfTwoPieces) {
  const fs::path bin = WriteBinout(test::ScratchDir("lsdyna_info_bin"), 2);
  const test::Result r = Cli({"info", bin.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("binout0000: LS-DYNA binout, 2 pieces ("));
  EXPECT_THAT(r.out, HasSubstr("title     drop\n"));
  EXPECT_THAT(r.out, HasSubstr("version   ls-dyna test (12/17/2026)\n"));
  EXPECT_THAT(r.out, HasSubstr("units     not recorded in LS-DYNA files"));
  EXPECT_THAT(r.out, HasSubstr("nodes     4, 11 states, t = 0 .. 10 (the deck's time unit)\n"));
  EXPECT_THAT(r.out, HasSubstr("          11  corner\n"));
  EXPECT_THAT(r.out, HasSubstr("rigid bodies 1, 11 states"));
  EXPECT_THAT(r.out, HasSubstr("           3  PLATE\n"));
  EXPECT_THAT(r.out, HasSubstr("  nodout: 4 ids, 11 states"));

  const test::Result u = Cli({"info", bin.string(), "--units", "mm-ms-kg"});
  ASSERT_EQ(u.code, 0) << u.err;
  EXPECT_THAT(u.out, HasSubstr("units     mm-ms-kg (as stated with --units)\n"));
  EXPECT_THAT(u.out, HasSubstr("t = 0 .. 10 ms (0 .. 0.01 s)"));

  const test::Result bad = Cli({"info", bin.string(), "--units", "mm-kg-ms"});
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, HasSubstr("--units: units: the time unit must be one of"));
}

TEST(LsDynaCli, InfoOnAsciiAndOnATruncatedBinout) {
  const fs::path dir = test::ScratchDir("lsdyna_info_ascii");
  test::WriteFile(dir, "nodout", FormatNodout(Falling()));
  test::WriteFile(dir, "rbdout", FormatRbdout(Falling()));
  const test::Result n = Cli({"info", (dir / "nodout").string()});
  ASSERT_EQ(n.code, 0) << n.err;
  EXPECT_THAT(n.out, HasSubstr("nodout: LS-DYNA nodout (ASCII)\n"));
  EXPECT_THAT(n.out, HasSubstr("nodes     4, 11 states"));
  const test::Result b = Cli({"info", (dir / "rbdout").string()});
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_THAT(b.out, HasSubstr("rigid bodies 1, 11 states"));

  const std::string bytes = FormatBinout(Falling())[0];
  const fs::path cut = test::WriteFile(dir, "binout", bytes.substr(0, bytes.size() / 2));
  const test::Result t = Cli({"info", cut.string()});
  EXPECT_EQ(t.code, 1);
  EXPECT_THAT(t.err, HasSubstr("binout: byte "));
  EXPECT_THAT(t.err, HasSubstr("truncated"));
}

TEST(LsDynaCli, SceneReadsTheBinoutInItsStatedUnits) {
  const fs::path dir = test::ScratchDir("lsdyna_scene");
  WriteBinout(dir);
  const fs::path scene = test::WriteFile(
      dir, "s.yaml",
      "poses: { file: binout0000, units: { length: mm, time: ms, mass: kg } }\n"
      "units: mm\npoints: { size: 8 }\ncamera: { preset: iso }\noutput: { size: [160, 120] }\n");
  const pipeline::LoadedScene loaded = pipeline::LoadSceneFiles(scene);
  ASSERT_EQ(loaded.model.points.size(), 4u);
  EXPECT_EQ(loaded.model.points[0].name, "corner");
  EXPECT_EQ(loaded.model.points[1].name, "12");
  EXPECT_DOUBLE_EQ(loaded.model.points[0].time->times.back(), 0.01);
  EXPECT_NEAR(loaded.model.points[3].positions.back().z(), -0.1, 1e-9);
  EXPECT_NEAR(loaded.model.points[3].positions.back().x(), 0.1, 1e-9);
  EXPECT_TRUE(loaded.run.points.empty()) << "moved to the model, not copied";
  ASSERT_EQ(loaded.run.poses.order, (std::vector<std::string>{"PLATE"}));

  // The nodes are drawn where they are: the still at 10 ms differs from the one at 0.
  const test::Result a =
      Cli({"still", scene.string(), "--time", "0", "-o", (dir / "a.png").string()});
  ASSERT_EQ(a.code, 0) << a.err;
  const test::Result b =
      Cli({"still", scene.string(), "--time", "0.01", "-o", (dir / "b.png").string()});
  ASSERT_EQ(b.code, 0) << b.err;
  const test::Comparison c = test::Compare(ReadPng(dir / "a.png"), ReadPng(dir / "b.png"), 8);
  EXPECT_GT(c.diff_fraction, 0.001);

  // Without units, or with units of the wrong kind, nothing is written and the file or the
  // scene's line is named.
  const fs::path none = test::WriteFile(dir, "n.yaml", "poses: binout0000\n");
  const test::Result n =
      Cli({"still", none.string(), "--time", "0", "-o", (dir / "n.png").string()});
  EXPECT_EQ(n.code, 1);
  EXPECT_THAT(n.err, HasSubstr("binout0000: an LS-DYNA file does not record its units"));
  EXPECT_FALSE(fs::exists(dir / "n.png"));
  const fs::path wrong =
      test::WriteFile(dir, "w.yaml", "\nposes: { file: binout0000, units: mm-kg-ms }\n");
  const test::Result w = Cli({"info", wrong.string()});
  EXPECT_EQ(w.code, 1);
  EXPECT_THAT(w.err, HasSubstr("w.yaml:2: poses.units: units: the time unit must be one of"));
}

}  // namespace
}  // namespace crashreel
