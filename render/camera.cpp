#include "render/camera.hpp"

#include <algorithm>
#include <cmath>

#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel::render {
namespace {

struct Basis {
  Eigen::Vector3d forward, right, up;
};

Basis CameraBasis(const Camera& c) {
  Basis b;
  b.forward = (c.target - c.eye).normalized();
  Eigen::Vector3d right = b.forward.cross(c.up);
  if (right.norm() < 1e-9) {
    // Looking along the up vector: pick any perpendicular so the view stays defined.
    right = b.forward.unitOrthogonal();
  }
  b.right = right.normalized();
  b.up = b.right.cross(b.forward);
  return b;
}

}  // namespace

Eigen::Matrix4f ViewMatrix(const Camera& c) {
  const Basis b = CameraBasis(c);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = b.right.transpose();
  m.block<1, 3>(1, 0) = b.up.transpose();
  m.block<1, 3>(2, 0) = -b.forward.transpose();
  m(0, 3) = -b.right.dot(c.eye);
  m(1, 3) = -b.up.dot(c.eye);
  m(2, 3) = b.forward.dot(c.eye);
  return m.cast<float>();
}

Eigen::Matrix4f ProjectionMatrix(const Camera& c, double aspect) {
  CRASHREEL_ASSERT(aspect > 0 && c.far_clip > c.near_clip && c.near_clip > 0);
  const double n = c.near_clip, f = c.far_clip;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  if (c.projection == Projection::kPerspective) {
    const double t = 1.0 / std::tan(0.5 * c.fov_deg * kDegToRad);
    m(0, 0) = t / aspect;
    m(1, 1) = t;
    m(2, 2) = -(f + n) / (f - n);
    m(2, 3) = -2 * f * n / (f - n);
    m(3, 2) = -1;
  } else {
    const double h = 0.5 * c.ortho_height, w = h * aspect;
    m(0, 0) = 1 / w;
    m(1, 1) = 1 / h;
    m(2, 2) = -2 / (f - n);
    m(2, 3) = -(f + n) / (f - n);
    m(3, 3) = 1;
  }
  return m.cast<float>();
}

Eigen::Vector3d CameraRight(const Camera& c) { return CameraBasis(c).right; }
Eigen::Vector3d CameraUp(const Camera& c) { return CameraBasis(c).up; }

std::vector<Eigen::Vector3d> Corners(const Eigen::AlignedBox3d& box) {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i)
    corners.push_back(box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));
  return corners;
}

void FitClipPlanes(Camera* c, const std::vector<Eigen::Vector3d>& points) {
  const Basis b = CameraBasis(*c);
  double lo = 1e300, hi = -1e300;
  for (const auto& p : points) {
    const double d = b.forward.dot(p - c->eye);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  if (points.empty()) lo = hi = (c->target - c->eye).norm();
  const double span = std::max(hi - lo, 1e-3);
  c->far_clip = hi + 0.1 * span + 1e-3;
  // Perspective depth precision wants near as far out as possible; orthographic allows any.
  c->near_clip = std::max(lo - 0.1 * span, c->far_clip * 1e-4);
}

void FitToPoints(Camera* c, const std::vector<Eigen::Vector3d>& points, double aspect,
                 double margin) {
  CRASHREEL_ASSERT(!points.empty());
  const Basis b = CameraBasis(*c);
  // The extent of the points across and along the view, in the camera's axes.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : points) {
    const Eigen::Vector3d q(b.right.dot(p), b.up.dot(p), b.forward.dot(p));
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector3d mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  const Eigen::Vector3d centre = mid.x() * b.right + mid.y() * b.up + mid.z() * b.forward;
  const double scale = 1.0 / (1.0 - 2 * margin);
  const double height = std::max(2 * std::max(half.y(), half.x() / aspect) * scale, 1e-3);
  double distance;
  if (c->projection == Projection::kPerspective) {
    distance = half.z() + 0.5 * height / std::tan(0.5 * c->fov_deg * kDegToRad);
  } else {
    distance = half.z() + std::max(height, 1.0);
    c->ortho_height = height;
  }
  c->target = centre;
  c->eye = centre - distance * b.forward;
  FitClipPlanes(c, points);
}

}  // namespace crashreel::render
