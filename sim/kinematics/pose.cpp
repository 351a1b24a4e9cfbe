#include "sim/kinematics/pose.hpp"

namespace crashreel {

Pose Pose::FromBryant(const Eigen::Vector3d& position, const BryantAngles& angles) {
  return {position, BryantToQuaternion(angles)};
}

Pose Pose::Inverse() const {
  const Eigen::Quaterniond qi = q.conjugate();
  return {-(qi * p), qi};
}

Eigen::Matrix4d Pose::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = q.toRotationMatrix();
  m.topRightCorner<3, 1>() = p;
  return m;
}

Pose Interpolate(const Pose& a, const Pose& b, double s) {
  // Eigen's slerp takes the shorter arc (it flips the sign when the dot product is negative).
  return {a.p + s * (b.p - a.p), a.q.slerp(s, b.q).normalized()};
}

}  // namespace crashreel
