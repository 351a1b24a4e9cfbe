#pragma once
/// @file
/// Camera presets, the seed's dials (zoom, rotate about the vertical, elevation, pan) and
/// framing. Framing is fitted once to the points the animation covers (never per frame, so the
/// camera never jitters); zoom and pan then act on the fitted view.

#include <string_view>
#include <vector>

#include "render/camera.hpp"

namespace crashreel::render {

/// Azimuth and elevation of a preset's eye direction (from the target), degrees. Azimuth is
/// measured about the vertical from +x towards +y; elevation above the horizontal (towards -z).
/// Returns false for an unknown name.
bool PresetAngles(std::string_view preset, double* azimuth_deg, double* elevation_deg);

/// Unit vector from the target towards the eye for an azimuth and elevation (degrees).
Eigen::Vector3d EyeDirection(double azimuth_deg, double elevation_deg);

struct Lens {
  bool perspective = false;
  double fov_deg = 30;  ///< vertical, perspective only
};

/// A view direction fitted to a point set: the centre and height that make the points fill
/// the image (zoom 1, pan 0).
struct FittedView {
  double azimuth_deg = 0;
  double elevation_deg = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double height = 1;  ///< visible height at the centre, metres
  double depth = 0;   ///< half the points' extent along the view, metres
};

/// What every camera of one render keeps clear of its clip planes: a sphere around the points.
struct Extent {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 1;
  static Extent Of(const std::vector<Eigen::Vector3d>& points);
};

FittedView FitView(double azimuth_deg, double elevation_deg,
                   const std::vector<Eigen::Vector3d>& points, double aspect, double margin = 0.05);

/// The camera for a fitted view with zoom (1 = fitted) and pan (fractions of the view height,
/// right and up), clip planes enclosing `extent`.
Camera MakeCamera(const FittedView& view, double zoom, const Eigen::Vector2d& pan, const Lens& lens,
                  const Extent& extent);

/// Clip planes enclosing `extent` for any camera (explicit ones too).
void ClipToExtent(Camera* camera, const Extent& extent);

}  // namespace crashreel::render
