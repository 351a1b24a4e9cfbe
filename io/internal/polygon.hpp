#pragma once
// Polygon triangulation for loaders that must keep polygon outlines (wireframe) apart from the
// triangles used for shading.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace crashreel::internal {

// Triangulates one simple polygon (3 or more corners, roughly planar, convex or not, either
// winding) by ear clipping in its best-fit plane (Newell normal). Returns triangles as indices
// into `corners`, each wound like the polygon. A polygon where no ear can be found (collinear
// corners, self-intersection) is finished as a fan so that no area is silently lost.
std::vector<std::array<std::uint32_t, 3>> TriangulatePolygon(
    std::span<const Eigen::Vector3d> corners);

}  // namespace crashreel::internal
