// Force arrows without GL: length equals force times scale, direction the recorded one, a push
// ending at its point of action and a pull starting there; belts' tension at their anchors.
#include <gtest/gtest.h>

#include <cmath>

#include "render/scene.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel::render {
namespace {

// A head moving 1 m forward over 1 s (unrotated), the sled moving 10 m in the ground.
Model MovingHead() {
  Model m;
  SegmentTrack head;
  head.times = {0, 1};
  head.poses = {Pose::FromBryant({1, 0, -1}, {}), Pose::FromBryant({2, 0, -1}, {})};
  m.poses.order = {"head"};
  m.poses.segments["head"] = head;
  SegmentTrack sled;
  sled.times = {0, 1};
  sled.poses = {Pose::FromBryant({0, 0, 0}, {}), Pose::FromBryant({10, 0, 0}, {})};
  m.sled = sled;
  m.force_scale = 1e-4;  // m per N: 1000 N draws 0.1 m
  return m;
}

// A contact as simulate records it: the point and the force's components per sample, sled
// frame, zero while apart.
ForceArrow RecordedContact() {
  ForceArrow f;
  f.time = TimeBase::Uniform(0, 0.5, 3);  // 0, 0.5, 1 s
  f.force = {0, 1000, 3000};
  f.at.anchor = Anchor::kSled;
  f.points = {{0, 0, 0}, {1.5, 0, -1.2}, {2.5, 0, -1.0}};
  f.directions = {{0, 0, 0}, {-1, 0, 0}, Eigen::Vector3d(-1, 0, -1).normalized()};
  return f;
}

TEST(ForceArrows, LengthIsForceTimesScaleAlongTheRecordedDirection) {
  Model m = MovingHead();
  m.forces.push_back(RecordedContact());
  const DrawList at_sample = BuildDrawList(m, 0.5, Frame::kSled, Camera{}, Style{});
  ASSERT_EQ(at_sample.arrows.size(), 1u);
  const Arrow& a = at_sample.arrows[0];
  EXPECT_DOUBLE_EQ(a.force, 1000);
  // A push: the tip at the point of action, the shaft along the force (-x), 0.1 m.
  EXPECT_TRUE(a.tip.isApprox(Eigen::Vector3f(1.5f, 0, -1.2f), 1e-6f));
  EXPECT_NEAR((a.tip - a.tail).norm(), 1000 * 1e-4, 1e-6);
  EXPECT_TRUE((a.tip - a.tail).normalized().isApprox(Eigen::Vector3f(-1, 0, 0), 1e-6f));
  // Between two touching samples: force, point and direction blended (2000 N, 0.2 m).
  const Arrow b = BuildDrawList(m, 0.75, Frame::kSled, Camera{}, Style{}).arrows.at(0);
  EXPECT_NEAR(b.force, 2000, 1e-9);
  EXPECT_NEAR((b.tip - b.tail).norm(), 0.2, 1e-6);
  EXPECT_TRUE(b.tip.isApprox(Eigen::Vector3f(2.0f, 0, -1.1f), 1e-5f));
  const Eigen::Vector3d blended =
      (0.5 * Eigen::Vector3d(-1, 0, 0) + 0.5 * Eigen::Vector3d(-1, 0, -1).normalized())
          .normalized();
  EXPECT_TRUE((b.tip - b.tail).normalized().cast<double>().isApprox(blended, 1e-5));
  // Between a sample apart (point zero) and one in contact: the touching sample's point.
  const Arrow c = BuildDrawList(m, 0.25, Frame::kSled, Camera{}, Style{}).arrows.at(0);
  EXPECT_NEAR(c.force, 500, 1e-9);
  EXPECT_TRUE(c.tip.isApprox(Eigen::Vector3f(1.5f, 0, -1.2f), 1e-6f));
  // No force, no arrow; none outside the samples; none without a scale.
  EXPECT_TRUE(BuildDrawList(m, 0, Frame::kSled, Camera{}, Style{}).arrows.empty());
  EXPECT_TRUE(BuildDrawList(m, 1.5, Frame::kSled, Camera{}, Style{}).arrows.empty());
  m.force_scale = 0;
  EXPECT_TRUE(BuildDrawList(m, 0.5, Frame::kSled, Camera{}, Style{}).arrows.empty());
}

// The dent: a closed outline from its lower end on the undeformed face (square to the force,
// the recorded deflection beyond the point), a half parabola each side with its vertex at the
// point, up to the upper end, and the face back; its ends where the run recorded them.
TEST(ForceArrows, ADentOfTheRecordedDepthAndEndsAtThePoint) {
  Model m = MovingHead();
  ForceArrow f = RecordedContact();
  f.deflection = {0, 0.02, 0.04};
  // Asymmetric, as where the struck face ends beside the point.
  f.dent_lo = {0, -0.06, -0.12};
  f.dent_hi = {0, 0.02, 0.04};
  m.forces.push_back(f);
  const Arrow a = BuildDrawList(m, 0.5, Frame::kSled, Camera{}, Style{}).arrows.at(0);
  EXPECT_DOUBLE_EQ(a.deflection, 0.02);
  ASSERT_EQ(a.dent.size(), 34u);
  // The force is along -x at (1.5, 0, -1.2): the face is the plane x = 1.48; along the face is
  // (-x) x (+y) = -z, so the lower end lies 0.06 above the point (+z), the upper 0.02 below.
  EXPECT_TRUE(a.dent[16].isApprox(a.tip, 1e-6f));
  for (const std::size_t k : {std::size_t{0}, std::size_t{32}, std::size_t{33}})
    EXPECT_NEAR(a.dent[k].x(), 1.48f, 1e-6f) << k;
  EXPECT_NEAR(a.dent[0].z(), -1.2f + 0.06f, 1e-6f);
  EXPECT_NEAR(a.dent[32].z(), -1.2f - 0.02f, 1e-6f);
  EXPECT_TRUE(a.dent[33].isApprox(a.dent[0], 1e-6f));  // closed along the face
  // Halfway to either end: 3/4 of the depth in, whatever that side's length.
  EXPECT_NEAR(a.dent[8].x(), 1.48f + 0.02f * 0.75f, 1e-6f);
  EXPECT_NEAR(a.dent[8].z(), -1.2f + 0.03f, 1e-6f);
  EXPECT_NEAR(a.dent[24].x(), 1.48f + 0.02f * 0.75f, 1e-6f);
  EXPECT_NEAR(a.dent[24].z(), -1.2f - 0.01f, 1e-6f);
  // Without a depth (apart, or channels that do not record it): no dent.
  m.forces[0].deflection = {0, 0, 0};
  EXPECT_TRUE(BuildDrawList(m, 0.5, Frame::kSled, Camera{}, Style{}).arrows.at(0).dent.empty());
}

TEST(ForceArrows, SledFramePointsMoveWithTheSledInTheGroundFrame) {
  Model m = MovingHead();
  m.forces.push_back(RecordedContact());
  const Arrow a = BuildDrawList(m, 0.5, Frame::kGround, Camera{}, Style{}).arrows.at(0);
  // The sled is at x = 5 at 0.5 s.
  EXPECT_TRUE(a.tip.isApprox(Eigen::Vector3f(6.5f, 0, -1.2f), 1e-5f));
  EXPECT_NEAR((a.tip - a.tail).norm(), 0.1, 1e-6);
}

TEST(ForceArrows, AChannelAtASegmentPointTurnsWithTheSegmentAndCanPull) {
  Model m = MovingHead();
  m.poses.segments["head"].poses[1] = Pose::FromBryant({2, 0, -1}, {0, kPi / 2, 0});
  ForceArrow f;
  f.time = TimeBase::Uniform(0, 1, 2);
  f.force = {500, 500};
  f.at.anchor = Anchor::kSegment;
  f.at.segment = "head";
  f.at.point = {0.1, 0, 0};
  f.direction = {1, 0, 0};  // head frame
  f.push = false;
  m.forces.push_back(f);
  // t = 1: the head turned 90 deg about y, its x axis now along -z: the point at (2, 0, -1.1),
  // the arrow starting there, 0.05 m up (-z).
  const Arrow a = BuildDrawList(m, 1, Frame::kSled, Camera{}, Style{}).arrows.at(0);
  EXPECT_TRUE(a.tail.isApprox(Eigen::Vector3f(2, 0, -1.1f), 1e-5f));
  EXPECT_TRUE((a.tip - a.tail).isApprox(Eigen::Vector3f(0, 0, -0.05f), 1e-5f));
}

TEST(ForceArrows, ABeltPullsItsEndAnchorsAlongTheWebbing) {
  Model m = MovingHead();
  Belt belt;
  belt.path.push_back({Anchor::kSled, "", {0, 0.3, 0}});
  belt.path.push_back({Anchor::kSegment, "head", {0, 0.3, 0}});
  belt.path.push_back({Anchor::kSegment, "head", {0, -0.3, 0}});
  belt.path.push_back({Anchor::kSled, "", {0, -0.3, -1}});
  belt.tension_time = TimeBase::Uniform(0, 1, 2);
  belt.tension = {2000, 2000};
  m.belts.push_back(belt);
  EXPECT_TRUE(BuildDrawList(m, 0, Frame::kSled, Camera{}, Style{}).arrows.empty());  // not asked
  m.belts[0].arrows = true;
  const DrawList list = BuildDrawList(m, 0, Frame::kSled, Camera{}, Style{});
  ASSERT_EQ(list.arrows.size(), 2u);
  // From (0, 0.3, 0) towards the head's point (1, 0.3, -1); from (0, -0.3, -1) towards
  // (1, -0.3, -1): 0.2 m each.
  EXPECT_TRUE(list.arrows[0].tail.isApprox(Eigen::Vector3f(0, 0.3f, 0), 1e-6f));
  EXPECT_TRUE(
      (list.arrows[0].tip - list.arrows[0].tail)
          .isApprox(Eigen::Vector3f(0.2f / std::sqrt(2.0f), 0, -0.2f / std::sqrt(2.0f)), 1e-5f));
  EXPECT_TRUE(list.arrows[1].tail.isApprox(Eigen::Vector3f(0, -0.3f, -1), 1e-6f));
  EXPECT_TRUE(
      (list.arrows[1].tip - list.arrows[1].tail).isApprox(Eigen::Vector3f(0.2f, 0, 0), 1e-5f));
}

TEST(ForceArrows, TheHeadFacesTheCamera) {
  Arrow a;
  a.tail = {0, 0, 0};
  a.tip = {1, 0, 0};
  Camera side;  // looking along +y
  const std::vector<Polyline> lines = ArrowLines(a, side);
  ASSERT_EQ(lines.size(), 2u);
  ASSERT_EQ(lines[1].points.size(), 3u);
  EXPECT_EQ(lines[1].points[1], a.tip);
  for (const Eigen::Vector3f& barb : {lines[1].points[0], lines[1].points[2]}) {
    EXPECT_NEAR(barb.y(), 0, 1e-6);  // in the image plane
    EXPECT_NEAR((barb - a.tip).norm(), 0.25, 1e-6);
    EXPECT_NEAR(std::acos((a.tail - a.tip).normalized().dot((barb - a.tip).normalized())),
                25 * kDegToRad, 1e-5);
  }
  // Along the line of sight: the shaft only.
  a.tip = {0, 1, 0};
  EXPECT_EQ(ArrowLines(a, side).size(), 1u);
}

}  // namespace
}  // namespace crashreel::render
