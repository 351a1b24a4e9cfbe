#include "render/framing.hpp"

#include <algorithm>
#include <cmath>

#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel::render {
namespace {

// Exactly overhead leaves the image up undefined; elevations stop just short of the poles.
constexpr double kMaxElevation = 89.999;

Camera Oriented(double azimuth_deg, double elevation_deg, const Eigen::Vector3d& target,
                double distance) {
  const double el = std::clamp(elevation_deg, -kMaxElevation, kMaxElevation);
  Camera c;
  c.target = target;
  c.eye = target + distance * EyeDirection(azimuth_deg, el);
  c.up = {0, 0, -1};
  // Near the poles the limit of the projected vertical keeps the image from spinning: looking
  // down, the far side (away from the eye's horizontal direction) is image up.
  if (std::abs(el) > 89.0) {
    const double az = azimuth_deg * kDegToRad;
    c.up = (el > 0 ? -1.0 : 1.0) * Eigen::Vector3d(std::cos(az), std::sin(az), 0);
  }
  return c;
}

}  // namespace

bool PresetAngles(std::string_view preset, double* azimuth, double* elevation) {
  // SAE axes: x forward, y to the occupant's right, z down.
  struct Entry {
    std::string_view name;
    double azimuth, elevation;
  };
  static constexpr Entry kPresets[] = {
      {"side", -90, 0},  // from the occupant's left (-y)
      {"right", 90, 0},  // from the occupant's right (+y)
      {"front", 0, 0},   // facing the occupant (+x)
      {"rear", 180, 0},  // from behind (-x)
      {"top", 180, 90},  // from above, forward (+x) up the image
      {"iso", -45, 30},  // front-left, above
  };
  for (const Entry& e : kPresets) {
    if (e.name == preset) {
      *azimuth = e.azimuth;
      *elevation = e.elevation;
      return true;
    }
  }
  return false;
}

Eigen::Vector3d EyeDirection(double azimuth_deg, double elevation_deg) {
  const double az = azimuth_deg * kDegToRad, el = elevation_deg * kDegToRad;
  return std::cos(el) * Eigen::Vector3d(std::cos(az), std::sin(az), 0) +
         std::sin(el) * Eigen::Vector3d(0, 0, -1);
}

Extent Extent::Of(const std::vector<Eigen::Vector3d>& points) {
  Extent e;
  if (points.empty()) return e;
  Eigen::AlignedBox3d box;
  for (const auto& p : points) box.extend(p);
  e.centre = box.center();
  e.radius = 1e-3;
  for (const auto& p : points) e.radius = std::max(e.radius, (p - e.centre).norm());
  return e;
}

FittedView FitView(double azimuth_deg, double elevation_deg,
                   const std::vector<Eigen::Vector3d>& points, double aspect, double margin) {
  FittedView v;
  v.azimuth_deg = azimuth_deg;
  v.elevation_deg = elevation_deg;
  if (points.empty()) return v;
  Camera c = Oriented(azimuth_deg, elevation_deg, Eigen::Vector3d::Zero(), 1);
  c.projection = Projection::kOrthographic;
  FitToPoints(&c, points, aspect, margin);
  v.centre = c.target;
  v.height = c.ortho_height;
  const Eigen::Vector3d forward = (c.target - c.eye).normalized();
  for (const auto& p : points) v.depth = std::max(v.depth, std::abs(forward.dot(p - v.centre)));
  return v;
}

void ClipToExtent(Camera* c, const Extent& e) {
  const Eigen::Vector3d forward = (c->target - c->eye).normalized();
  const double d = forward.dot(e.centre - c->eye);
  const double r = 1.05 * e.radius + 1e-3;
  c->far_clip = d + r;
  // Perspective depth precision wants near as far out as possible.
  c->near_clip = std::max(d - r, c->far_clip * 1e-4);
}

Camera MakeCamera(const FittedView& v, double zoom, const Eigen::Vector2d& pan, const Lens& lens,
                  const Extent& extent) {
  CRASHREEL_ASSERT(zoom > 0);
  const double height = v.height / zoom;
  double distance;
  Camera c;
  if (lens.perspective) {
    // The fitted height is met at the front of the points, so the nearest ones stay in view.
    distance = v.depth + 0.5 * height / std::tan(0.5 * lens.fov_deg * kDegToRad);
    c = Oriented(v.azimuth_deg, v.elevation_deg, v.centre, distance);
    c.projection = Projection::kPerspective;
    c.fov_deg = lens.fov_deg;
  } else {
    distance = 2 * extent.radius + 1;
    c = Oriented(v.azimuth_deg, v.elevation_deg, v.centre, distance);
    c.projection = Projection::kOrthographic;
    c.ortho_height = height;
  }
  const Eigen::Vector3d shift = height * (pan.x() * CameraRight(c) + pan.y() * CameraUp(c));
  c.target += shift;
  c.eye += shift;
  ClipToExtent(&c, extent);
  return c;
}

}  // namespace crashreel::render
