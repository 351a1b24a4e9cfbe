#include "tools/assetgen/primitives.hpp"

#include <algorithm>
#include <cmath>

#include "sim/kinematics/units.hpp"

namespace crashreel::assetgen {

void PolyMesh::Append(const PolyMesh& other) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (auto face : other.faces) {
    for (auto& i : face) i += base;
    faces.push_back(std::move(face));
  }
}

void PolyMesh::Transform(const Pose& x) {
  for (auto& v : vertices) v = x * v;
}

std::size_t PolyMesh::TriangleCount() const {
  std::size_t n = 0;
  for (const auto& f : faces) n += f.size() - 2;
  return n;
}

PolyMesh Box(const Eigen::Vector3d& h) {
  PolyMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
  // Counter-clockwise seen from outside.
  m.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return m;
}

namespace {

// A surface of revolution about z: rings of points from the -z pole to the +z pole (a ring of
// radius 0 is a pole and becomes one vertex), joined by quads, with triangle fans at poles.
PolyMesh Revolve(const std::vector<std::pair<double, double>>& profile /* (z, scale) */, double rx,
                 double ry, int slices) {
  PolyMesh m;
  std::vector<std::vector<std::uint32_t>> rings;
  for (const auto& [z, s] : profile) {
    std::vector<std::uint32_t> ring;
    if (s == 0) {
      m.vertices.emplace_back(0, 0, z);
      ring.assign(static_cast<std::size_t>(slices),
                  static_cast<std::uint32_t>(m.vertices.size() - 1));
    } else {
      for (int i = 0; i < slices; ++i) {
        const double phi = 2 * kPi * i / slices;
        ring.push_back(static_cast<std::uint32_t>(m.vertices.size()));
        m.vertices.emplace_back(rx * s * std::cos(phi), ry * s * std::sin(phi), z);
      }
    }
    rings.push_back(std::move(ring));
  }
  for (std::size_t k = 0; k + 1 < rings.size(); ++k) {
    const auto& a = rings[k];
    const auto& b = rings[k + 1];
    for (int i = 0; i < slices; ++i) {
      const auto i0 = static_cast<std::size_t>(i), i1 = static_cast<std::size_t>((i + 1) % slices);
      // Rings go from -z to +z and points turn counter-clockwise about z, so (a0, a1, b1, b0)
      // is counter-clockwise seen from outside; at a pole the quad collapses to a triangle.
      std::vector<std::uint32_t> face = {a[i0], a[i1], b[i1], b[i0]};
      if (a[i0] == a[i1]) face = {a[i0], b[i1], b[i0]};
      if (b[i0] == b[i1]) face = {a[i0], a[i1], b[i0]};
      m.faces.push_back(face);
    }
  }
  return m;
}

}  // namespace

PolyMesh Ellipsoid(const Eigen::Vector3d& r, int slices, int stacks) {
  std::vector<std::pair<double, double>> profile;
  for (int j = 0; j <= stacks; ++j) {
    const double theta = kPi * j / stacks;  // 0 at -z
    const double s = j == 0 || j == stacks ? 0.0 : std::sin(theta);
    profile.emplace_back(-r.z() * std::cos(theta), s);
  }
  return Revolve(profile, r.x(), r.y(), slices);
}

PolyMesh Cylinder(double rx, double ry, double half_length, int slices) {
  return Revolve({{-half_length, 0}, {-half_length, 1}, {half_length, 1}, {half_length, 0}}, rx, ry,
                 slices);
}

PolyMesh Capsule(double r, double half_length, int slices, int stacks_per_cap) {
  std::vector<std::pair<double, double>> profile;
  for (int j = 0; j <= stacks_per_cap; ++j) {
    const double theta = 0.5 * kPi * j / stacks_per_cap;
    profile.emplace_back(-half_length - r * std::cos(theta), j == 0 ? 0.0 : std::sin(theta));
  }
  // Rings along the straight part about one radius apart: contact checks sample vertices.
  const int rings = static_cast<int>(std::ceil(2 * half_length / r));
  for (int j = 1; j < rings; ++j)
    profile.emplace_back(-half_length + 2 * half_length * j / rings, 1.0);
  for (int j = stacks_per_cap; j >= 0; --j) {
    const double theta = 0.5 * kPi * j / stacks_per_cap;
    profile.emplace_back(half_length + r * std::cos(theta), j == 0 ? 0.0 : std::sin(theta));
  }
  return Revolve(profile, r, r, slices);
}

}  // namespace crashreel::assetgen
