#include "io/internal/polygon.hpp"

#include <cmath>

#include "sim/kinematics/error.hpp"

namespace crashreel::internal {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// Inside or on the boundary of the counter-clockwise triangle (a, b, c).
bool InTriangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                const Eigen::Vector2d& c) {
  return Cross(a, b, p) >= 0 && Cross(b, c, p) >= 0 && Cross(c, a, p) >= 0;
}

}  // namespace

std::vector<std::array<std::uint32_t, 3>> TriangulatePolygon(
    std::span<const Eigen::Vector3d> corners) {
  CRASHREEL_ASSERT(corners.size() >= 3);
  const auto n = static_cast<std::uint32_t>(corners.size());
  std::vector<std::array<std::uint32_t, 3>> triangles;
  triangles.reserve(n - 2);
  if (n == 3) {
    triangles.push_back({0, 1, 2});
    return triangles;
  }

  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // Newell's method
  for (std::uint32_t i = 0; i < n; ++i) normal += corners[i].cross(corners[(i + 1) % n]);
  // Drop the axis the polygon faces most; flip one of the kept axes so the polygon, seen along
  // the normal, runs counter-clockwise in 2-D.
  int drop = 0;
  normal.cwiseAbs().maxCoeff(&drop);
  const int u = (drop + 1) % 3;
  const int v = (drop + 2) % 3;
  const double flip = normal[drop] < 0 ? -1.0 : 1.0;
  std::vector<Eigen::Vector2d> p(n);
  for (std::uint32_t i = 0; i < n; ++i) p[i] = {corners[i][u], flip * corners[i][v]};

  std::vector<std::uint32_t> left(n);
  for (std::uint32_t i = 0; i < n; ++i) left[i] = i;
  if (normal.squaredNorm() > 0) {
    std::size_t misses = 0;  // consecutive corners that were not ears
    std::size_t i = 0;
    while (left.size() > 3 && misses < left.size()) {
      const std::size_t m = left.size();
      const std::uint32_t a = left[(i + m - 1) % m], b = left[i % m], c = left[(i + 1) % m];
      bool ear = Cross(p[a], p[b], p[c]) > 0;
      for (std::size_t k = 0; ear && k < m; ++k) {
        const std::uint32_t q = left[k];
        if (q == a || q == b || q == c || p[q] == p[a] || p[q] == p[b] || p[q] == p[c]) continue;
        ear = !InTriangle(p[q], p[a], p[b], p[c]);
      }
      if (ear) {
        triangles.push_back({a, b, c});
        left.erase(left.begin() + static_cast<std::ptrdiff_t>(i % m));
        misses = 0;
      } else {
        ++i;
        ++misses;
      }
      i %= left.size();
    }
  }
  for (std::size_t k = 1; k + 1 < left.size(); ++k) {
    triangles.push_back({left[0], left[k], left[k + 1]});
  }
  return triangles;
}

}  // namespace crashreel::internal
