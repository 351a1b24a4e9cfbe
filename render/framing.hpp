#pragma once
/// @file
/// Camera presets and framing: a view direction from a preset plus the azimuth/elevation dials,
/// fitted once to the bounds the whole animation covers, then zoomed and panned.

#include <string_view>

#include "render/camera.hpp"

namespace crashreel::render {

/// What a preset camera is asked for (the scene's camera keys, in render's terms).
struct ViewRequest {
  std::string_view preset = "side";
  double azimuth_deg = 0;     ///< added to the preset's, about the vertical (-z)
  double elevation_deg = 0;   ///< added to the preset's, positive looks from above
  double zoom = 1;            ///< 1 fits the bounds; 2 shows half the height
  Eigen::Vector2d pan{0, 0};  ///< target shift in fractions of the view height (right, up)
  bool perspective = false;
  double fov_deg = 30;
};

/// Azimuth and elevation of a preset's eye direction (from the target), degrees. Azimuth is
/// measured from +x towards +y; elevation above the horizontal (towards -z). Returns false for
/// an unknown name.
bool PresetAngles(std::string_view preset, double* azimuth_deg, double* elevation_deg);

/// A camera looking at `bounds` as requested, fitted to them with the image aspect.
Camera FramedCamera(const ViewRequest& request, const Eigen::AlignedBox3d& bounds, double aspect);

}  // namespace crashreel::render
