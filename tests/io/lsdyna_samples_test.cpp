// LS-DYNA's own files (../shared/samples/ls-dyna, beside the source tree; CRASHREEL_SHARED_DIR
// overrides where ../shared is): what the readers make of them, against what the files are
// known to hold (the values were read from the files with a separate throwaway script walking
// their records). Each test skips, saying why, when the folder is absent.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "io/binout.hpp"
#include "io/lsdyna_ascii.hpp"
#include "io/run_file.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path SamplesDir() {
  if (const char* env = std::getenv("CRASHREEL_SHARED_DIR"); env && *env)
    return fs::path(env) / "samples" / "ls-dyna";
  return fs::path(CRASHREEL_SOURCE_DIR) / ".." / "shared" / "samples" / "ls-dyna";
}

#define REQUIRE_SAMPLE(path)                                                                   \
  do {                                                                                         \
    std::error_code ec;                                                                        \
    if (!fs::exists(path, ec)) GTEST_SKIP() << "no sample " << (path) << " (needs ../shared)"; \
  } while (0)

TEST(LsDynaSamples, AsciiNodout) {
  const fs::path file = SamplesDir() / "nodout";
  REQUIRE_SAMPLE(file);
  EXPECT_EQ(RunFormatOf(file), "nodout");
  const LsDynaHistory h = ReadLsDynaAscii(file);
  EXPECT_EQ(h.title, "TEST MESH (GAUSSIAN, PML, QSYM)");
  EXPECT_EQ(h.version, "ls-dyna smp.78769 d");
  EXPECT_EQ(h.date, "01/02/2013");
  EXPECT_EQ(h.node_times, (std::vector<double>{0.0}));
  ASSERT_EQ(h.nodes.size(), 3u);
  EXPECT_EQ(h.nodes[0].id, 6);
  EXPECT_EQ(h.nodes[2].id, 8);
  EXPECT_EQ(h.nodes[0].position[0], Eigen::Vector3d(-1.5, 0, -3));
  EXPECT_EQ(h.nodes[1].position[0], Eigen::Vector3d(0, 0, -3));     // "-1.5000-345"
  EXPECT_EQ(h.nodes[2].position[0], Eigen::Vector3d(-1.5, 0, -3));  // fields that touch
}

TEST(LsDynaSamples, MppBinoutNodout) {
  const fs::path file = SamplesDir() / "binout0000";
  REQUIRE_SAMPLE(file);
  EXPECT_EQ(RunFormatOf(file), "binout");
  EXPECT_EQ(BinoutPieces(file).size(), 1u);
  const LsDynaHistory h = ReadBinout(file);
  EXPECT_EQ(h.title, "Pouch_macro_37Ah");
  EXPECT_EQ(h.version, "mpp s R11.1.");
  EXPECT_EQ(h.date, "08/12/2019");
  ASSERT_EQ(h.nodes.size(), 1u);
  EXPECT_EQ(h.nodes[0].id, 84340382);
  EXPECT_EQ(h.nodes[0].legend, "History_node_1");
  ASSERT_EQ(h.node_times.size(), 601u);
  EXPECT_EQ(h.node_times.front(), 0.0);
  EXPECT_EQ(h.node_times.back(), 59.999637429078575);
  EXPECT_EQ(h.nodes[0].position.front().x(), static_cast<double>(142.6f));
  EXPECT_EQ(h.nodes[0].position.back().y(), static_cast<double>(120.39321899414062));
  EXPECT_EQ(h.nodes[0].position.back().z(), static_cast<double>(-28.200000762939453));
  EXPECT_TRUE(h.bodies.empty());

  const BinoutContents c = ReadBinoutContents(file);
  ASSERT_EQ(c.branches.size(), 2u);
  EXPECT_EQ(c.branches[0].name, "nodout");
  EXPECT_EQ(c.branches[0].states, 601u);
  EXPECT_EQ(c.branches[1].name, "rcforc");
  EXPECT_EQ(c.branches[1].ids, 4u);  // 8 entries: 4 contacts, both sides
  EXPECT_EQ(c.branches[1].states, 601u);
  EXPECT_EQ(c.branches[1].legend.size(), 4u);
  EXPECT_EQ(c.branches[1].legend[0], "Cell_Bearing_cont");

  RunFileOptions o;
  o.units = ParseLsDynaUnits("mm-ms-kg");
  const crashreel::Run run = ReadRunFile(file, o);
  ASSERT_EQ(run.points.size(), 1u);
  EXPECT_EQ(run.points[0].name, "History_node_1");
  EXPECT_NEAR(run.points[0].time->times.back(), 0.059999637429078575, 1e-15);
  EXPECT_NEAR(run.points[0].positions.front().x(), 0.1426, 1e-7);
}

TEST(LsDynaSamples, SmpBinoutR12HasOtherBranches) {
  const fs::path file = SamplesDir() / "binout-R12";
  REQUIRE_SAMPLE(file);
  EXPECT_EQ(RunFormatOf(file), "binout");
  const BinoutContents c = ReadBinoutContents(file);
  EXPECT_EQ(c.title, "SPH Unit Test");
  EXPECT_EQ(c.version, "smp s R12");
  std::vector<std::string> names;
  for (const BinoutBranch& b : c.branches) names.push_back(b.name);
  EXPECT_EQ(names, (std::vector<std::string>{"glstat", "matsum", "rcforc", "rwforc"}));
  EXPECT_EQ(c.branches[0].states, 88u);
  EXPECT_NEAR(c.branches[0].last, 0.03475764021277428, 1e-9);
  EXPECT_EQ(c.branches[1].ids, 2u);
  // Two ids, the second without a title.
  EXPECT_EQ(c.branches[1].legend, (std::vector<std::string>{"null shells for visualization", ""}));
  try {
    ReadBinout(file);
    ADD_FAILURE() << "read nodes from a binout without any";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("binout-R12: this binout has no nodout or rbdout branch"));
  }
}

}  // namespace
}  // namespace crashreel
