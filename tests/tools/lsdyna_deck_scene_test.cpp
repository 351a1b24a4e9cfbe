// A keyword deck in a scene (`model: { file: model.k, units }` beside a binout): a rigid part
// moved by its rigid body (vertices against the pose applied to the deck's nodes, composed
// independently here from angle-axis rotations), a deformable shell part's vertices against
// the nodal positions of the frame, nodes missing from the output, `info` on a deck and
// `still DECK --motion BINOUT`. Fixtures are written by the project's deck and binout writers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>

#include "io/binout.hpp"
#include "io/lsdyna_deck.hpp"
#include "io/png.hpp"
#include "pipeline/render_setup.hpp"
#include "pipeline/scene_setup.hpp"
#include "tests/test_support.hpp"
#include "tests/tools/cli_runner.hpp"

namespace crashreel {
namespace {

using test::Cli;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

const Eigen::Vector3d kAxis = Eigen::Vector3d(1, 2, 3).normalized();

// Rigid body 2 (no legend: "rb2") at state k: turning about kAxis, moving in x and z (mm).
Eigen::Matrix3d BodyRotation(int k) { return Eigen::AngleAxisd(0.3 + 0.1 * k, kAxis).matrix(); }
Eigen::Vector3d BodyCentre(int k) { return {200.0 + 5 * k, 50, -10.0 - 3 * k}; }
// Plate node `i` (ids 11..14) at state k: rising and bending (mm).
Eigen::Vector3d PlateNode(int i, int k) {
  return {100.0 * (i % 2) + 2 * k, 100.0 * (i / 2), -1.0 * k * (1 + i)};
}

LsDynaHistory History() {
  LsDynaHistory h;
  h.title = "deck test";
  for (int k = 0; k <= 10; ++k) {
    h.node_times.push_back(k);
    h.body_times.push_back(k);
  }
  for (int i = 0; i < 4; ++i) {
    LsDynaNode n;
    n.id = 11 + i;
    for (int k = 0; k <= 10; ++k) n.position.push_back(PlateNode(i, k));
    h.nodes.push_back(n);
  }
  LsDynaRigidBody b;
  b.id = 2;
  for (int k = 0; k <= 10; ++k) {
    b.position.push_back(BodyCentre(k));
    b.rows.push_back(BodyRotation(k).transpose());  // rows: the local axes in global components
  }
  h.bodies.push_back(b);
  return h;
}

// Part 1 "plate": a quad on nodes 11..14 and a triangle to node 15 (not in the output); part 2
// "block" (rigid): a 40 x 30 x 20 mm hexahedron about the body's first centre.
KeywordDeck Deck() {
  KeywordDeck d;
  d.title = "deck test";
  for (int i = 0; i < 4; ++i) d.nodes.push_back({11 + i, PlateNode(i, 0)});
  d.nodes.push_back({15, Eigen::Vector3d(150, 150, 0)});
  const Eigen::Vector3d c = BodyCentre(0);
  int id = 21;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x)
        d.nodes.push_back({id++, c + Eigen::Vector3d(x ? 20 : -20, y ? 15 : -15, z ? 10 : -10)});
  for (std::size_t k = 0; k < d.nodes.size(); ++k) d.node_index[d.nodes[k].id] = k;
  d.parts.push_back({1, "plate", 1, 1, false, "", 0});
  d.parts.push_back({2, "block", 2, 2, true, "", 0});
  d.shells.push_back({1, 1, {11, 12, 14, 13, 0, 0, 0, 0}, 0, 0});
  d.shells.push_back({2, 1, {14, 12, 15, 15, 0, 0, 0, 0}, 0, 0});
  d.solids.push_back({3, 2, {21, 22, 24, 23, 25, 26, 28, 27}, 0, 0});
  // Part 3 "lid" (rigid, its own material) merged into the block's rigid body: a shell on the
  // block's top face.
  d.parts.push_back({3, "lid", 3, 3, true, "", 0});
  d.shells.push_back({4, 3, {25, 26, 28, 27, 0, 0, 0, 0}, 0, 0});
  d.merged.push_back({2, 3, 0, 0});
  return d;
}

fs::path WriteFixture(const std::string& name) {
  const fs::path dir = test::ScratchDir(name);
  test::WriteFile(dir, "model.k", FormatKeywordDeck(Deck()));
  test::WriteFile(dir, "binout0000", FormatBinout(History())[0]);
  test::WriteFile(dir, "scene.yaml",
                  "model: { file: model.k, units: mm-ms-kg }\n"
                  "poses: binout0000\n"
                  "units: mm\n"
                  "camera: { preset: iso }\n"
                  "output: { size: [320, 180] }\n");
  return dir;
}

const render::Body& BodyNamed(const render::Model& m, const std::string& name) {
  for (const render::Body& b : m.bodies)
    if (b.name == name) return b;
  throw std::runtime_error("no body " + name);
}

TEST(DeckScene, RigidPartFollowsItsRigidBody) {
  const fs::path dir = WriteFixture("deck_scene_rigid");
  pipeline::LoadedScene scene = pipeline::LoadSceneFiles(dir / "scene.yaml");
  const pipeline::RenderSetup setup = pipeline::PrepareRender(scene);
  const render::Body& block = BodyNamed(setup.model, "block");
  EXPECT_EQ(block.anchor, render::Anchor::kSegment);
  EXPECT_EQ(block.segment, "rb2");
  const render::Body& lid = BodyNamed(setup.model, "lid");  // merged into the block
  EXPECT_EQ(lid.anchor, render::Anchor::kSegment);
  EXPECT_EQ(lid.segment, "rb2");
  EXPECT_TRUE(lid.offset.Matrix().isApprox(block.offset.Matrix()));
  const Mesh& mesh = setup.meshes.at(block.mesh);
  ASSERT_EQ(mesh.positions.size(), 8u);
  // The mesh's vertices are the block's nodes (in the order the faces first use them), in m.
  const KeywordDeck deck = Deck();
  for (std::size_t v = 0; v < 8; ++v) {
    bool found = false;
    for (std::size_t n = 5; n < 13; ++n)
      found = found || (mesh.positions[v].cast<double>() - 0.001 * deck.nodes[n].x).norm() < 1e-7;
    EXPECT_TRUE(found) << "vertex " << v;
  }
  for (int k : {0, 4, 10}) {
    const double t = 0.001 * k;
    const Pose pose = setup.model.BodyPose(block, t, setup.frame);
    // Independently: x(t) = c(t) + R(t) R(0)^T (x0 - c(0)).
    const Eigen::Matrix3d turn = BodyRotation(k) * BodyRotation(0).transpose();
    for (std::size_t v = 0; v < 8; ++v) {
      const Eigen::Vector3d x0 = 1000.0 * mesh.positions[v].cast<double>();  // mm
      const Eigen::Vector3d expected = 0.001 * (BodyCentre(k) + turn * (x0 - BodyCentre(0)));
      const Eigen::Vector3d got =
          pose.Matrix().topLeftCorner<3, 3>() * mesh.positions[v].cast<double>() +
          pose.Matrix().topRightCorner<3, 1>();
      EXPECT_LT((got - expected).norm(), 1e-6) << "k " << k << " vertex " << v;
    }
  }
}

TEST(DeckScene, DeformablePartTakesTheNodalPositions) {
  const fs::path dir = WriteFixture("deck_scene_deform");
  pipeline::LoadedScene scene = pipeline::LoadSceneFiles(dir / "scene.yaml");
  bool warned = false;
  for (const std::string& w : scene.warnings)
    warned = warned || w.find("1 of 5 nodes of deformable parts are not in") != std::string::npos;
  EXPECT_TRUE(warned) << ::testing::PrintToString(scene.warnings);
  const pipeline::RenderSetup setup = pipeline::PrepareRender(scene);
  ASSERT_EQ(setup.model.deformables.size(), 1u);
  const render::Deformable& d = setup.model.deformables[0];
  const render::Body& plate = BodyNamed(setup.model, "plate");
  EXPECT_EQ(plate.anchor, render::Anchor::kGround);
  EXPECT_EQ(plate.mesh, d.mesh);
  const Mesh& base = setup.meshes.at(d.mesh);
  const std::vector<std::int64_t> nodes = {11, 12, 14, 13, 15};  // first use in the shells
  ASSERT_EQ(base.positions.size(), nodes.size());
  Mesh out;
  for (int k : {0, 3, 10}) {
    render::DeformMesh(setup.model, d, base, 0.001 * k, &out);
    ASSERT_EQ(out.triangles, base.triangles);
    for (std::size_t v = 0; v < nodes.size(); ++v) {
      const Eigen::Vector3d expected = nodes[v] == 15
                                           ? Eigen::Vector3d(0.15, 0.15, 0)
                                           : 0.001 * PlateNode(static_cast<int>(nodes[v] - 11), k);
      EXPECT_LT((out.positions[v].cast<double>() - expected).norm(), 1e-6)
          << "k " << k << " node " << nodes[v];
    }
  }
  // Between samples: interpolated (the nodes move linearly here).
  render::DeformMesh(setup.model, d, base, 0.0055, &out);
  const Eigen::Vector3d mid = 0.0005 * (PlateNode(1, 5) + PlateNode(1, 6));
  EXPECT_LT((out.positions[1].cast<double>() - mid).norm(), 1e-6);
}

TEST(DeckScene, StillsMoveAndInfoSummarises) {
  const fs::path dir = WriteFixture("deck_scene_cli");
  const auto info = Cli({"info", (dir / "model.k").string(), "--units", "mm-ms-kg"});
  EXPECT_EQ(info.code, 0) << info.err;
  EXPECT_THAT(info.out, HasSubstr("nodes     13"));
  EXPECT_THAT(info.out, HasSubstr("3 (2 rigid"));
  EXPECT_THAT(info.out, HasSubstr("rigid"));
  EXPECT_THAT(info.out, HasSubstr("block"));
  EXPECT_THAT(info.out, HasSubstr("x 0 .. 220, y 0 .. 150"));  // the deck, mm
  const auto a =
      Cli({"still", (dir / "scene.yaml").string(), "--time", "0", "-o", (dir / "a.png").string()});
  ASSERT_EQ(a.code, 0) << a.err;
  const auto b =
      Cli({"still", (dir / "model.k").string(), "--motion", (dir / "binout0000").string(),
           "--units", "mm-ms-kg", "--time", "10ms", "-o", (dir / "b.png").string()});
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_TRUE(fs::exists(dir / "b.png"));
  const auto bad =
      Cli({"still", (dir / "model.k").string(), "--motion", (dir / "binout0000").string(), "--time",
           "0", "-o", (dir / "c.png").string()});
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, HasSubstr("--units"));
  EXPECT_FALSE(fs::exists(dir / "c.png"));
}

// Pixels of a colour family: orange (the first part's colour, r well above b) or blue (the
// second's, b well above r), whatever the shading; their count and centroid.
struct Blob {
  double count = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
};
Blob Pixels(const Image& image, bool orange) {
  Blob b;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.Pixel(x, y);
      const int d = orange ? p[0] - p[2] : p[2] - p[0];
      if (d < 60) continue;
      b.count += 1;
      b.centroid += Eigen::Vector2d(x, y);
    }
  if (b.count > 0) b.centroid /= b.count;
  return b;
}

// Predictable pixels: a plate (deformable, 4 nodes) and a rigid block both translated 60 mm in
// x over the run, seen from the top: in the two stills each covers the same number of pixels,
// and both move by the same number of pixels.
TEST(DeckScene, TranslatedPartsMoveTheSamePixels) {
  LsDynaHistory h;
  h.title = "translation";
  for (int k = 0; k <= 2; ++k) {
    h.node_times.push_back(k);
    h.body_times.push_back(k);
  }
  KeywordDeck d;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d x0(60.0 * (i % 2), 60.0 * (i / 2), 0);
    d.nodes.push_back({1 + i, x0});
    LsDynaNode n;
    n.id = 1 + i;
    for (int k = 0; k <= 2; ++k) n.position.push_back(x0 + Eigen::Vector3d(30.0 * k, 0, 0));
    h.nodes.push_back(n);
  }
  LsDynaRigidBody body;
  body.id = 2;
  const Eigen::Vector3d c(30, 120, 0);
  for (int k = 0; k <= 2; ++k) {
    body.position.push_back(c + Eigen::Vector3d(30.0 * k, 0, 0));
    body.rows.push_back(Eigen::Matrix3d::Identity());
  }
  h.bodies.push_back(body);
  int id = 11;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x)
        d.nodes.push_back({id++, c + Eigen::Vector3d(x ? 20 : -20, y ? 20 : -20, z ? 5 : -5)});
  for (std::size_t k = 0; k < d.nodes.size(); ++k) d.node_index[d.nodes[k].id] = k;
  d.parts.push_back({1, "plate", 1, 1, false, "", 0});
  d.parts.push_back({2, "block", 2, 2, true, "", 0});
  d.shells.push_back({1, 1, {1, 2, 4, 3, 0, 0, 0, 0}, 0, 0});
  d.solids.push_back({2, 2, {11, 12, 14, 13, 15, 16, 18, 17}, 0, 0});
  const fs::path dir = test::ScratchDir("deck_scene_pixels");
  test::WriteFile(dir, "model.k", FormatKeywordDeck(d));
  test::WriteFile(dir, "binout0000", FormatBinout(h)[0]);
  test::WriteFile(dir, "scene.yaml",
                  "model: { file: model.k, units: mm-ms-kg }\n"
                  "poses: binout0000\n"
                  "units: mm\n"
                  "view: { grid: false }\n"
                  "overlay: { time: false }\n"
                  "camera: { preset: top }\n"
                  "output: { size: [320, 240] }\n");
  Blob plate[2], block[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path png = dir / (k ? "end.png" : "start.png");
    const auto r = Cli(
        {"still", (dir / "scene.yaml").string(), "--time", k ? "2ms" : "0", "-o", png.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    const Image image = ReadPng(png);
    plate[k] = Pixels(image, true);
    block[k] = Pixels(image, false);
    ASSERT_GT(plate[k].count, 500);
    ASSERT_GT(block[k].count, 200);
  }
  EXPECT_NEAR(plate[1].count / plate[0].count, 1.0, 0.03);
  EXPECT_NEAR(block[1].count / block[0].count, 1.0, 0.03);
  const Eigen::Vector2d plate_move = plate[1].centroid - plate[0].centroid;
  const Eigen::Vector2d block_move = block[1].centroid - block[0].centroid;
  EXPECT_GT(plate_move.norm(), 20);  // 60 mm of a view about 240 mm across
  EXPECT_LT((plate_move - block_move).norm(), 1.0)
      << plate_move.transpose() << " vs " << block_move.transpose();
  // The plate is 60 mm wide and moves 60 mm: its centroid moves one plate width, the width of
  // its pixels along the motion (sqrt of the area, the plate being square).
  EXPECT_NEAR(plate_move.norm(), std::sqrt(plate[0].count), 0.05 * std::sqrt(plate[0].count));
}

}  // namespace
}  // namespace crashreel
