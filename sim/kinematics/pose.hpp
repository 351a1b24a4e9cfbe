#pragma once
/// @file
/// Rigid poses X_AB (frame B in frame A): position of B's origin in A plus the rotation R_AB.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/kinematics/bryant.hpp"

namespace crashreel {

/// X_AB: maps B coordinates to A coordinates, p_A = p + R p_B.
struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();

  static Pose FromBryant(const Eigen::Vector3d& position, const BryantAngles& angles);

  Eigen::Vector3d operator*(const Eigen::Vector3d& r) const { return p + q * r; }
  /// Composition: X_AC = X_AB * X_BC.
  Pose operator*(const Pose& other) const { return {p + q * other.p, (q * other.q).normalized()}; }
  Pose Inverse() const;
  /// Homogeneous 4x4 matrix of the pose.
  Eigen::Matrix4d Matrix() const;
};

/// Interpolation between two poses, s in [0, 1]: position linearly, rotation by slerp the short
/// way round.
Pose Interpolate(const Pose& a, const Pose& b, double s);

}  // namespace crashreel
