#pragma once
/// @file
/// Scripted cameras: keys over simulation time, interpolated smoothly (continuous value and
/// velocity), the short way round in azimuth, held before the first and after the last key.
/// Each key is fitted to the framing points once when the path is built, never per frame.

#include <Eigen/Core>
#include <vector>

#include "render/camera.hpp"
#include "render/framing.hpp"

namespace crashreel::render {

/// C1 piecewise-cubic interpolation of vector values at strictly increasing times: Hermite
/// segments with the non-uniform three-point tangent at interior keys and zero tangent at the
/// end keys (so holding the end values keeps the velocity continuous too).
class C1Curve {
 public:
  C1Curve() = default;
  C1Curve(std::vector<double> times, std::vector<Eigen::VectorXd> values);
  Eigen::VectorXd At(double t) const;
  Eigen::VectorXd Velocity(double t) const;
  bool empty() const { return times_.empty(); }

 private:
  std::size_t Segment(double t) const;
  std::vector<double> times_;
  std::vector<Eigen::VectorXd> values_, tangents_;
};

/// One key, fully resolved. Either dials (absolute azimuth and elevation, zoom, pan) or, with
/// `explicit_eye`, an eye and a target in the frame the camera rides.
struct CameraKey {
  double t = 0;
  double azimuth_deg = -90;
  double elevation_deg = 0;
  double zoom = 1;
  Eigen::Vector2d pan{0, 0};
  bool explicit_eye = false;
  Eigen::Vector3d eye{0, -5, 0}, target{0, 0, 0}, up{0, 0, -1};
  double ortho_height = 0;  ///< explicit orthographic keys; 0 = fitted
};

class CameraPath {
 public:
  /// `keys` sorted by strictly increasing t, all dials or all explicit (the caller checks).
  CameraPath(std::vector<CameraKey> keys, const Lens& lens,
             const std::vector<Eigen::Vector3d>& framing_points, double aspect);
  Camera At(double t) const;
  std::size_t size() const { return keys_.size(); }

 private:
  std::vector<CameraKey> keys_;
  Lens lens_;
  Extent extent_;
  C1Curve curve_;
};

/// A follow camera's translation: the followed point's path smoothed by a critically damped
/// second-order filter (x'' = w^2 (p - x) - 2 w x', w = 1 / time_constant, starting at rest on
/// the first sample), less its start, so the camera keeps the point where it was at the start
/// without the jerk of an impact. Exact for a path linear between samples (each interval is
/// solved in closed form); linear between the samples when asked in between.
class FollowPath {
 public:
  FollowPath() = default;
  /// `times` strictly increasing, one position per time; time_constant 0: no smoothing.
  FollowPath(std::vector<double> times, const std::vector<Eigen::Vector3d>& positions,
             double time_constant);
  /// Offset of the smoothed point from its start at time t (held outside the samples).
  Eigen::Vector3d At(double t) const;
  bool empty() const { return times_.empty(); }

 private:
  std::vector<double> times_;
  std::vector<Eigen::Vector3d> offsets_;
};

}  // namespace crashreel::render
