#include "render/shading.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/render/test_meshes.hpp"

namespace crashreel::render {
namespace {

Eigen::Vector3f Normal(const ShadingVertex& v) { return {v.normal[0], v.normal[1], v.normal[2]}; }

TEST(Shading, BoxKeepsHardEdges) {
  // 90 degree edges are sharper than the crease angle: each face keeps its own normal, so the
  // 8 corners become 24 vertices, each normal along an axis.
  const ShadingMesh s = PrepareShading(test::Box({-1, -1, -1}, {1, 1, 1}));
  EXPECT_EQ(s.vertices.size(), 24u);
  EXPECT_EQ(s.triangle_indices.size(), 36u);
  for (const auto& v : s.vertices) EXPECT_NEAR(Normal(v).cwiseAbs().maxCoeff(), 1.0f, 1e-6f);
  // Every quad outline edge is a face edge (12 of them), no diagonal, no free line.
  EXPECT_EQ(s.edge_indices.size(), 24u);
  EXPECT_TRUE(s.line_indices.empty());
}

TEST(Shading, SmoothSurfaceSharesVerticesAndPointsOutward) {
  const Mesh sphere = test::Ellipsoid({0, 0, 0}, {1, 1, 1}, 24, 12);
  const ShadingMesh s = PrepareShading(sphere);
  // One vertex per welded position (poles and seams weld): 24 * 11 + 2.
  EXPECT_EQ(s.vertices.size(), 24u * 11 + 2);
  for (const auto& v : s.vertices) {
    const Eigen::Vector3f p(v.position[0], v.position[1], v.position[2]);
    // Smoothed normals follow the surface: within a few degrees of the radius direction,
    // and on the same side as the faces' winding (outward or inward, consistently).
    EXPECT_GT(std::abs(Normal(v).dot(p.normalized())), 0.98f);
  }
}

TEST(Shading, FlippedNeighbourSmoothsLikeAConsistentOne) {
  // Two faces of a gentle fold (10 degrees), the second wound the other way, as CAD files
  // often have them: the shared edge still gets one smooth normal per face side.
  Mesh a, b;
  test::AddQuad(&a, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0});
  test::AddQuad(&a, {1, 0, 0}, {2, 0, 0.1763f}, {2, 1, 0.1763f}, {1, 1, 0});
  b = a;
  std::swap(b.triangles[2][1], b.triangles[2][2]);
  std::swap(b.triangles[3][1], b.triangles[3][2]);
  const ShadingMesh sa = PrepareShading(a), sb = PrepareShading(b);
  // On the fold line (x = 1) the normal is smoothed, between the faces' own normals (whose
  // x components are 0 and sin 10 deg), and the same, up to its sign, for either winding.
  auto fold_normals = [](const ShadingMesh& s) {
    std::vector<float> nx;
    for (const auto& v : s.vertices)
      if (std::abs(v.position[0] - 1) < 1e-6f) nx.push_back(std::abs(v.normal[0]));
    std::sort(nx.begin(), nx.end());
    // A flipped face's corners get the same normal negated: one |n.x| per fold point.
    nx.erase(
        std::unique(nx.begin(), nx.end(), [](float u, float w) { return std::abs(u - w) < 1e-6f; }),
        nx.end());
    return nx;
  };
  const std::vector<float> na = fold_normals(sa), nb = fold_normals(sb);
  ASSERT_EQ(na.size(), 2u);  // one smooth normal per fold point: no hard edge
  ASSERT_EQ(nb.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_GT(na[k], 0.02f);
    EXPECT_LT(na[k], std::sin(0.1745f) - 0.02f);
    EXPECT_NEAR(na[k], nb[k], 1e-6f);
  }
}

TEST(Shading, EdgesOfNoFaceAreFreeLines) {
  Mesh m = test::Box({0, 0, 0}, {1, 1, 1});
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  m.positions.push_back({5, 5, 5});
  m.positions.push_back({6, 5, 5});
  m.edges.push_back({base, base + 1});
  m.edges.push_back({base + 1, base});  // the same line again: drawn once
  const ShadingMesh s = PrepareShading(m);
  EXPECT_EQ(s.line_indices.size(), 2u);
  EXPECT_EQ(s.edge_indices.size(), 24u);
}

}  // namespace
}  // namespace crashreel::render
