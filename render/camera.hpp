#pragma once
/// @file
/// Cameras as matrices: a resolved camera (eye, target, up, projection) and the view and
/// projection matrices that the back end uses. Coordinates are in the frame the camera rides
/// (sled or ground), metres.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace crashreel::render {

enum class Projection { kOrthographic, kPerspective };

struct Camera {
  Eigen::Vector3d eye{0, -5, 0};
  Eigen::Vector3d target{0, 0, 0};
  Eigen::Vector3d up{0, 0, -1};  ///< SAE axes: z down, so up is -z
  Projection projection = Projection::kOrthographic;
  double fov_deg = 30;      ///< vertical field of view (perspective)
  double ortho_height = 2;  ///< visible height at the target (orthographic), metres
  double near_clip = 0.01;  ///< metres; Fit() sets both planes from the scene bounds
  double far_clip = 100;
};

/// World-to-eye matrix (OpenGL convention: the eye looks down -z_eye, y_eye up).
Eigen::Matrix4f ViewMatrix(const Camera& camera);
/// Eye-to-clip matrix for an image of the given aspect (width / height).
Eigen::Matrix4f ProjectionMatrix(const Camera& camera, double aspect);

/// Sets near and far planes so that `points` (world) lie between them with a margin.
void FitClipPlanes(Camera* camera, const std::vector<Eigen::Vector3d>& points);

/// Centres the view on `points` and sets ortho_height (or the distance, for perspective) so
/// that they fill the image with `margin` (fraction of the image) left free at the tighter
/// side. The viewing direction and up are kept; clip planes are fitted too.
void FitToPoints(Camera* camera, const std::vector<Eigen::Vector3d>& points, double aspect,
                 double margin = 0.05);

/// The eight corners of a box, for fitting to a box.
std::vector<Eigen::Vector3d> Corners(const Eigen::AlignedBox3d& box);

/// The camera's right and up unit vectors in world coordinates (image x and y).
Eigen::Vector3d CameraRight(const Camera& camera);
Eigen::Vector3d CameraUp(const Camera& camera);

}  // namespace crashreel::render
