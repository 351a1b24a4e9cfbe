#include <gtest/gtest.h>

#include <cstring>

#include "render/renderer.hpp"
#include "sim/kinematics/units.hpp"
#include "tests/image_support.hpp"
#include "tests/render/test_meshes.hpp"

namespace crashreel::render {
namespace {

// Orthographic camera on -y looking at +y with up -z: image right is -x, image up is -z.
Camera SideCamera(double ortho_height) {
  Camera c;
  c.eye = {0, -10, 0};
  c.target = {0, 0, 0};
  c.up = {0, 0, -1};
  c.projection = Projection::kOrthographic;
  c.ortho_height = ortho_height;
  c.near_clip = 1;
  c.far_clip = 20;
  return c;
}

Model OneBody(std::size_t mesh, const Pose& offset = {}) {
  Model model;
  model.bodies.push_back({"b", mesh, Anchor::kSled, "", offset, {0.9f, 0.3f, 0.1f}});
  return model;
}

TEST(RendererGl, ExactPixelsOfAnAxisAlignedSquare) {
  // 64x64, ortho height 4 m: 16 px per metre. A 1 m square at the origin covers pixel columns
  // and rows 24..39 exactly (pixel centres are 0.5 px inside its edges), no anti-aliasing.
  Renderer renderer({64, 64, false});
  Mesh square;
  test::AddQuad(&square, {-0.5f, 0, -0.5f}, {0.5f, 0, -0.5f}, {0.5f, 0, 0.5f}, {-0.5f, 0, 0.5f});
  // A marker 0.25 m square at x = +1.25 (image left, since image right is -x) and z = -1.25
  // (image up): columns and rows 32 - 16 * 1.375 = 10 .. 32 - 16 * 1.125 - 1 = 13.
  test::AddQuad(&square, {1.125f, 0, -1.375f}, {1.375f, 0, -1.375f}, {1.375f, 0, -1.125f},
                {1.125f, 0, -1.125f});
  const std::size_t id = renderer.AddMesh(square);
  Style style;
  style.background = {10 / 255.0f, 20 / 255.0f, 30 / 255.0f};
  Image image;
  renderer.Draw(BuildDrawList(OneBody(id), 0, Frame::kSled, SideCamera(4), style), &image);
  ASSERT_EQ(image.width, 64);
  ASSERT_EQ(image.height, 64);
  auto is_background = [&](int x, int y) {
    const auto* p = image.Pixel(x, y);
    return p[0] == 10 && p[1] == 20 && p[2] == 30;
  };
  EXPECT_TRUE(is_background(0, 0));
  EXPECT_TRUE(is_background(63, 63));
  EXPECT_TRUE(is_background(63, 0));
  const std::uint8_t* centre = image.Pixel(32, 32);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const bool in_square = x >= 24 && x <= 39 && y >= 24 && y <= 39;
      const bool in_marker = x >= 10 && x <= 13 && y >= 10 && y <= 13;
      if (in_square || in_marker) {
        // A flat face under orthographic light is one colour.
        EXPECT_EQ(std::memcmp(image.Pixel(x, y), centre, 3), 0) << x << "," << y;
      } else {
        EXPECT_TRUE(is_background(x, y)) << x << "," << y;
      }
    }
  }
  // The lit colour keeps the hue of the body colour (red > green > blue).
  EXPECT_GT(centre[0], centre[1]);
  EXPECT_GT(centre[1], centre[2]);
}

TEST(RendererGl, PolylinesAreDrawnWhereTheCameraPutsThem) {
  // 64x64, ortho height 4 m: 16 px per metre, image right is -x, image up is -z. A horizontal
  // line at z = -1 (row 32 - 16 = 16) from x = 1 to x = -1 (columns 16 .. 48), 1 px wide, no
  // anti-aliasing: exactly row 16 between the columns, pure green; nothing else drawn.
  Renderer renderer({64, 64, false});
  Model model;
  Style style;
  style.background = {0, 0, 0};
  DrawList list = BuildDrawList(model, 0, Frame::kSled, SideCamera(4), style);
  list.polylines.push_back({{{1, 0, -1}, {0, 0, -1}, {-1, 0, -1}}, {0, 1, 0}, 1});
  Image image;
  renderer.Draw(list, &image);
  int green = 0, other = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const std::uint8_t* p = image.Pixel(x, y);
      if (p[0] == 0 && p[1] == 255 && p[2] == 0) {
        ++green;
        EXPECT_TRUE(y == 15 || y == 16) << x << "," << y;
        EXPECT_TRUE(x >= 15 && x <= 48) << x << "," << y;
      } else if (p[0] || p[1] || p[2]) {
        ++other;
      }
    }
  EXPECT_GE(green, 30);
  EXPECT_LE(green, 34);
  EXPECT_EQ(other, 0);
}

TEST(RendererGl, BandsAreDrawnWhereTheCameraPutsThem) {
  // As above: 16 px per metre. A band from x = 1 to x = -1 at z = -1, 0.5 m wide along z
  // (its face towards the side camera, -y): rows 12 .. 19, columns 16 .. 47, lit blue.
  Renderer renderer({64, 64, false});
  Model model;
  Style style;
  style.background = {0, 0, 0};
  DrawList list = BuildDrawList(model, 0, Frame::kSled, SideCamera(4), style);
  Band band;
  for (float x : {1.0f, -1.0f})
    for (float z : {-0.75f, -1.25f}) {
      band.positions.push_back({x, 0, z});
      band.normals.push_back({0, -1, 0});
    }
  band.color = {0, 0, 1};
  list.bands.push_back(band);
  Image image;
  renderer.Draw(list, &image);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const std::uint8_t* p = image.Pixel(x, y);
      const bool inside = x >= 17 && x <= 46 && y >= 13 && y <= 18;
      const bool outside = x < 15 || x > 48 || y < 11 || y > 20;
      if (inside) {
        // Lit blue facing the camera: bright blue, red and green only the white highlight.
        EXPECT_GT(p[2], 150) << x << "," << y;
        EXPECT_EQ(p[0], p[1]) << x << "," << y;
        EXPECT_LT(p[0], 40) << x << "," << y;
      } else if (outside) {
        EXPECT_EQ(p[0] | p[1] | p[2], 0) << x << "," << y;
      }
    }
}

TEST(RendererGl, AGhostBlendsOverWhatIsBehindItAndHidesBehindWhatIsInFront) {
  // Two 1 m squares facing the camera: a blue one at y = 0 and a red one at y = -1 (nearer),
  // the red one offset 0.5 m to image right (-x). The red one a ghost of alpha 0.4: where they
  // overlap, 0.4 red + 0.6 blue; where only the ghost is, 0.4 red + 0.6 background.
  Renderer renderer({64, 64, false});
  Mesh square;
  test::AddQuad(&square, {-0.5f, 0, -0.5f}, {0.5f, 0, -0.5f}, {0.5f, 0, 0.5f}, {-0.5f, 0, 0.5f});
  const std::size_t id = renderer.AddMesh(square);
  Style style;
  style.background = {0, 0, 0};
  auto draw = [&](bool blue, bool red, float alpha, double red_y) {
    Model model;
    if (blue) model.bodies.push_back({"blue", id, Anchor::kSled, "", {}, {0.1f, 0.2f, 0.9f}});
    if (red) {
      Body b{
          "red", id, Anchor::kSled, "", Pose::FromBryant({-0.5, red_y, 0}, {}), {0.9f, 0.1f, 0.1f}};
      b.alpha = alpha;
      model.bodies.push_back(b);
    }
    Image image;
    renderer.Draw(BuildDrawList(model, 0, Frame::kSled, SideCamera(4), style), &image);
    return image;
  };
  const Image blue = draw(true, false, 1, 0), red = draw(false, true, 1, -1);
  const Image both = draw(true, true, 0.4f, -1);
  // Overlap at image column 36 (x = -0.25), only the ghost at column 44 (x = -0.75).
  for (int c = 0; c < 3; ++c) {
    const double over = 0.4 * red.Pixel(36, 32)[c] + 0.6 * blue.Pixel(36, 32)[c];
    EXPECT_NEAR(both.Pixel(36, 32)[c], over, 2.0) << c;
    EXPECT_NEAR(both.Pixel(44, 32)[c], 0.4 * red.Pixel(44, 32)[c], 2.0) << c;
    EXPECT_EQ(both.Pixel(28, 32)[c], blue.Pixel(28, 32)[c]) << c;  // the blue alone
  }
  EXPECT_EQ(both.Pixel(36, 32)[3], 255) << "alpha kept for the edge smoothing";
  // Behind the blue square (y = +1) the ghost shows only where the blue one does not cover.
  const Image hidden = draw(true, true, 0.4f, 1);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(hidden.Pixel(36, 32)[c], blue.Pixel(36, 32)[c]) << c;
    EXPECT_NEAR(hidden.Pixel(44, 32)[c], 0.4 * red.Pixel(44, 32)[c], 2.0) << c;
  }
}

TEST(RendererGl, PolylinesAreHiddenBehindSurfaces) {
  // The same line passes behind a 1 m square at the origin (the square nearer the camera at
  // y = -1): the square's columns 24..39 of the line's row show the square, not the line.
  Renderer renderer({64, 64, false});
  Mesh square;
  test::AddQuad(&square, {-0.5f, -1, -1.5f}, {0.5f, -1, -1.5f}, {0.5f, -1, -0.5f},
                {-0.5f, -1, -0.5f});
  const std::size_t id = renderer.AddMesh(square);
  Style style;
  style.background = {0, 0, 0};
  DrawList list = BuildDrawList(OneBody(id), 0, Frame::kSled, SideCamera(4), style);
  list.polylines.push_back({{{1, 0, -1}, {-1, 0, -1}}, {0, 1, 0}, 1});
  Image image;
  renderer.Draw(list, &image);
  auto green = [&](int x, int y) {
    const std::uint8_t* p = image.Pixel(x, y);
    return p[0] == 0 && p[1] == 255 && p[2] == 0;
  };
  int row = -1;
  for (int y : {15, 16})
    if (green(18, y)) row = y;
  ASSERT_GE(row, 0) << "the line is drawn left of the square";
  for (int x = 24; x <= 39; ++x) EXPECT_FALSE(green(x, row)) << x;
  EXPECT_TRUE(green(44, row)) << "and right of it";
}

TEST(RendererGl, DrawStagesBuildUpTheFrame) {
  // The benchmark's stages: nothing drawn, geometry without rasterisation, flat colour, lit.
  Mesh square;
  test::AddQuad(&square, {-0.5f, 0, -0.5f}, {0.5f, 0, -0.5f}, {0.5f, 0, 0.5f}, {-0.5f, 0, 0.5f});
  Style style;
  style.background = {10 / 255.0f, 20 / 255.0f, 30 / 255.0f};
  auto draw = [&](DrawStages stages) {
    Renderer renderer({32, 32, true, stages});
    const std::size_t id = renderer.AddMesh(square);
    Image image;
    renderer.Draw(BuildDrawList(OneBody(id), 0, Frame::kSled, SideCamera(2), style), &image);
    return image;
  };
  for (DrawStages nothing : {DrawStages::kClearAndCopy, DrawStages::kGeometry})
    EXPECT_EQ(test::CountColor(draw(nothing), 10, 20, 30), 32 * 32) << static_cast<int>(nothing);
  // Flat: the body colour itself (0.9, 0.3, 0.1 -> 229.5, 76.5, 25.5, rounded either way by
  // GL) over the square's 16 x 16 pixels.
  const Image flat = draw(DrawStages::kUnlit);
  const std::uint8_t* c = flat.Pixel(16, 16);
  EXPECT_NEAR(c[0], 229.5, 0.5);
  EXPECT_NEAR(c[1], 76.5, 0.5);
  EXPECT_NEAR(c[2], 25.5, 0.5);
  EXPECT_EQ(test::CountColor(flat, c[0], c[1], c[2]), 16 * 16);
  // Lit and smoothed: an axis-aligned square has no staircase, so both are the same picture.
  const Image lit = draw(DrawStages::kLit), all = draw(DrawStages::kAll);
  EXPECT_EQ(lit.rgba, all.rgba);
  EXPECT_EQ(test::CountColor(lit, 10, 20, 30), 32 * 32 - 16 * 16);
}

TEST(RendererGl, BothWindingsLightAlike) {
  // Two-sided shading: the same square with reversed winding gives the same pixels.
  Renderer renderer({32, 32, false});
  Mesh a, b;
  test::AddQuad(&a, {-0.5f, 0, -0.5f}, {0.5f, 0, -0.5f}, {0.5f, 0, 0.5f}, {-0.5f, 0, 0.5f});
  test::AddQuad(&b, {-0.5f, 0, 0.5f}, {0.5f, 0, 0.5f}, {0.5f, 0, -0.5f}, {-0.5f, 0, -0.5f});
  const std::size_t ia = renderer.AddMesh(a), ib = renderer.AddMesh(b);
  Image image_a, image_b;
  renderer.Draw(BuildDrawList(OneBody(ia), 0, Frame::kSled, SideCamera(2), {}), &image_a);
  renderer.Draw(BuildDrawList(OneBody(ib), 0, Frame::kSled, SideCamera(2), {}), &image_b);
  EXPECT_EQ(image_a.rgba, image_b.rgba);
  EXPECT_LT(test::CountColor(image_a, 255, 255, 255), 32 * 32 - 200);
}

TEST(RendererGl, PosedSegmentMatchesPreTransformedMesh) {
  // The mesh posed by X = (p, Bryant angles) must draw like the same mesh with X applied to
  // its vertices, posed at identity.
  const Mesh local = test::Merge(test::Box({-0.3f, -0.2f, -0.4f}, {0.3f, 0.2f, 0.4f}),
                                 test::Ellipsoid({0.3f, 0, -0.5f}, {0.15f, 0.1f, 0.2f}));
  const Pose x =
      Pose::FromBryant({0.2, 0.1, -0.3}, {20 * kDegToRad, -35 * kDegToRad, 50 * kDegToRad});
  Mesh moved = local;
  for (auto& p : moved.positions) p = (x * p.cast<double>()).cast<float>();

  Renderer renderer({160, 120, true});
  const std::size_t i_local = renderer.AddMesh(local), i_moved = renderer.AddMesh(moved);
  for (Mode mode : {Mode::kShaded, Mode::kWireframe, Mode::kHiddenLine}) {
    Style style;
    style.mode = mode;
    Image posed, pre;
    renderer.Draw(BuildDrawList(OneBody(i_local, x), 0, Frame::kSled, SideCamera(2.5), style),
                  &posed);
    renderer.Draw(BuildDrawList(OneBody(i_moved), 0, Frame::kSled, SideCamera(2.5), style), &pre);
    const test::Comparison c = test::Compare(posed, pre, 8);
    // Float rounding of the two vertex paths can move an edge by a sample: a few pixels.
    EXPECT_LT(c.diff_fraction, 0.002) << static_cast<int>(mode);
    EXPECT_GT(c.psnr_db, 40) << static_cast<int>(mode);
    EXPECT_LT(test::CountColor(posed, 255, 255, 255), 160 * 120 - 300);  // something drawn
  }
}

// A small scene for the golden images: a box "seat" and an ellipsoid "head" tilted by Bryant
// angles, seen from a three-quarter perspective camera.
class GoldenScene : public ::testing::Test {
 protected:
  void Render(Mode mode, Image* image) {
    Renderer renderer({160, 120, true});
    Model model;
    const std::size_t seat =
        renderer.AddMesh(test::Box({-0.25f, -0.25f, -0.05f}, {0.25f, 0.25f, 0.05f}));
    const std::size_t head = renderer.AddMesh(test::Ellipsoid({0, 0, 0}, {0.1f, 0.08f, 0.13f}));
    model.bodies.push_back(
        {"seat", seat, Anchor::kSled, "", Pose::FromBryant({0, 0, 0.1}, {}), {0.3f, 0.4f, 0.8f}});
    model.bodies.push_back({"head",
                            head,
                            Anchor::kSled,
                            "",
                            Pose::FromBryant({0.05, 0, -0.2}, {0.2, -0.4, 0.1}),
                            {0.95f, 0.75f, 0.3f}});
    Camera camera;
    camera.eye = {1.2, -1.0, -0.8};
    camera.target = {0, 0, -0.05};
    camera.projection = Projection::kPerspective;
    camera.fov_deg = 30;
    camera.near_clip = 0.5;
    camera.far_clip = 4;
    Style style;
    style.mode = mode;
    style.background = {0.95f, 0.95f, 0.95f};
    renderer.Draw(BuildDrawList(model, 0, Frame::kSled, camera, style), image);
  }
};

// llvmpipe is deterministic on one machine kind; the tolerance absorbs rounding differences
// of another LLVM build at anti-aliased edges (a few percent of edge pixels).
const test::Tolerance kGoldenTolerance{8, 0.005};

TEST_F(GoldenScene, Shaded) {
  Image image;
  Render(Mode::kShaded, &image);
  EXPECT_EQ(test::MatchesBaseline(image, "render_shaded", kGoldenTolerance), "");
}

TEST_F(GoldenScene, Wireframe) {
  Image image;
  Render(Mode::kWireframe, &image);
  EXPECT_EQ(test::MatchesBaseline(image, "render_wireframe", kGoldenTolerance), "");
}

TEST_F(GoldenScene, HiddenLine) {
  Image image;
  Render(Mode::kHiddenLine, &image);
  EXPECT_EQ(test::MatchesBaseline(image, "render_hidden_line", kGoldenTolerance), "");
}

}  // namespace
}  // namespace crashreel::render
