#include "sim/kinematics/pose.hpp"

#include <gtest/gtest.h>

#include <random>

#include "sim/kinematics/pose_track.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel {
namespace {

Pose RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2, 2);
  return Pose::FromBryant({u(rng), u(rng), u(rng)}, {u(rng), u(rng) / 2, u(rng)});
}

TEST(Pose, CompositionMatchesHomogeneousMatrices) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Pose a = RandomPose(rng), b = RandomPose(rng);
    EXPECT_TRUE((a * b).Matrix().isApprox(a.Matrix() * b.Matrix(), 1e-12));
    const Eigen::Vector3d r(0.1, -0.2, 0.3);
    const Eigen::Vector4d rh(r.x(), r.y(), r.z(), 1.0);
    EXPECT_TRUE((a * (b * r)).isApprox((a.Matrix() * b.Matrix() * rh).head<3>(), 1e-12));
  }
}

TEST(Pose, InverseUndoes) {
  std::mt19937 rng(8);
  for (int i = 0; i < 100; ++i) {
    const Pose a = RandomPose(rng);
    EXPECT_TRUE((a * a.Inverse()).Matrix().isApprox(Eigen::Matrix4d::Identity(), 1e-12));
    EXPECT_TRUE((a.Inverse().Matrix()).isApprox(a.Matrix().inverse(), 1e-12));
  }
}

TEST(Pose, PointMapsAsDesignSays) {
  // r = r0 + A r'
  const BryantAngles b{0.2, 0.3, 0.4};
  const Pose x = Pose::FromBryant({1, 2, 3}, b);
  const Eigen::Vector3d local(0.5, -0.1, 0.2);
  EXPECT_TRUE((x * local).isApprox(Eigen::Vector3d(1, 2, 3) + BryantToMatrix(b) * local, 1e-14));
}

TEST(Slerp, HalfwayAboutOneAxisIsHalfTheAngle) {
  const Pose a = Pose::FromBryant({0, 0, 0}, {0, 0, 0});
  const Pose b = Pose::FromBryant({2, 0, -4}, {0, 80 * kDegToRad, 0});
  const Pose m = Interpolate(a, b, 0.25);
  EXPECT_TRUE(m.p.isApprox(Eigen::Vector3d(0.5, 0, -1), 1e-14));
  EXPECT_TRUE(m.q.toRotationMatrix().isApprox(BryantToMatrix({0, 20 * kDegToRad, 0}), 1e-12));
}

TEST(Slerp, TakesTheShortWayRound) {
  // 170 deg to -170 deg about z: the short way passes through 180, not 0.
  const Pose a = Pose::FromBryant({0, 0, 0}, {0, 0, 170 * kDegToRad});
  const Pose b = Pose::FromBryant({0, 0, 0}, {0, 0, -170 * kDegToRad});
  const Pose m = Interpolate(a, b, 0.5);
  EXPECT_TRUE(m.q.toRotationMatrix().isApprox(BryantToMatrix({0, 0, kPi}), 1e-12));
}

TEST(Slerp, ConstantAngularRateUnlikeAngleLerp) {
  // Rotation between two general orientations: the angle to the start grows linearly in s.
  const Pose a = Pose::FromBryant({0, 0, 0}, {0.3, 1.2, -0.5});
  const Pose b = Pose::FromBryant({0, 0, 0}, {-1.1, 0.2, 2.0});
  const double total = a.q.angularDistance(b.q);
  for (double s : {0.1, 0.37, 0.8}) {
    EXPECT_NEAR(a.q.angularDistance(Interpolate(a, b, s).q), s * total, 1e-12);
  }
}

TEST(SegmentTrack, SamplesInterpolateAndHoldAtEnds) {
  SegmentTrack track;
  track.times = {0.0, 0.01, 0.03};
  track.poses = {Pose::FromBryant({0, 0, 0}, {}), Pose::FromBryant({1, 0, 0}, {}),
                 Pose::FromBryant({1, 2, 0}, {0, 0, 0.5})};
  EXPECT_TRUE(track.Sample(0.005).p.isApprox(Eigen::Vector3d(0.5, 0, 0)));
  EXPECT_TRUE(track.Sample(0.02).p.isApprox(Eigen::Vector3d(1, 1, 0)));
  EXPECT_TRUE(track.Sample(0.01).p.isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(track.Sample(-1).p.isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(track.Sample(1).p.isApprox(Eigen::Vector3d(1, 2, 0)));
  EXPECT_NEAR(Eigen::AngleAxisd(track.Sample(0.02).q).angle(), 0.25, 1e-12);
}

}  // namespace
}  // namespace crashreel
