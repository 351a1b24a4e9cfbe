// ArrowLines (render/scene.hpp) in a file of its own: the GL module draws arrows with it and
// carries its own copy (render/CMakeLists.txt), without the rest of the scene code.
#include "render/scene.hpp"

namespace crashreel::render {

std::vector<Polyline> ArrowLines(const Arrow& arrow, const Camera& camera) {
  const Eigen::Vector3f shaft = arrow.tip - arrow.tail;
  const float length = shaft.norm();
  if (!(length > 0)) return {};
  const Eigen::Vector3f along = shaft / length;
  const Eigen::Vector3f sight = (camera.target - camera.eye).normalized().cast<float>();
  Eigen::Vector3f side = along.cross(sight);
  Polyline line;
  line.color = arrow.color;
  line.width = arrow.width;
  line.points = {arrow.tail, arrow.tip};
  std::vector<Polyline> out{line};
  if (side.norm() < 1e-4f) return out;  // along the line of sight
  side.normalize();
  constexpr float kCos = 0.906307787f, kSin = 0.422618262f;  // 25 degrees
  const float barb = 0.25f * length;
  Polyline head = line;
  head.points = {arrow.tip - barb * (kCos * along + kSin * side), arrow.tip,
                 arrow.tip - barb * (kCos * along - kSin * side)};
  out.push_back(head);
  return out;
}

}  // namespace crashreel::render
