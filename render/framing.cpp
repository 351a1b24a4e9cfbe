#include "render/framing.hpp"

#include <algorithm>
#include <cmath>

#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel::render {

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

Camera FramedCamera(const ViewRequest& request, const Eigen::AlignedBox3d& bounds, double aspect) {
  double azimuth = 0, elevation = 0;
  const bool known = PresetAngles(request.preset, &azimuth, &elevation);
  CRASHREEL_ASSERT(known);
  azimuth = (azimuth + request.azimuth_deg) * kDegToRad;
  // Exactly overhead leaves the image up undefined; stop just short of it.
  elevation = std::clamp(elevation + request.elevation_deg, -89.999, 89.999) * kDegToRad;
  const Eigen::Vector3d horizontal(std::cos(azimuth), std::sin(azimuth), 0);
  const Eigen::Vector3d to_eye =
      std::cos(elevation) * horizontal + std::sin(elevation) * Eigen::Vector3d(0, 0, -1);

  Camera c;
  c.projection = request.perspective ? Projection::kPerspective : Projection::kOrthographic;
  c.fov_deg = request.fov_deg;
  c.up = {0, 0, -1};
  // Near the poles, the limit of the projected vertical keeps the image from spinning.
  if (std::abs(elevation) > 89.0 * kDegToRad) c.up = (elevation > 0 ? -1.0 : 1.0) * horizontal;
  const Eigen::Vector3d centre =
      bounds.isEmpty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(bounds.center());
  c.target = centre;
  c.eye = centre + to_eye;
  FitToBounds(&c, bounds.isEmpty() ? Eigen::AlignedBox3d(centre, centre) : bounds, aspect);

  // Zoom and pan after fitting, so that zoom 1 and pan 0 are the fitted view.
  const Eigen::Vector3d forward = (c.target - c.eye).normalized();
  const Eigen::Vector3d right = forward.cross(c.up).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  double view_height;
  if (c.projection == Projection::kPerspective) {
    const double distance = (c.target - c.eye).norm() / request.zoom;
    c.eye = c.target - distance * forward;
    view_height = 2 * distance * std::tan(0.5 * c.fov_deg * kDegToRad);
  } else {
    c.ortho_height /= request.zoom;
    view_height = c.ortho_height;
  }
  const Eigen::Vector3d shift = view_height * (request.pan.x() * right + request.pan.y() * up);
  c.target += shift;
  c.eye += shift;
  if (!bounds.isEmpty()) FitClipPlanes(&c, bounds);
  return c;
}

}  // namespace crashreel::render
