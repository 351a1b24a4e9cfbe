#pragma once
/// @file
/// Polygon meshes built from CAD-style primitives (box, ellipsoid, cylinder, capsule), as the
/// seed's pipeline modelled segments before exporting DXF. Faces are quads and triangles,
/// wound counter-clockwise seen from outside.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/kinematics/pose.hpp"

namespace crashreel::assetgen {

struct PolyMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::vector<std::uint32_t>> faces;  ///< 3 or 4 vertex indices each

  void Append(const PolyMesh& other);
  /// Applies r -> X r to every vertex.
  void Transform(const Pose& x);
  std::size_t TriangleCount() const;
};

/// Box with the given half sizes about the origin.
PolyMesh Box(const Eigen::Vector3d& half);
/// Ellipsoid with semi-axes `r` about the origin; `slices` around z, `stacks` pole to pole.
PolyMesh Ellipsoid(const Eigen::Vector3d& r, int slices, int stacks);
/// Cylinder along z from -half_length to +half_length, elliptic section (rx, ry), capped.
PolyMesh Cylinder(double rx, double ry, double half_length, int slices);
/// Capsule along z: a cylinder of radius r and the given half length with hemispherical ends.
PolyMesh Capsule(double r, double half_length, int slices, int stacks_per_cap);

}  // namespace crashreel::assetgen
