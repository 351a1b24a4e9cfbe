// The dynamics' segment data agree with the geometry that assetgen draws (one set of joints
// and mass centres) and with the seated posture asset.
#include "sim/dynamics/occupant.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "io/pose_csv.hpp"
#include "sim/dynamics/simulation.hpp"
#include "tests/test_support.hpp"
#include "tools/assetgen/assets.hpp"

namespace crashreel::dynamics {
namespace {

TEST(Occupant, JointsAndMassesMatchAssetgen) {
  const auto data = Gebod50thMale();
  const auto drawn = assetgen::Occupant();
  ASSERT_EQ(data.size(), drawn.size());
  double mass = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    SCOPED_TRACE(data[i].name);
    EXPECT_EQ(data[i].name, drawn[i].name);
    EXPECT_EQ(data[i].parent, drawn[i].parent);
    EXPECT_NEAR(data[i].mass / kPoundMass, drawn[i].weight_lb, 1e-12);
    EXPECT_LT((data[i].joint_in_parent / kInch - drawn[i].joint_in_parent).norm(), 1e-9);
    EXPECT_LT((data[i].joint_in_child / kInch - drawn[i].joint_in_child).norm(), 1e-9);
    mass += data[i].mass;
    // Combined inertias stay symmetric positive definite.
    EXPECT_LT((data[i].inertia - data[i].inertia.transpose()).norm(), 1e-12);
    EXPECT_GT(data[i].inertia.eigenvalues().real().minCoeff(), 0);
  }
  EXPECT_NEAR(mass / kPoundMass, Gebod50thMaleWeightLb(), 1e-9);
  EXPECT_NEAR(Gebod50thMaleWeightLb(), 173.55, 0.01);
}

TEST(Occupant, DefaultPostureIsTheSeatedAsset) {
  const PoseTrack track = ReadPoseCsv(test::SourcePath("assets/postures/seated.csv"));
  const Posture p = DefaultSeatedPosture();
  const Pose& lt = track.segments.at("lower_torso").poses.front();
  EXPECT_NEAR(lt.p.x(), p.root.x(), 1e-6);
  EXPECT_NEAR(lt.p.z(), p.root.y(), 1e-6);
  for (const auto& [name, pitch] : p.pitch) {
    const Eigen::Matrix3d r = track.segments.at(name).poses.front().q.toRotationMatrix();
    EXPECT_NEAR(std::atan2(r(0, 2), r(0, 0)), pitch, 1e-6) << name;
  }
}

}  // namespace
}  // namespace crashreel::dynamics
