// The same solid authored as OBJ, as DXF 3DFACE entities (mixed winding, two layers) and as a
// DXF polyface mesh renders alike: proves the DXF root rotation does not leak, that two-sided
// shading hides CAD winding, and that wireframes show polygon edges only.
#include <gtest/gtest.h>

#include "io/geometry.hpp"
#include "render/renderer.hpp"
#include "sim/kinematics/units.hpp"
#include "tests/image_support.hpp"
#include "tests/test_support.hpp"

namespace crashreel::render {
namespace {

Image RenderHouse(const std::string& file, Mode mode) {
  const LoadedGeometry g = LoadGeometry(test::SourcePath("tests/data/geometry/" + file), 0.1);
  Renderer renderer({120, 90, true});
  Model model;
  model.bodies.push_back(
      {"house", renderer.AddMesh(g.mesh), Anchor::kSled, "", {}, {0.8f, 0.5f, 0.2f}});
  // House bounds (0,0,0)..(0.4,0.2,0.25) m; the apex is at +z (down, SAE): a three-quarter view
  // from front-left and below shows the roof.
  Camera camera;
  camera.target = {0.2, 0.1, 0.125};
  camera.eye = camera.target + Eigen::Vector3d(1.0, -0.8, 0.6);
  camera.projection = Projection::kOrthographic;
  camera.ortho_height = 0.6;
  camera.near_clip = 0.5;
  camera.far_clip = 3;
  Style style;
  style.mode = mode;
  Image image;
  renderer.Draw(BuildDrawList(model, 0, Frame::kSled, camera, style), &image);
  return image;
}

TEST(GeometryGl, DxfFormsRenderLikeObj) {
  for (Mode mode : {Mode::kShaded, Mode::kWireframe, Mode::kHiddenLine}) {
    const Image obj = RenderHouse("house.obj", mode);
    EXPECT_LT(test::CountColor(obj, 255, 255, 255), 120 * 90 - 300) << "nothing drawn";
    for (const char* dxf : {"house_3dface.dxf", "house_polyface.dxf"}) {
      const test::Comparison c = test::Compare(obj, RenderHouse(dxf, mode), 4);
      // Identical faces and edges; only the triangulation diagonal of a quad may start at
      // another corner, which moves nothing visible (planar quads).
      EXPECT_LT(c.diff_fraction, 0.001) << dxf << " mode " << static_cast<int>(mode);
    }
  }
}

TEST(GeometryGl, HouseGolden) {
  EXPECT_EQ(test::MatchesBaseline(RenderHouse("house_polyface.dxf", Mode::kShaded), "house_shaded",
                                  {8, 0.005}),
            "");
  EXPECT_EQ(test::MatchesBaseline(RenderHouse("house_3dface.dxf", Mode::kWireframe),
                                  "house_wireframe", {8, 0.005}),
            "");
}

}  // namespace
}  // namespace crashreel::render
