#pragma once
// Small meshes built in code for render tests (quads as two triangles plus four outline edges,
// as a loader produces them).

#include <cmath>

#include "sim/kinematics/mesh.hpp"

namespace crashreel::test {

inline void AddQuad(Mesh* m, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                    const Eigen::Vector3f& c, const Eigen::Vector3f& d) {
  const auto base = static_cast<std::uint32_t>(m->positions.size());
  m->positions.insert(m->positions.end(), {a, b, c, d});
  m->triangles.push_back({base, base + 1, base + 2});
  m->triangles.push_back({base, base + 2, base + 3});
  for (std::uint32_t k = 0; k < 4; ++k) m->edges.push_back({base + k, base + (k + 1) % 4});
}

/// Axis-aligned box from `lo` to `hi`, six quads.
inline Mesh Box(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  Mesh m;
  const auto p = [&](int x, int y, int z) {
    return Eigen::Vector3f(x ? hi.x() : lo.x(), y ? hi.y() : lo.y(), z ? hi.z() : lo.z());
  };
  AddQuad(&m, p(0, 0, 0), p(1, 0, 0), p(1, 1, 0), p(0, 1, 0));
  AddQuad(&m, p(0, 0, 1), p(0, 1, 1), p(1, 1, 1), p(1, 0, 1));
  AddQuad(&m, p(0, 0, 0), p(0, 0, 1), p(1, 0, 1), p(1, 0, 0));
  AddQuad(&m, p(0, 1, 0), p(1, 1, 0), p(1, 1, 1), p(0, 1, 1));
  AddQuad(&m, p(0, 0, 0), p(0, 1, 0), p(0, 1, 1), p(0, 0, 1));
  AddQuad(&m, p(1, 0, 0), p(1, 0, 1), p(1, 1, 1), p(1, 1, 0));
  return m;
}

/// Ellipsoid with semi-axes `r` about `centre`, as a latitude-longitude quad mesh.
inline Mesh Ellipsoid(const Eigen::Vector3f& centre, const Eigen::Vector3f& r, int slices = 24,
                      int stacks = 12) {
  Mesh m;
  const float pi = 3.14159265f;
  // Exact poles and a closed seam, so that shared points weld.
  auto at = [&](int i, int j) {
    if (j == 0) return Eigen::Vector3f(centre.x(), centre.y(), centre.z() + r.z());
    if (j == stacks) return Eigen::Vector3f(centre.x(), centre.y(), centre.z() - r.z());
    const float theta = pi * static_cast<float>(j) / static_cast<float>(stacks);
    const float phi = 2 * pi * static_cast<float>(i % slices) / static_cast<float>(slices);
    return Eigen::Vector3f(centre.x() + r.x() * std::sin(theta) * std::cos(phi),
                           centre.y() + r.y() * std::sin(theta) * std::sin(phi),
                           centre.z() + r.z() * std::cos(theta));
  };
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i)
      AddQuad(&m, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
  return m;
}

inline Mesh Merge(Mesh a, const Mesh& b) {
  const auto base = static_cast<std::uint32_t>(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (auto t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  for (auto e : b.edges) a.edges.push_back({e[0] + base, e[1] + base});
  return a;
}

}  // namespace crashreel::test
