#include "sim/kinematics/mesh.hpp"

namespace crashreel {

Eigen::AlignedBox3d Mesh::Bounds() const {
  Eigen::AlignedBox3d box;
  auto add = [&](std::uint32_t i) { box.extend(positions[i].cast<double>()); };
  for (const auto& t : triangles)
    for (auto i : t) add(i);
  for (const auto& e : edges)
    for (auto i : e) add(i);
  return box;
}

}  // namespace crashreel
